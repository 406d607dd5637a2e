// Threads change only the order of floating-point sums: a given thread count is
// bitwise reproducible, and different counts agree to round-off (then drift apart
// as chaotic dynamics amplify it, like any two codes; docs/validation.md).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "prepare.h"
#include "protocol.h"
#include "test_support.h"

namespace jammap {
namespace {

StateRecord dense_packing() { return testing::quick_packing({8, 8, 5}, 0.64); }
const StateRecord& dense_packing_cached() {
  static const StateRecord packing = dense_packing();
  return packing;
}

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

// A stirred slab (grains at speeds of order 1, a sheared plate) with a small skin, so
// that the lists are rebuilt (and the grains reordered) inside a call of steps().
Simulation stirred(StateRecord start, int threads) {
  for (std::size_t i = 0; i < start.velocity.size(); ++i) {
    const double a = static_cast<double>(i);
    start.velocity[i] = {std::sin(1.3 * a), std::cos(0.7 * a), 0.5 * std::sin(2.9 * a)};
  }
  SimulationSettings s = testing::shear_settings(testing::paper_contact(0.8), 5.0);
  s.threads = threads;
  s.skin = 0.02;
  s.reorder_every = 1;
  return Simulation(System::from_record(start), s);
}

void expect_same_state(const Simulation& a, const Simulation& b) {
  ASSERT_EQ(a.step_count(), b.step_count());
  ASSERT_EQ(a.time(), b.time());
  ASSERT_EQ(a.neighbour_builds(), b.neighbour_builds());
  const System &x = a.stored_system(), &y = b.stored_system();
  ASSERT_EQ(x.grain_id, y.grain_id);
  for (std::size_t i = 0; i < x.n_particles(); ++i) ASSERT_EQ(x.position[i], y.position[i]) << i;
  for (std::size_t i = 0; i < x.n_grains; ++i) {
    ASSERT_EQ(x.velocity[i], y.velocity[i]) << i;
    ASSERT_EQ(x.angular_velocity[i], y.angular_velocity[i]) << i;
    ASSERT_EQ(x.force[i], y.force[i]) << i;
    ASSERT_EQ(x.torque[i], y.torque[i]) << i;
  }
  ASSERT_EQ(x.top.motion.velocity, y.top.motion.velocity);
  ASSERT_EQ(x.top.force, y.top.force);
  const StepObservation &p = a.last_observation(), &q = b.last_observation();
  EXPECT_EQ(p.contacts_grain_grain, q.contacts_grain_grain);
  EXPECT_EQ(p.contacts_top, q.contacts_top);
  EXPECT_EQ(p.elastic_energy, q.elastic_energy);
  EXPECT_EQ(p.virial, q.virial);
}

void expect_same_records(const std::vector<ContactRecord>& a, const std::vector<ContactRecord>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t c = 0; c < a.size(); ++c) {
    ASSERT_EQ(a[c].pair, b[c].pair);
    ASSERT_EQ(a[c].normal_force, b[c].normal_force);
    ASSERT_EQ(a[c].tangential_force, b[c].tangential_force);
  }
}

// steps(n) runs the n steps in one parallel region; it must be n calls of step(), bit
// for bit, through neighbour builds and reorderings, for one thread and several, and
// for a sized system (whose pair geometry points into the reordered grain arrays).
TEST(Threads, StepsInOneCallAreBitwiseSingleSteps) {
  StateRecord sized = dense_packing_cached();
  sized.diameter.assign(sized.position.size(), 1.0);
  for (std::size_t i = 0; i < sized.diameter.size(); i += 2) sized.diameter[i] = 0.9;
  for (const StateRecord* start : {&dense_packing_cached(), static_cast<const StateRecord*>(&sized)}) {
    for (int threads : {1, 2, 3}) {
      SCOPED_TRACE("threads " + std::to_string(threads) + (start == &sized ? ", sized" : ""));
      Simulation one = stirred(*start, threads), many = stirred(*start, threads);
      const std::uint64_t builds = many.neighbour_builds();
      std::vector<ContactRecord> r1, r2;
      for (int call = 0; call < 3; ++call) {  // observed and listing at the end of each call
        for (int k = 0; k < 150; ++k) one.step(k == 149, k == 149 ? &r1 : nullptr);
        many.steps(150, true, &r2);
        expect_same_state(one, many);
        expect_same_records(r1, r2);
        r1.clear(), r2.clear();
      }
      EXPECT_GE(many.neighbour_builds(), builds + 4);  // the case this test is about: builds inside calls
    }
  }
}

// The run's last steps (end_with_next_steps) release the near lists and the builder's
// reference positions before the last step lists its contacts: the same results, bit
// for bit, as steps that keep them; nothing can step after them.
TEST(Threads, LastStepsWithoutNearListsAreBitwiseTheSame) {
  for (int threads : {1, 2}) {
    for (bool stir : {false, true}) {
      SCOPED_TRACE("threads " + std::to_string(threads) + (stir ? ", stirred" : ", sheared"));
      Simulation kept = stir ? stirred(dense_packing_cached(), threads) : sheared(dense_packing_cached(), threads);
      Simulation ending = stir ? stirred(dense_packing_cached(), threads) : sheared(dense_packing_cached(), threads);
      std::vector<ContactRecord> r1, r2;
      kept.steps(120, true, &r1);
      ending.steps(120, true, &r2);
      r1.clear(), r2.clear();
      kept.steps(80, true, &r1);
      ending.end_with_next_steps();
      ending.steps(80, true, &r2);
      expect_same_state(kept, ending);
      expect_same_records(r1, r2);
      EXPECT_GT(r2.size(), 0u);
      EXPECT_TRUE(ending.stored_system().velocity.size() > 0);
      EXPECT_THROW(ending.step(), std::logic_error);
      EXPECT_THROW(ending.measure(), std::logic_error);
    }
  }
}

}  // namespace
}  // namespace jammap
