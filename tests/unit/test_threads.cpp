// Threads change only the order of floating-point sums: a given thread count is
// bitwise reproducible, and different counts agree to round-off (then drift apart
// as chaotic dynamics amplify it, like any two codes; docs/validation.md).
#include <gtest/gtest.h>

#include "prepare.h"
#include "protocol.h"
#include "test_support.h"

namespace jammap {
namespace {

StateRecord dense_packing() { return testing::quick_packing({8, 8, 5}, 0.64); }

Simulation sheared(const StateRecord& start, int threads) {
  SimulationSettings s = testing::shear_settings(testing::paper_contact(0.8), 0.5);
  s.threads = threads;
  return Simulation(System::from_record(start), s);
}

double max_relative_force_difference(const System& a, const System& b) {
  double scale = 0, worst = 0;
  for (std::size_t i = 0; i < a.n_grains; ++i) scale = std::max(scale, norm(a.force[i]));
  for (std::size_t i = 0; i < a.n_grains; ++i) worst = std::max(worst, norm(a.force[i] - b.force[i]));
  return worst / scale;
}

TEST(Threads, SameCountIsBitwiseReproducible) {
  const StateRecord start = dense_packing();
  Simulation a = sheared(start, 2), b = sheared(start, 2);
  for (int k = 0; k < 500; ++k) {
    a.step();
    b.step();
  }
  for (std::size_t i = 0; i < a.system().n_grains; ++i) {
    ASSERT_EQ(a.system().position[i], b.system().position[i]);
    ASSERT_EQ(a.system().force[i], b.system().force[i]);
  }
}

TEST(Threads, CountsAgreeToRoundOff) {
  const StateRecord start = dense_packing();
  Simulation one = sheared(start, 1), two = sheared(start, 2), three = sheared(start, 3);
  // Initial forces: the same contacts summed in another order.
  EXPECT_LT(max_relative_force_difference(one.system(), two.system()), 1e-13);
  EXPECT_LT(max_relative_force_difference(one.system(), three.system()), 1e-13);
  std::vector<ContactRecord> c1, c2;
  one.measure(&c1);
  two.measure(&c2);
  ASSERT_EQ(c1.size(), c2.size());  // and the contact records come in the same order
  for (std::size_t c = 0; c < c1.size(); ++c) ASSERT_EQ(c1[c].pair, c2[c].pair);
  for (int k = 0; k < 200; ++k) {
    one.step();
    two.step();
  }
  double worst = 0;
  for (std::size_t i = 0; i < one.system().n_grains; ++i)
    worst = std::max(worst, norm(one.system().position[i] - two.system().position[i]));
  EXPECT_LT(worst, 1e-12);  // after 200 steps: round-off, not yet amplified
  EXPECT_LT(max_relative_force_difference(one.system(), two.system()), 1e-9);
}

}  // namespace
}  // namespace jammap
