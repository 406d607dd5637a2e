// The engine's own threads for the step: threads - 1 workers that live as long as the
// simulation and the caller as thread 0. Between calls the workers wait on the engine's
// barrier (thread_barrier.h), not in libgomp, whose waiting policy is fixed by
// OMP_WAIT_POLICY / GOMP_SPINCOUNT when the library loads, before the engine could
// choose it (docs/architecture.md, "Threads, fourth round").
#pragma once

#include <thread>
#include <vector>

#include "thread_barrier.h"

namespace jammap {

class ThreadTeam {
 public:
  explicit ThreadTeam(int threads) : dock_(threads), barrier_(threads), threads_(threads) {
    for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { work(t); });
  }
  ~ThreadTeam() {
    stop_ = true;
    dock_.wait();
    for (std::thread& w : workers_) w.join();
  }
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int size() const { return threads_; }

  // Runs job(t) on every thread t of the team (0 on the caller) and returns when all
  // have finished. Inside, the threads meet at barrier().wait(). A job must not throw:
  // a thread that left it early would leave the others waiting at a barrier, so an
  // exception ends the program (as one escaping an OpenMP region does); the step
  // catches what it expects (a failed build) and ends every thread's job itself.
  template <class Job>
  void run(Job& job) {
    call_ = [](void* j, int t) { (*static_cast<Job*>(j))(t); };
    job_ = &job;
    dock_.wait();  // publishes the job
    attempt(0);
    barrier_.wait();  // every thread's work is visible to the caller
  }
  ThreadBarrier& barrier() { return barrier_; }

 private:
  void attempt(int t) noexcept { call_(job_, t); }
  void work(int t) {
    for (;;) {
      dock_.wait();
      if (stop_) return;
      attempt(t);
      barrier_.wait();
    }
  }

  // Two barriers that adapt their spins apart: the dock waits through whatever the
  // caller does between calls (output, analysis), the other only within a call.
  ThreadBarrier dock_, barrier_;
  int threads_;
  void (*call_)(void*, int) = nullptr;
  void* job_ = nullptr;
  bool stop_ = false;  // published by the dock
  std::vector<std::thread> workers_;
};

}  // namespace jammap
