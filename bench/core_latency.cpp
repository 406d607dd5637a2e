// How long a cache line takes to go from one CPU to another and back on this machine:
// two threads, pinned to CPUs A and B, hand a counter back and forth in one line.
//
// Why the thread bench prints it (bench/vs_lammps.py, threads()): jamsim's threads
// exchange ~10^3 lines a step (the grains along the slab faces, the halo reactions), so
// the 2-thread speed-up depends on this latency as much as on the cores' speeds. On the
// 2-vCPU AMD EPYC VM of the project the host placed the two vCPUs either in one L3
// (round trip ~100 ns; 2 threads 1.8x one) or apart (350-450 ns; 1.0-1.3x), and moved
// them between the two within minutes (docs/architecture.md, "Threads, fifth round").
//   bench_core_latency [CPU_A CPU_B [ROUND_TRIPS]]   (default 0 1 200000)
// Prints one line: "core-to-core round trip: X ns (CPUs A and B, N round trips)".
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace {

bool pin_to(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof(set), &set) == 0;
}

int parse_int(const char* text, const char* what, int least) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || v < least || v > 1000000000) {
    std::fprintf(stderr, "bench_core_latency: %s: expected an integer >= %d, got '%s'\n", what, least, text);
    std::exit(2);
  }
  return static_cast<int>(v);
}

alignas(64) std::atomic<long> token{0};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 1 && argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: bench_core_latency [CPU_A CPU_B [ROUND_TRIPS]]\n");
    return 2;
  }
  const int a = argc > 1 ? parse_int(argv[1], "CPU_A", 0) : 0;
  const int b = argc > 2 ? parse_int(argv[2], "CPU_B", 0) : 1;
  const long trips = argc > 3 ? parse_int(argv[3], "ROUND_TRIPS", 1) : 200000;
  bool pinned_b = true;
  std::thread partner([&] {
    pinned_b = pin_to(b);
    for (long k = 0; k < trips; ++k) {
      while (token.load(std::memory_order_acquire) != 2 * k + 1) {
      }
      token.store(2 * k + 2, std::memory_order_release);
    }
  });
  if (!pin_to(a)) {
    std::fprintf(stderr, "bench_core_latency: CPU_A: cannot run on CPU %d\n", a);
    std::exit(2);
  }
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < trips; ++k) {
    token.store(2 * k + 1, std::memory_order_release);
    while (token.load(std::memory_order_acquire) != 2 * k + 2) {
    }
  }
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
  partner.join();
  if (!pinned_b) {
    std::fprintf(stderr, "bench_core_latency: CPU_B: cannot run on CPU %d\n", b);
    return 2;
  }
  std::printf("core-to-core round trip: %.1f ns (CPUs %d and %d, %ld round trips)\n", ns / static_cast<double>(trips), a, b,
              trips);
  return 0;
}
