// The engine's barrier (core/thread_barrier.h): no thread leaves before every thread has
// arrived, and writes before it are seen after it, whether the waiters spin or sleep.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "thread_barrier.h"

namespace jammap {
namespace {

// Each thread writes its round into its slot, meets the others, and checks that every
// slot holds the same round; then meets them again before the next round's writes.
// Returns the number of mismatches seen (0 when the barrier holds).
int mismatches(int threads, int rounds, ThreadBarrier::Clock::duration spin) {
  ThreadBarrier barrier(threads, spin);
  std::vector<int> slot(static_cast<std::size_t>(threads), -1);  // plain ints: the barrier orders them
  std::atomic<int> bad{0};
  std::vector<std::thread> team;
  for (int t = 0; t < threads; ++t)
    team.emplace_back([&, t] {
      for (int r = 0; r < rounds; ++r) {
        slot[static_cast<std::size_t>(t)] = r;
        barrier.wait();
        for (int u = 0; u < threads; ++u)
          if (slot[static_cast<std::size_t>(u)] != r) bad.fetch_add(1, std::memory_order_relaxed);
        barrier.wait();
      }
    });
  for (std::thread& th : team) th.join();
  return bad.load();
}

TEST(ThreadBarrier, NoThreadLeavesBeforeAllArriveWhenSpinning) {
  // Rounds are few: on a busy machine a spinner can wait a whole spin for a partner
  // that is not running (3 threads on 2 CPUs always do).
  EXPECT_EQ(mismatches(2, 4000, std::chrono::microseconds(50)), 0);
  EXPECT_EQ(mismatches(3, 1000, std::chrono::microseconds(50)), 0);
}

TEST(ThreadBarrier, NoThreadLeavesBeforeAllArriveWhenSleeping) {
  // No spin: every waiter sleeps on the futex and must be woken by the last arrival.
  EXPECT_EQ(mismatches(2, 5000, ThreadBarrier::Clock::duration::zero()), 0);
  EXPECT_EQ(mismatches(3, 2000, ThreadBarrier::Clock::duration::zero()), 0);
}

TEST(ThreadBarrier, ALateThreadIsWaitedFor) {
  // The first thread sleeps (spin shorter than the delay) until the late one arrives.
  ThreadBarrier barrier(2, std::chrono::microseconds(10));
  std::atomic<bool> late_arrived{false};
  bool seen_by_first = false;
  std::thread first([&] {
    barrier.wait();
    seen_by_first = late_arrived.load();
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  late_arrived.store(true);
  barrier.wait();
  first.join();
  EXPECT_TRUE(seen_by_first);
}

}  // namespace
}  // namespace jammap
