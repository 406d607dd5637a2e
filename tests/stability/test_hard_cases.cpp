// The hard cases of the engine (issue 3): each asserts physics, not only "no crash".
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "contact_numbers.h"
#include "plates.h"
#include "observables.h"
#include "prepare.h"
#include "protocol.h"
#include "random.h"
#include "test_support.h"

namespace jammap {
namespace {

using testing::free_grains;
using testing::paper_contact;
using testing::settings_for;

using testing::small_slab;

SimulationSettings sheared(const ContactSpec& c, double sigma, double dt = 1e-4, double drag = 0) {
  return testing::shear_settings(c, sigma, dt, drag);
}

bool all_finite(const System& s) {
  for (std::size_t i = 0; i < s.n_grains; ++i)
    for (const Vec3* v : {&s.position[i], &s.velocity[i], &s.angular_velocity[i], &s.force[i]})
      if (!std::isfinite(v->x) || !std::isfinite(v->y) || !std::isfinite(v->z)) return false;
  return true;
}

TEST(HardCases, TinyOverlapsStillBalanceForces) {
  // sigma = 1e-4 on a jammed packing: the shear force is 1e-4 l_x l_y, against normal
  // forces orders of magnitude larger. A test-only drag (zero at rest) ends the ringing.
  const Scene scene = small_slab(0.66, 3);
  const PreparedState prepared = prepare_packing(scene);
  const double sigma = 1e-4;
  Simulation sim(System::from_record(prepared.state), sheared(scene.contact, sigma, 1e-4, 5.0));
  double speed = 1;
  while (sim.time() < 40 && !(sim.time() > 5 && speed < 1e-10)) {
    for (int k = 0; k < 999; ++k) sim.step();
    sim.step(true);
    speed = std::hypot(sim.system().top.motion.velocity[0], sim.system().top.motion.velocity[1]);
  }
  ASSERT_LT(speed, 1e-10);
  const SeriesRow row = series_row(sim);
  EXPECT_NEAR(row.bottom_wall_stress[0], sigma, 1e-3 * sigma);
  EXPECT_NEAR(-row.top_wall_stress[0], sigma, 1e-3 * sigma);
  EXPECT_GT(std::abs(sim.system().top.motion.unwrapped(0, scene.system.box)), 0);
}

TEST(HardCases, OverCompressedStartRelaxesStably) {
  // phi = 0.70 requested: far above frictionless jamming; the inflated packing is
  // strongly compressed but must relax to a finite, quiet state, and then shear stably.
  const Scene scene = small_slab(0.70, 4);
  const PreparedState prepared = prepare_packing(scene);
  EXPECT_TRUE(prepared.summary.relaxed);
  const double overlap = prepared.summary.max_overlap_estimate;
  EXPECT_GT(overlap, 1e-3);  // it really is over-compressed
  EXPECT_LT(overlap, 0.1);   // but no grain sits inside another
  Simulation sim(System::from_record(prepared.state), sheared(scene.contact, 0.5));
  sim.step(true);
  const double e0 = sim.kinetic_energy() + sim.last_observation().elastic_energy;
  double highest = e0;
  for (int k = 0; k < 20000; ++k) {
    sim.step(k % 100 == 0);
    if (k % 100 == 0) highest = std::max(highest, sim.kinetic_energy() + sim.last_observation().elastic_energy);
  }
  EXPECT_TRUE(all_finite(sim.system()));
  // The work of sigma over the plate's small slip is all that may add energy.
  const double work = 0.5 * 36 * std::abs(sim.system().top.motion.unwrapped(0, scene.system.box)) + 1e-9;
  EXPECT_LT(highest, e0 + work * 1.01 + 1e-6 * e0);
}

// A jammed packing with damping off and small random velocities, stepped at 0.9 of the
// velocity-Verlet bound for 1e6 steps: the energy stays within a few percent.
double energy_growth_near_stability_limit(double mu, std::int64_t steps) {
  Scene scene = small_slab(0.66, 5, {5, 5, 4});
  const PreparedState prepared = prepare_packing(scene);
  StateRecord start = prepared.state;
  Random rng(9, RandomStream::grains);
  for (auto& v : start.velocity)
    v = {1e-3 * (rng.uniform() - 0.5), 1e-3 * (rng.uniform() - 0.5), 1e-3 * (rng.uniform() - 0.5)};
  ContactSpec c = paper_contact(mu);
  c.gamma_n = 0;
  const double dt = 0.9 * stable_time_step(c.k_n);
  SimulationSettings settings = settings_for(c, dt);
  settings.top_plate_free = false;  // closed system: no work done on it
  Simulation sim(System::from_record(start), settings);
  const double e0 = sim.kinetic_energy() + sim.last_observation().elastic_energy;
  double highest = e0;
  for (std::int64_t k = 0; k < steps; ++k) {
    const bool observe = k % 1000 == 0;
    sim.step(observe);
    if (observe) highest = std::max(highest, sim.kinetic_energy() + sim.last_observation().elastic_energy);
  }
  EXPECT_TRUE(all_finite(sim.system()));
  return highest / e0;
}

TEST(HardCases, StepNearStabilityLimitFrictionless) {
  EXPECT_LT(energy_growth_near_stability_limit(0.0, 1000000), 1.05);
}

TEST(HardCases, StepNearStabilityLimitFrictional) {
  // Friction only dissipates (sliding) or stores (springs): no growth either.
  EXPECT_LT(energy_growth_near_stability_limit(0.8, 1000000), 1.05);
}

using Spring = CoulombSpring<CoulombCap::total, SpringRotation::project>;

TEST(HardCases, LongStuckContactStaysOnTheTangentPlaneAndInsideTheCone) {
  // 1e6 steps of a rolling-like contact: the normal turns steadily (0.1 rad/tau about
  // y) while the contact point jiggles tangentially below the Coulomb limit.
  Spring s;
  const double dt = 1e-4, fn = 1.0;
  Vec3 u{};
  double worst_normal_part = 0;
  for (int k = 0; k < 1000000; ++k) {
    const double a = 0.1 * k * dt;
    const Vec3 n{std::sin(a), 0, std::cos(a)};
    const Vec3 t1{std::cos(a), 0, -std::sin(a)};
    const Vec3 slip = (1e-9 * std::sin(0.01 * k)) * t1;
    u = s.advance_spring(u, n, slip);
    const Vec3 ft = s.force(u, {}, 0.5, fn, fn);
    ASSERT_LE(norm(ft), s.mu * fn * (1 + 1e-12)) << k;
    worst_normal_part = std::max(worst_normal_part, std::abs(dot(u, n)));
  }
  EXPECT_LT(worst_normal_part, 1e-18);
  EXPECT_GT(norm(u), 0);
  EXPECT_LT(s.k_t * norm(u), 0.5 * s.mu * fn);  // stuck throughout: never reached the cap
}

TEST(HardCases, LongSlidingContactStaysOnTheCone) {
  // 1e6 steps of steady sliding at 0.1 D/tau under a slowly varying normal force:
  // |F_t| = mu |F_n| at every step, opposite to the slip.
  Spring s;
  const double dt = 1e-4;
  const Vec3 n{0, 0, 1};
  Vec3 u{};
  int capped = 0;
  for (int k = 0; k < 1000000; ++k) {
    const double fn = 1.0 + 0.5 * std::sin(1e-4 * k);
    u = s.advance_spring(u, n, {0.1 * dt, 0, 0});
    const Vec3 ft = s.force(u, {}, 0.5, fn, fn);
    if (k > 1000) {
      ASSERT_NEAR(norm(ft), s.mu * fn, 1e-12 * s.mu * fn) << k;
      ASSERT_LT(ft.x, 0);
      ++capped;
    }
  }
  EXPECT_EQ(capped, 1000000 - 1001);
}

// A grain hitting the rough bottom plate at angle theta from the normal, speed 1,
// with friction, for 10 tau (it bumps along several plate spheres): kinetic + elastic
// energy may never rise above its initial value by more than the integration error.
double worst_energy_rise(double theta_degrees, double gamma_n, double dt = 1e-4) {
  PlateSpec plate;
  Random rng(17, RandomStream::bottom_plate);
  StateRecord r;
  r.box = {8, 8, 8};
  for (const Vec3& p : make_rough_plate(plate, 8, 8, -0.5, rng)) r.bottom_plate.push_back({p.x, p.y, p.z});
  const double th = theta_degrees * M_PI / 180;
  r.position = {{4.1, 3.9, 0.62}};  // just above the plate's bumps (tops at 0 +- 0.1)
  r.image = {{0, 0, 0}};
  r.velocity = {{std::sin(th), 0.3 * std::sin(th), -std::cos(th)}};
  r.angular_velocity = {{0, 0, 0}};
  ContactSpec contact = paper_contact(0.8);
  contact.gamma_n = gamma_n;
  SimulationSettings settings = settings_for(contact, dt);
  settings.top_plate_free = false;
  Simulation sim(System::from_record(r), settings);
  const double e0 = sim.kinetic_energy() + sim.last_observation().elastic_energy;
  double worst = 0;
  std::size_t contact_steps = 0;
  for (int k = 0; k < static_cast<int>(10.0 / dt); ++k) {
    sim.step(true);
    worst = std::max(worst, (sim.kinetic_energy() + sim.last_observation().elastic_energy - e0) / e0);
    contact_steps += sim.last_observation().contacts_bottom;
  }
  EXPECT_TRUE(all_finite(sim.system()));
  EXPECT_GT(contact_steps, 10u) << "the grain never touched the plate at " << theta_degrees << " degrees";
  return worst;
}

TEST(HardCases, GrazingFrictionalImpactsOnThePlateNeverGainEnergy) {
  // Damped (the paper's gamma_n): never a rise. Undamped: only the Coulomb slip
  // dissipates, so energy wrongly created by the tangential spring would show; what
  // remains is velocity-Verlet error at contact onsets (measured up to 2.9e-4 at
  // dt = 1e-4, the same with mu = 0), which must vanish as the step shrinks (< 1e-5 at
  // dt = 2.5e-5) rather than persist as a systematic gain.
  for (double theta : {0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 85.0, 89.0}) {
    const double damped = worst_energy_rise(theta, 50), undamped = worst_energy_rise(theta, 0);
    const double undamped_fine = worst_energy_rise(theta, 0, 2.5e-5);
    EXPECT_LE(damped, 1e-12) << "impact at " << theta << " degrees";
    EXPECT_LT(undamped, 5e-4) << "undamped impact at " << theta << " degrees";
    EXPECT_LT(undamped_fine, 2e-5) << "undamped impact at " << theta << " degrees, dt = 2.5e-5";
    std::printf(
        "impact at %4.0f degrees: largest relative energy rise %.1e (damped), %.1e (undamped), %.1e "
        "(undamped, dt/4)\n",
        theta, damped, undamped, undamped_fine);
  }
}

TEST(HardCases, HeadOnFrictionalImpactAndExactTouchHaveNoNaN) {
  // Zero tangential velocity: the tangential direction is undefined; nothing may divide by it.
  Simulation head_on(free_grains({10, 10, 10}, {{4, 5, 5}, {5.01, 5, 5}}, {{1, 0, 0}, {-1, 0, 0}}),
                     settings_for(paper_contact(0.8), 1e-4));
  for (int k = 0; k < 300; ++k) head_on.step(true);
  EXPECT_TRUE(all_finite(head_on.system()));
  EXPECT_EQ(head_on.system().angular_velocity[0], Vec3{});
  // Exactly touching (|r| = D), at rest: no contact, no force, nothing undefined.
  Simulation touching(free_grains({10, 10, 10}, {{4, 5, 5}, {5, 5, 5}}, {{0, 0, 0}, {0, 0, 0}}),
                      settings_for(paper_contact(0.8), 1e-4));
  for (int k = 0; k < 10; ++k) touching.step(true);
  EXPECT_TRUE(all_finite(touching.system()));
  EXPECT_EQ(touching.last_observation().contacts_grain_grain, 0u);
  EXPECT_EQ(touching.system().force[0], Vec3{});
}

TEST(HardCases, PlateFarThroughPeriodicImagesMovesAsNearTheOrigin) {
  // The same sheared slab with the top plate 1e4 D (625 boxes) away: the grains and
  // the plate's motion relative to its start must be bit for bit the same.
  const Scene scene = small_slab(0.62, 6);
  const PreparedState prepared = prepare_packing(scene);
  StateRecord far = prepared.state;
  far.top.image[0] += 625;
  Simulation near_sim(System::from_record(prepared.state), sheared(scene.contact, 0.5));
  Simulation far_sim(System::from_record(far), sheared(scene.contact, 0.5));
  for (int k = 0; k < 5000; ++k) {
    near_sim.step();
    far_sim.step();
  }
  const System &a = near_sim.system(), &b = far_sim.system();
  for (std::size_t i = 0; i < a.n_grains; ++i) {
    ASSERT_EQ(a.position[i], b.position[i]);
    ASSERT_EQ(a.velocity[i], b.velocity[i]);
  }
  EXPECT_EQ(a.top.motion.frac, b.top.motion.frac);
  EXPECT_EQ(b.top.motion.image[0] - a.top.motion.image[0], 625);
  const double moved_near =
      a.top.motion.unwrapped(0, scene.system.box) - prepared.state.top.unwrapped(0, scene.system.box);
  EXPECT_GT(std::abs(moved_near), 1e-4);  // the plate did move
}

}  // namespace
}  // namespace jammap
