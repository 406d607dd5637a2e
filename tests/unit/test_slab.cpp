// Small sheared slabs between rough plates: the Coulomb cone at every contact and
// step, and force balance of a jammed packing.
#include <gtest/gtest.h>

#include <cmath>

#include "observables.h"
#include "prepare.h"
#include "protocol.h"
#include "test_support.h"

namespace jammap {
namespace {

Scene small_slab(double phi, std::uint64_t seed) { return testing::small_slab(phi, seed, {6, 6, 5}, 1e-10); }

Simulation sheared(const Scene& scene, const StateRecord& start, double sigma, double drag = 0) {
  return Simulation(System::from_record(start), testing::shear_settings(scene.contact, sigma, 1e-4, drag));
}

TEST(ShearedSlab, TangentialForceStaysInsideCoulombCone) {
  const Scene scene = small_slab(0.62, 5);
  const PreparedState prepared = prepare_packing(scene);
  ASSERT_GT(prepared.state.position.size(), 150u);
  Simulation sim = sheared(scene, prepared.state, 0.5);
  std::vector<ContactRecord> contacts;
  std::size_t checked = 0, at_cap = 0;
  const double mu = scene.contact.mu;
  for (int k = 0; k < 20000; ++k) {
    contacts.clear();
    sim.step(true, &contacts);
    for (const ContactRecord& c : contacts) {
      const double fn = std::hypot(c.normal_force[0], c.normal_force[1], c.normal_force[2]);
      const double ft = std::hypot(c.tangential_force[0], c.tangential_force[1], c.tangential_force[2]);
      ASSERT_LE(ft, mu * fn * (1 + 1e-12)) << "step " << k << " pair " << c.pair[0] << "-" << c.pair[1];
      at_cap += ft > mu * fn * (1 - 1e-9);
      ++checked;
    }
  }
  EXPECT_GT(checked, 100000u);
  EXPECT_GT(at_cap, 100u);  // sliding contacts were exercised, not only stuck ones
  EXPECT_GT(std::abs(sim.system().top.motion.unwrapped(0, scene.system.box)), 1e-6);
}

TEST(ShearedSlab, JammedPackingTransmitsTheAppliedStress) {
  // Dense enough to jam at once; at rest, the grains push on the bottom plate with
  // exactly the stress applied to the top plate. A test-only drag on the grains
  // (zero at rest, so it cannot carry stress) shortens the ringing from ~100 tau.
  const Scene scene = small_slab(0.66, 3);
  const PreparedState prepared = prepare_packing(scene);
  const double sigma = 0.05;
  Simulation sim = sheared(scene, prepared.state, sigma, 5.0);
  double speed = 0;
  for (int k = 0; k < 400000; ++k) {
    sim.step(k % 1000 == 999);
    if (k % 1000 != 999) continue;
    speed = std::hypot(sim.system().top.motion.velocity[0], sim.system().top.motion.velocity[1]);
    if (sim.time() > 5 && speed < 1e-7) break;
  }
  ASSERT_LT(speed, 1e-7) << "the packing did not come to rest";
  const SeriesRow row = series_row(sim);
  EXPECT_NEAR(row.bottom_wall_stress[0], sigma, 1e-3 * sigma);
  EXPECT_NEAR(-row.top_wall_stress[0], sigma, 1e-3 * sigma);
  EXPECT_NEAR(row.bottom_wall_stress[1], 0, 1e-3 * sigma);
}

}  // namespace
}  // namespace jammap
