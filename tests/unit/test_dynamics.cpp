// Integration, neighbour lists and periodic images on small hand-built systems.
#include <gtest/gtest.h>

#include <cmath>

#include "random.h"
#include "test_support.h"

namespace jammap {
namespace {

using testing::free_grains;
using testing::paper_contact;
using testing::settings_for;

// A gas of 60 grains in a 6^3 periodic-in-x,y box (open in z, so keep them moving
// in x,y mostly), random velocities: many collisions in 0.2 tau.
System random_gas(std::uint64_t seed, double speed) {
  Random rng(seed, RandomStream::grains);
  std::vector<Vec3> pos, vel, omega;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      for (int c = 0; c < 4; ++c) {
        if (pos.size() == 60) break;
        pos.push_back({0.75 + 1.5 * a + 0.1 * rng.uniform(), 0.75 + 1.5 * b + 0.1 * rng.uniform(),
                       0.75 + 1.2 * c + 0.1 * rng.uniform()});
        vel.push_back(
            {speed * (rng.uniform() - 0.5), speed * (rng.uniform() - 0.5), 0.2 * speed * (rng.uniform() - 0.5)});
        omega.push_back({rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5});
      }
  return free_grains({6, 6, 6}, pos, vel, omega);
}

double max_energy_drift(double dt, double mu) {
  ContactSpec c = paper_contact(mu);
  c.gamma_n = 0;
  Simulation sim(random_gas(7, 4.0), settings_for(c, dt));
  const double e0 = sim.kinetic_energy() + sim.last_observation().elastic_energy;
  double worst = 0;
  while (sim.time() < 0.2 - 0.5 * dt) {
    sim.step(true);
    worst = std::max(worst, std::abs(sim.kinetic_energy() + sim.last_observation().elastic_energy - e0));
  }
  return worst / e0;
}

TEST(EnergyConservation, FrictionlessUndampedErrorScalesAsDtSquared) {
  const double coarse = max_energy_drift(2e-4, 0.0), fine = max_energy_drift(1e-4, 0.0);
  EXPECT_GT(coarse, 0);
  EXPECT_LT(coarse, 1e-3);
  // Second order: halving dt divides the error by ~4 (3 to 5 allows for the
  // collision sequence changing slightly with dt).
  EXPECT_GT(coarse / fine, 3.0);
  EXPECT_LT(coarse / fine, 5.0);
}

TEST(EnergyConservation, FrictionalSlidingOnlyDissipates) {
  // With the Coulomb cap, sliding dissipates; energy must never grow beyond the
  // integration error bound of the frictionless case.
  ContactSpec c = paper_contact(0.8);
  c.gamma_n = 0;
  Simulation sim(random_gas(11, 4.0), settings_for(c, 1e-4));
  const double e0 = sim.kinetic_energy() + sim.last_observation().elastic_energy;
  double highest = e0;
  while (sim.time() < 0.2) {
    sim.step(true);
    highest = std::max(highest, sim.kinetic_energy() + sim.last_observation().elastic_energy);
  }
  EXPECT_LT((highest - e0) / e0, 1e-4);
  EXPECT_LT(sim.kinetic_energy(), e0);
}

TEST(NeighbourList, HistoryIndependentOfRebuildSchedule) {
  // Skin 0.2 rebuilds only when needed; skin 1e-9 rebuilds on every step. The
  // springs must be carried over identically, to the round-off that re-wrapping
  // positions into the box at each build introduces (1e-16 per wrap).
  const double dt = 1e-4;
  Simulation lazy(random_gas(3, 4.0), settings_for(paper_contact(0.8), dt, 0.2));
  Simulation eager(random_gas(3, 4.0), settings_for(paper_contact(0.8), dt, 1e-9));
  std::size_t matched = 0;
  double worst_spring = 0, worst_velocity = 0;
  for (int k = 0; k < 2000; ++k) {
    lazy.step();
    eager.step();
    const auto& la = lazy.neighbour_lists().grain_grain;
    const auto& lb = eager.neighbour_lists().grain_grain;
    const std::vector<Vec3> sa = springs_per_pair(la), sb = springs_per_pair(lb);
    for (std::size_t p = 0, q = 0; p < la.pairs.size(); ++p) {
      while (q < lb.pairs.size() && lb.pairs[q].key() < la.pairs[p].key()) ++q;
      if (norm(sa[p]) == 0) continue;
      ASSERT_TRUE(q < lb.pairs.size() && lb.pairs[q].key() == la.pairs[p].key()) << "contact lost at step " << k;
      worst_spring = std::max(worst_spring, norm(sa[p] - sb[q]) / norm(sa[p]));
      ++matched;
    }
  }
  for (std::size_t i = 0; i < lazy.system().n_grains; ++i)
    worst_velocity = std::max(worst_velocity, norm(lazy.system().velocity[i] - eager.system().velocity[i]));
  EXPECT_GT(eager.neighbour_builds(), 1900u);
  EXPECT_LT(lazy.neighbour_builds(), 200u);
  EXPECT_GT(matched, 100u);  // the comparison saw many live springs
  EXPECT_LT(worst_spring, 1e-8);
  EXPECT_LT(worst_velocity, 1e-9);
}

// A sliding, rolling frictional contact at position x0 along x in a 10-wide box.
System oblique_pair(double x0) {
  return free_grains({10, 10, 10}, {{x0, 5, 5}, {x0 + 0.999, 5.03, 5}}, {{0.1, 0.3, 0}, {-0.1, -0.3, 0.05}},
                     {{0, 0, 2}, {1, 0, 0}});
}

TEST(PeriodicImages, ContactAcrossBoundaryEqualsContactInside) {
  Simulation inside(oblique_pair(4.0), settings_for(paper_contact(0.8), 1e-4));
  Simulation across(oblique_pair(9.5), settings_for(paper_contact(0.8), 1e-4));
  double largest_torque = 0;
  for (int k = 0; k < 300; ++k) {
    inside.step();
    across.step();
    for (std::size_t i = 0; i < 2; ++i) {
      const Vec3 fa = inside.system().force[i], fb = across.system().force[i];
      ASSERT_LT(norm(fa - fb), 1e-9 * (1 + norm(fa))) << "step " << k;
      ASSERT_LT(norm(inside.system().torque[i] - across.system().torque[i]), 1e-9 * (1 + norm(fa)));
      largest_torque = std::max(largest_torque, norm(inside.system().torque[i]));
    }
  }
  EXPECT_GT(largest_torque, 1e-3);  // the test exercised friction
}

TEST(TopPlate, FreePlateAcceleratesAtForceOverMass) {
  // A plate alone (no grains): M dV/dt = sigma l_x l_y.
  StateRecord r;
  r.box = {8, 8, 4};
  for (int k = 0; k < 40; ++k) r.top_plate_reference.push_back({0.2 * k, 0.1 * k, 4.5});
  r.top_mass = 40;
  SimulationSettings s = settings_for(paper_contact(0.8), 1e-4);
  s.applied_stress = [](double) { return std::array<double, 2>{0.5, -0.25}; };
  Simulation sim(System::from_record(r), s);
  for (int k = 0; k < 10000; ++k) sim.step();
  const double ax = 0.5 * 64 / 40, ay = -0.25 * 64 / 40, t = sim.time();
  EXPECT_NEAR(sim.system().top.motion.velocity[0], ax * t, 1e-12);
  EXPECT_NEAR(sim.system().top.motion.velocity[1], ay * t, 1e-12);
  EXPECT_NEAR(sim.system().top.motion.unwrapped(0, r.box), 0.5 * ax * t * t, 1e-9);
  EXPECT_NEAR(sim.system().top.motion.unwrapped(1, r.box), 0.5 * ay * t * t, 1e-9);
  // The plate crossed the periodic box: whole periods counted separately.
  EXPECT_EQ(sim.system().top.motion.image[0], static_cast<std::int64_t>(0.5 * ax * t * t / 8));
}

}  // namespace
}  // namespace jammap
