// Binary collisions against the analytic numbers of docs/physics.md §2.
#include <gtest/gtest.h>

#include <cmath>

#include "contact_numbers.h"
#include "test_support.h"

namespace jammap {
namespace {

using testing::free_grains;
using testing::paper_contact;
using testing::settings_for;

// The same collision integrated by hand in one dimension: the relative coordinate under
// the engine's scheme (velocity Verlet; the dashpot sees the half-step velocity; the
// contact exists while the overlap is positive). An independent value for one touch
// phase: the 3-D engine, its lists and its force sums must give this to round-off.
// `gap0` is the initial surface gap, `u0` the approach speed (> 0), `k` and `g` the
// spring and dashpot per unit reduced mass, m_rel the relative acceleration per unit
// force (2 for two grains of mass 1, 1 for a grain on a body of infinite mass).
double discrete_map_restitution(double gap0, double u0, double k_n, double gamma_n, double m_eff, double m_rel,
                                double dt, double t_end) {
  double gap = gap0, u = -u0, a = 0;
  for (double t = 0; t < t_end - dt / 2; t += dt) {
    const double u_half = u + 0.5 * dt * a;
    gap += u_half * dt;
    const double force = gap < 0 ? k_n * (-gap) - gamma_n * m_eff * u_half : 0.0;
    a = m_rel * force;
    u = u_half + 0.5 * dt * a;
  }
  return u / u0;
}

struct CollisionResult {
  double restitution = 0;
  double contact_time = 0;
};

// Two grains approach head-on along x at relative speed 1. First touch is placed
// `phase` dt past a step boundary so neither end of the contact falls on a step.
// The contact's start and end are located by linear interpolation of the gap.
CollisionResult head_on(double dt, double mu, double phase = 0.37) {
  const double gap0 = 0.01 + phase * dt;
  System sys = free_grains({10, 10, 10}, {{4.0, 5, 5}, {5.0 + gap0, 5, 5}}, {{0.5, 0, 0}, {-0.5, 0, 0}});
  Simulation sim(std::move(sys), settings_for(paper_contact(mu), dt));
  auto gap = [&] { return (sim.system().position[1].x - sim.system().position[0].x) - 1.0; };
  double previous = gap(), t_start = -1, t_end = -1;
  while (sim.time() < 0.2) {
    sim.step();
    const double g = gap();
    if (t_start < 0 && g < 0) t_start = sim.time() - dt * g / (g - previous);
    if (t_start >= 0 && t_end < 0 && g >= 0) t_end = sim.time() - dt * g / (g - previous);
    previous = g;
  }
  const double v_rel = sim.system().velocity[1].x - sim.system().velocity[0].x;
  return {v_rel / 1.0, t_end - t_start};
}

TEST(HeadOnCollision, RestitutionAndContactTimeAtPaperStep) {
  const double t_c = collision_time(2e5, 50);
  ASSERT_NEAR(t_c, 4.9712e-3, 1e-7);  // docs/physics.md §2
  const CollisionResult r = head_on(1e-4, 0.0);
  // Analytic e = exp(-gamma_n t_c / 2) = 0.8831 for a contact ending at delta = 0;
  // the tolerance at dt = 1e-4 is 0.003 (LAMMPS' half-step dashpot is off by 0.0032).
  EXPECT_NEAR(r.restitution, std::exp(-25 * t_c), 0.003);
  EXPECT_NEAR(r.contact_time, t_c, 0.01 * t_c);
  // At this touch phase the scheme's own answer is exact to round-off: a dashpot 3 %
  // off, or a force applied a half step late, moves e by ~1e-3 and fails here.
  const double dt = 1e-4, exact = discrete_map_restitution(0.01 + 0.37 * dt, 1.0, 2e5, 50, 0.5, 2.0, dt, 0.2);
  EXPECT_NEAR(r.restitution, exact, 1e-9);
}

TEST(HeadOnCollision, ConvergesAtSmallStep) {
  const double t_c = collision_time(2e5, 50);
  const CollisionResult r = head_on(1e-5, 0.0);
  EXPECT_NEAR(r.restitution, std::exp(-25 * t_c), 3e-4);
  EXPECT_NEAR(r.contact_time, t_c, 1e-3 * t_c);
}

TEST(HeadOnCollision, NoBiasBeyondTheStepPhaseScatter) {
  // A single collision's e scatters by ~+-3e-3 at dt = 1e-4 with the phase of first
  // touch relative to the step grid: the contact, and its dashpot, switch on and off
  // between steps (any fixed-step code; LAMMPS' 0.886266 is one such phase, ours at
  // phase 0 is 0.8864). Averaged over the phase the error is far smaller.
  const double e_exact = std::exp(-25 * collision_time(2e5, 50));
  auto phase_averaged_error = [&](double dt) {
    double sum = 0;
    const int n = 20;
    for (int k = 0; k < n; ++k) sum += head_on(dt, 0.0, (k + 0.5) / n).restitution;
    return std::abs(sum / n - e_exact);
  };
  EXPECT_LT(phase_averaged_error(1e-4), 3e-4);  // measured 1.6e-4
  EXPECT_LT(phase_averaged_error(5e-5), 1e-4);  // measured 4.7e-5
}

TEST(HeadOnCollision, FrictionChangesNothingHeadOn) {
  // Zero tangential velocity: the frictional law must give the frictionless answer.
  const CollisionResult a = head_on(1e-4, 0.0), b = head_on(1e-4, 0.8);
  EXPECT_DOUBLE_EQ(a.restitution, b.restitution);
  EXPECT_DOUBLE_EQ(a.contact_time, b.contact_time);
}

TEST(PlateCollision, SphereOnFixedPlateSphere) {
  // A grain falling on a bottom-plate sphere (infinite mass): m_eff = m,
  // t_c = pi / sqrt(k_n - gamma_n^2/4), e = exp(-gamma_n t_c / 2) = 0.8387.
  const double dt = 1e-4;
  StateRecord r;
  r.box = {10, 10, 10};
  r.position = {{5, 5, 5.0 + 1.0 + 0.01 + 0.37 * dt}};
  r.image = {{0, 0, 0}};
  r.velocity = {{0, 0, -1}};
  r.angular_velocity = {{0, 0, 0}};
  r.bottom_plate = {{5, 5, 5}};
  SimulationSettings settings = settings_for(paper_contact(0.8), dt);
  settings.top_plate_free = false;
  Simulation sim(System::from_record(r), settings);
  while (sim.time() < 0.1) sim.step();
  const double t_c = M_PI / std::sqrt(2e5 - 50.0 * 50.0 / 4);
  ASSERT_NEAR(t_c, 7.036e-3, 1e-6);
  EXPECT_NEAR(sim.system().velocity[0].z, std::exp(-25 * t_c), 0.003);
  EXPECT_NEAR(std::exp(-25 * t_c), 0.8387, 1e-4);
  // The discrete map at this touch phase (m_eff = m = 1): exact to round-off.
  const double exact = discrete_map_restitution(0.01 + 0.37 * dt, 1.0, 2e5, 50, 1.0, 1.0, dt, sim.time());
  EXPECT_NEAR(sim.system().velocity[0].z, exact, 1e-9);
}

}  // namespace
}  // namespace jammap
