// What synchronising two threads costs on this machine, against a step of the size
// jamsim's is (issue 15: 2 threads vs 1; docs/architecture.md, "Threads, fourth round").
// Each "step" is W microseconds of arithmetic split over the threads, then one
// synchronisation; the cost of a synchronisation is the 2-thread time per step minus
// half the 1-thread time. Mechanisms:
//   fork/join    one `#pragma omp parallel` per step (what jamsim did twice a step)
//   omp barrier  one parallel region for all steps, `#pragma omp barrier` per step
//   team call    one ThreadTeam::run per step (core/thread_team.h)
//   team barrier one run for all steps, the team's barrier per step (what jamsim does)
// and "no sync": both threads run their halves without waiting, which shows what two
// cores busy at once cost each other (shared caches, power, the host's scheduling).
// Prints figures; never a test. OMP_WAIT_POLICY / GOMP_SPINCOUNT apply to the omp rows,
// JAMMAP_SPIN_US to the team's.
//   bench_thread_sync [STEP_US [STEPS]]
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "thread_team.h"

namespace {

using Clock = std::chrono::steady_clock;

// A dependent chain of floating-point work on a small array: about `n` ns.
double work(std::size_t n, double seed) {
  double a = seed, b = 1.0000001;
  for (std::size_t i = 0; i < n; ++i) a = a * b + 1e-9;
  return a;
}

std::size_t calibrate_per_us() {
  std::size_t n = 1 << 16;
  for (;;) {
    const auto t0 = Clock::now();
    volatile double sink = work(n, 1.0);
    (void)sink;
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    if (us > 20000) return static_cast<std::size_t>(static_cast<double>(n) / us);
    n *= 2;
  }
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

int main(int argc, char** argv) {
  const double step_us = argc > 1 ? std::atof(argv[1]) : 90.0;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 20000;
  const std::size_t per_us = calibrate_per_us();
  const std::size_t whole = static_cast<std::size_t>(step_us * static_cast<double>(per_us)), half = whole / 2;
  volatile double sink = 0;
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  const char* spins = std::getenv("GOMP_SPINCOUNT");
  const char* team_spin = std::getenv("JAMMAP_SPIN_US");
  std::printf("step of %.0f us of arithmetic, %d steps; OMP_WAIT_POLICY=%s GOMP_SPINCOUNT=%s JAMMAP_SPIN_US=%s\n",
              step_us, steps, policy ? policy : "(unset)", spins ? spins : "(unset)", team_spin ? team_spin : "(unset)");

  auto t0 = Clock::now();
  for (int s = 0; s < steps; ++s) sink = sink + work(whole, 1.0);
  const double one = seconds_since(t0) / steps;
  std::printf("  1 thread                 %8.2f us per step\n", one * 1e6);

  auto report = [&](const char* what, double per_step, bool synchronises) {
    if (synchronises)
      std::printf("  2 threads, %-13s %8.2f us per step: speed-up %.2f, %.2f us per synchronisation\n", what,
                  per_step * 1e6, one / per_step, (per_step - one / 2) * 1e6);
    else
      std::printf("  2 threads, %-13s %8.2f us per step: speed-up %.2f (no waiting: what the cores cost each other)\n",
                  what, per_step * 1e6, one / per_step);
  };

  t0 = Clock::now();
  double thread_time[2] = {0, 0};
#pragma omp parallel num_threads(2)
  {
    const int t = omp_get_thread_num();
    const auto start = Clock::now();
    double acc = 0;
    for (int s = 0; s < steps; ++s) acc += work(half, 1.0 + t);
    thread_time[t] = seconds_since(start);
    sink = sink + acc;
  }
  report("no sync", std::max(thread_time[0], thread_time[1]) / steps, false);

  t0 = Clock::now();
  for (int s = 0; s < steps; ++s) {
#pragma omp parallel num_threads(2)
    {
      const double r = work(half, 1.0 + omp_get_thread_num());
      if (r == 0) sink = r;
    }
  }
  report("fork/join", seconds_since(t0) / steps, true);

  t0 = Clock::now();
#pragma omp parallel num_threads(2)
  {
    double acc = 0;
    for (int s = 0; s < steps; ++s) {
      acc += work(half, 1.0 + omp_get_thread_num());
#pragma omp barrier
    }
    if (acc == 0) sink = acc;
  }
  report("omp barrier", seconds_since(t0) / steps, true);

  // The engine's team (core/thread_team.h): one call per step, as a fork/join ...
  jammap::ThreadTeam team(2);
  auto half_step = [&](int t) {
    const double r = work(half, 1.0 + t);
    if (r == 0) sink = r;
  };
  t0 = Clock::now();
  for (int s = 0; s < steps; ++s) team.run(half_step);
  report("team call", seconds_since(t0) / steps, true);

  // ... and one call for all steps, the team's barrier per step (what the step does).
  auto all_steps = [&](int t) {
    double acc = 0;
    for (int s = 0; s < steps; ++s) {
      acc += work(half, 1.0 + t);
      team.barrier().wait();
    }
    if (acc == 0) sink = acc;
  };
  t0 = Clock::now();
  team.run(all_steps);
  report("team barrier", seconds_since(t0) / steps, true);
  return sink == 12345 ? 1 : 0;
}
