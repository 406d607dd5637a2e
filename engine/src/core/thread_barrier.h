// A barrier for the threads of one step: spin for a while, then sleep on a futex, with
// the spin adapted to how long the waits turn out to be.
//
// A jammed 16x16x8 step takes ~45 us on each of two threads, so on a quiet machine the
// partner arrives within microseconds, or within ~15 us where the two CPUs are far apart
// (the exchange of the slab faces' lines then makes one thread's part longer), and
// spinning catches it for the cost of a cache-line transfer, where a sleep would add the
// wake-up (tens of microseconds in a VM). On a machine busy with other jobs the partner may be descheduled for a whole
// time slice; a thread spinning through that keeps a CPU from the very thread it waits
// for (libgomp's default wait made two threads 10-20x slower than one at load 10). So
// each wait spins at most `spin_`, which grows while the partners arrive within
// max_spin_ of a waiter and halves when they do not: quiet, it stays at max_spin_;
// busy, it falls towards zero, i.e. sleeping at once (OMP_WAIT_POLICY=passive).
// docs/architecture.md, "Threads, fourth round", has the measurements.
#pragma once

#include <linux/futex.h>
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>

namespace jammap {

class ThreadBarrier {
 public:
  using Clock = std::chrono::steady_clock;

  // The longest spin: JAMMAP_SPIN_US (microseconds; 0 always sleeps at once) if set,
  // else default_spin_us, or none when there are more threads than CPUs to run them
  // (a spinner would hold a CPU that a thread it waits for needs; libgomp throttles
  // likewise).
  // 10 us caught the partner only with the CPUs sharing a cache: apart (a 350-450 ns
  // round trip), 2 threads ran at 0.99x one with 10, 1.25x with 30, 100 or 300
  // (docs/architecture.md, "Threads, fifth round"); 50 leaves a margin.
  static constexpr double default_spin_us = 50;
  static Clock::duration default_spin(int threads) {
    double us = default_spin_us;
    if (const char* text = std::getenv("JAMMAP_SPIN_US")) {
      char* end = nullptr;
      const double v = std::strtod(text, &end);
      if (end != text && *end == '\0' && v >= 0 && v <= 1e7) us = v;
    } else if (threads > available_cpus()) {
      us = 0;
    }
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::micro>(us));
  }
  static int available_cpus() {
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof(set), &set) != 0) return 1;
    return CPU_COUNT(&set);
  }

  explicit ThreadBarrier(int threads) : ThreadBarrier(threads, default_spin(threads)) {}
  ThreadBarrier(int threads, Clock::duration max_spin)
      : spin_(max_spin.count()), threads_(static_cast<std::uint32_t>(threads)), max_spin_(max_spin.count()) {}
  ThreadBarrier(const ThreadBarrier&) = delete;
  ThreadBarrier& operator=(const ThreadBarrier&) = delete;

  // Returns once all `threads` have called it; everything written before any thread's
  // call is visible to every thread after its return.
  void wait() {
    const std::uint32_t generation = generation_.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == threads_) {
      arrived_.store(0, std::memory_order_relaxed);
      released_at_.store(now(), std::memory_order_relaxed);  // published by the generation
      generation_.store(generation + 1, std::memory_order_seq_cst);
      if (sleepers_.load(std::memory_order_seq_cst) > 0) futex(FUTEX_WAKE_PRIVATE, 0x7fffffff);
      return;
    }
    const std::int64_t arrival = now(), until = arrival + spin_.load(std::memory_order_relaxed);
    for (unsigned k = 0;; ++k) {
      if (generation_.load(std::memory_order_acquire) != generation) {
        adapt(true);
        return;
      }
      if (k % 32 == 0 && now() >= until) break;
      pause();
    }
    // Announced before the last look, so that the last thread to arrive either sees a
    // sleeper and wakes it, or changed the generation before that look (then the
    // futex, which compares it in the kernel, does not sleep).
    sleepers_.fetch_add(1, std::memory_order_seq_cst);
    while (generation_.load(std::memory_order_seq_cst) == generation) futex(FUTEX_WAIT_PRIVATE, generation);
    sleepers_.fetch_sub(1, std::memory_order_relaxed);
    adapt(released_at_.load(std::memory_order_relaxed) - arrival <= max_spin_);
  }

  // The spin the next wait starts with (for tests and benchmarks).
  Clock::duration spin() const { return Clock::duration(spin_.load(std::memory_order_relaxed)); }

 private:
  static std::int64_t now() { return Clock::now().time_since_epoch().count(); }
  // Whether spinning up to max_spin_ would have caught the last arrival: if so the spin
  // grows by a quarter of the maximum, else it halves.
  void adapt(bool caught) {
    const std::int64_t s = spin_.load(std::memory_order_relaxed);
    spin_.store(caught ? std::min(max_spin_, s + max_spin_ / 4 + 1) : s / 2, std::memory_order_relaxed);
  }
  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
  void futex(int op, std::uint32_t value) {
    syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&generation_), op, value, nullptr, nullptr, 0);
  }

  static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t) &&
                std::atomic<std::uint32_t>::is_always_lock_free);
  alignas(64) std::atomic<std::uint32_t> generation_{0};
  std::atomic<std::uint32_t> arrived_{0};
  std::atomic<std::uint32_t> sleepers_{0};
  std::atomic<std::int64_t> released_at_{0};  // Clock ticks of the last release
  std::atomic<std::int64_t> spin_;             // Clock ticks
  std::uint32_t threads_;
  std::int64_t max_spin_;
};

}  // namespace jammap
