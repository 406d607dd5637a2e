// Plates cut from a disordered packing (packing_plates.h): deterministic from the seed,
// a slab of the stated thickness at a disordered packing's density, seamless across the
// periodic boundary, sealed against grains, and rigid under shear.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "packing_plates.h"
#include "prepare.h"
#include "test_support.h"

namespace jammap {
namespace {

Scene packing_plate_scene(std::uint64_t seed, double thickness = 1, Triple box = {6, 6, 5}) {
  Scene s = testing::small_slab(0.6, seed, box);
  s.plates.construction = PlateConstruction::packing;
  s.plates.thickness = thickness;
  return s;
}

Vec3 periodic(Vec3 r, double lx, double ly) {
  r.x -= lx * std::round(r.x / lx);
  r.y -= ly * std::round(r.y / ly);
  return r;
}

// Global bond-orientational order Q6 (Steinhardt et al. 1983) of the bonds shorter than
// `bond` from the spheres `from` to the spheres `to` (periodic in x, y), by the addition
// theorem: Q6^2 = <P6(b . b')> over all pairs of bond directions. FCC gives 0.575, a
// random packing ~ 1/sqrt(bonds) plus its residual order (< 0.1 for hundreds of bonds).
double bond_order_q6(const std::vector<Vec3>& from, const std::vector<Vec3>& to, double lx, double ly,
                     double bond = 1.2) {
  std::vector<Vec3> dirs;
  for (const Vec3& a : from)
    for (const Vec3& b : to) {
      const Vec3 r = periodic(a - b, lx, ly);
      const double d = std::sqrt(norm2(r));
      if (d > 1e-9 && d < bond) dirs.push_back(r * (1 / d));
    }
  auto p6 = [](double x) {
    const double x2 = x * x;
    return (231 * x2 * x2 * x2 - 315 * x2 * x2 + 105 * x2 - 5) / 16;
  };
  double sum = 0;
  for (const Vec3& a : dirs)
    for (const Vec3& b : dirs) sum += p6(dot(a, b));
  return std::sqrt(std::max(0.0, sum) / (static_cast<double>(dirs.size()) * static_cast<double>(dirs.size())));
}

std::vector<Vec3> to_vec3(const std::vector<Triple>& v) {
  std::vector<Vec3> out;
  for (const Triple& t : v) out.push_back({t[0], t[1], t[2]});
  return out;
}

TEST(PackingPlates, DeterministicFromTheSeed) {
  const PlatePair a = cut_plates_from_packing(packing_plate_scene(3));
  const PlatePair b = cut_plates_from_packing(packing_plate_scene(3));
  const PlatePair c = cut_plates_from_packing(packing_plate_scene(4));
  ASSERT_EQ(a.bottom.size(), b.bottom.size());
  ASSERT_EQ(a.top.size(), b.top.size());
  EXPECT_EQ(std::memcmp(a.bottom.data(), b.bottom.data(), a.bottom.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.top.data(), b.top.data(), a.top.size() * sizeof(Vec3)), 0);
  // Another seed, other plates; and the two plates of one scene are different slabs.
  EXPECT_TRUE(a.bottom.size() != c.bottom.size() || std::memcmp(a.bottom.data(), c.bottom.data(), a.bottom.size() * sizeof(Vec3)) != 0);
  EXPECT_NE(a.bottom[0].x, a.top[0].x);
}

TEST(PackingPlates, NotAFunctionOfTheContactParametersOrPreset) {
  // The recipe fixes its own dynamics: a stiffer scene gets the same plates.
  Scene stiff = packing_plate_scene(5);
  stiff.contact.k_n = 2e5;
  stiff.integration.dt_over_tc = 1.0 / 50;
  const PlatePair a = cut_plates_from_packing(packing_plate_scene(5)), b = cut_plates_from_packing(stiff);
  ASSERT_EQ(a.bottom.size(), b.bottom.size());
  EXPECT_EQ(std::memcmp(a.bottom.data(), b.bottom.data(), a.bottom.size() * sizeof(Vec3)), 0);
}

TEST(PackingPlates, SlabOfTheStatedThicknessAtADisorderedPackingsDensity) {
  for (double t : {1.0, 2.0}) {
    const Scene scene = packing_plate_scene(7, t, {10, 10, 5});
    const PlatePair p = cut_plates_from_packing(scene);
    const double lx = scene.system.box[0], ly = scene.system.box[1], lz = scene.system.box[2];
    double lo = INFINITY, hi = -INFINITY;
    for (const Vec3& c : p.bottom) lo = std::min(lo, c.z), hi = std::max(hi, c.z);
    // Centres fill [-1/2 - t, -1/2): within one mean spacing (~0.02 D here) of both faces.
    EXPECT_GE(lo, -0.5 - t);
    EXPECT_LT(hi, -0.5);
    EXPECT_GT(hi - lo, t - 0.1) << "t = " << t;
    for (const Vec3& c : p.top) {
      EXPECT_GE(c.z, lz + 0.5);
      EXPECT_LT(c.z, lz + 0.5 + t);
    }
    // phi of the slab from its centres: a random dense packing's (random loose 0.55,
    // frictionless random close packing 0.64), far from FCC's 0.74. The recipe packs at
    // 0.62 between rough walls, which leaves the bulk at 0.63-0.64; a slab 1 D thick of
    // 10 x 10 D holds ~120 centres, whose count scatters by ~0.02 in phi with where the
    // window falls on the packing's structure (measured 0.57-0.65 over 8 slabs of 8 x 8).
    double sum = 0;
    for (const auto* slab : {&p.bottom, &p.top}) {
      const double phi = static_cast<double>(slab->size()) * (M_PI / 6) / (lx * ly * t);
      EXPECT_GT(phi, 0.55) << "t = " << t;
      EXPECT_LT(phi, 0.67) << "t = " << t;
      sum += phi;
    }
    EXPECT_GT(sum / 2, 0.59) << "t = " << t;
    EXPECT_LT(sum / 2, 0.655) << "t = " << t;
  }
}

TEST(PackingPlates, NoCrystallineOrder) {
  const Scene scene = packing_plate_scene(7, 1, {8, 8, 5});
  const Scene recipe = plate_packing_scene(scene);
  const PreparedState packing = prepare_packing(recipe, 1);
  const std::vector<Vec3> all = to_vec3(packing.state.position);
  // The bonds of the bottom slab's spheres in the packing they were cut from (a thin
  // slab alone would have mostly in-plane bonds, which Q6 reads as order).
  std::vector<Vec3> slab;
  for (const Vec3& c : all)
    if (c.z >= kPlatePackingMargin && c.z < kPlatePackingMargin + 1) slab.push_back(c);
  ASSERT_GT(slab.size(), 50u);
  const double q6 = bond_order_q6(slab, all, 8, 8);
  EXPECT_LT(q6, 0.15);
  // The same measure on an FCC slab (lattice constant sqrt 2, nearest neighbours at D):
  // the test could fail, and would on a lattice.
  std::vector<Vec3> fcc;
  const double a = std::sqrt(2.0);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 3; ++k)
        for (const Vec3& b : {Vec3{0, 0, 0}, Vec3{0.5, 0.5, 0}, Vec3{0.5, 0, 0.5}, Vec3{0, 0.5, 0.5}})
          fcc.push_back({(i + b.x) * a, (j + b.y) * a, (k + b.z) * a});
  EXPECT_GT(bond_order_q6(fcc, fcc, 6 * a, 6 * a), 0.45);
}

TEST(PackingPlates, SeamlessAcrossThePeriodicBoundary) {
  const Scene scene = packing_plate_scene(9, 1, {8, 8, 5});
  const PlatePair p = cut_plates_from_packing(scene);
  const double lx = scene.system.box[0], ly = scene.system.box[1];
  for (const auto* slab : {&p.bottom, &p.top}) {
    double closest_across = INFINITY, closest_inside = INFINITY;
    std::size_t across = 0;
    for (std::size_t i = 0; i < slab->size(); ++i)
      for (std::size_t j = i + 1; j < slab->size(); ++j) {
        const Vec3 raw = (*slab)[i] - (*slab)[j], r = periodic(raw, lx, ly);
        const double d = std::sqrt(norm2(r));
        const bool wraps = r.x != raw.x || r.y != raw.y;
        if (d < 1.2) across += wraps;
        (wraps ? closest_across : closest_inside) = std::min(wraps ? closest_across : closest_inside, d);
      }
    // Neighbours across the boundary exist (the slab continues into its image) and
    // overlap no more than those inside: the recipe's relaxed frictionless packing
    // overlaps by 3e-3 D at most (measured; plate spheres never meet each other in a
    // run), while a seam would put spheres 0.1-1 D into each other or leave a gap.
    EXPECT_GT(across, 20u);
    EXPECT_GT(closest_across, 1 - 1e-2);
    EXPECT_GT(closest_inside, 1 - 1e-2);
    // No gap either: no vertical channel a grain fits through, the boundary included
    // (1 D slabs: 0.82-0.96 D measured over 14 slabs).
    EXPECT_LT(widest_vertical_channel(*slab, lx, ly), 0.98);
  }
}

TEST(PackingPlates, TooThinASlabIsRefusedNamingTheField) {
  try {
    cut_plates_from_packing(packing_plate_scene(3, 0.1));
    FAIL() << "a 0.1 D slab has holes a grain falls through";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("plates.thickness: expected a slab thick enough to hold the grains", 0), 0u)
        << e.what();
  }
}

TEST(PackingPlates, PreparedPackingHoldsItsGrainsAndThePlateMovesRigidly) {
  const Scene scene = packing_plate_scene(11, 1, {6, 6, 5});
  const PreparedState prepared = prepare_packing(scene);
  const StateRecord& s = prepared.state;
  ASSERT_GT(s.bottom_plate.size(), 30u);
  ASSERT_GT(s.top_plate_reference.size(), 30u);
  EXPECT_EQ(s.top_mass, static_cast<double>(s.top_plate_reference.size()));  // paper: the sum of its spheres
  Simulation sim(System::from_record(s), testing::shear_settings(scene.contact, 0.5, 1e-4));
  const System before = sim.system();
  for (int k = 0; k < 5000; ++k) sim.step();
  const System after = sim.system();
  const double lx = s.box[0], ly = s.box[1], lz = s.box[2];
  const double moved = after.top.motion.unwrapped(0, s.box);
  EXPECT_GT(std::abs(moved), 1e-3);  // the plate was driven
  // Every top sphere moved by the plate's displacement (mod the period), the bottom
  // plate not at all: relative positions within each plate are unchanged.
  for (std::size_t k = after.top_begin(); k < after.n_particles(); ++k) {
    const Vec3 d = periodic(after.position[k] - before.position[k], lx, ly);
    const Vec3 expected = periodic(Vec3{moved - before.top.motion.unwrapped(0, s.box),
                                        after.top.motion.unwrapped(1, s.box) - before.top.motion.unwrapped(1, s.box), 0},
                                   lx, ly);
    EXPECT_NEAR(d.x, expected.x, 1e-12);
    EXPECT_NEAR(d.y, expected.y, 1e-12);
    EXPECT_EQ(d.z, 0.0);
  }
  for (std::size_t k = after.bottom_begin(); k < after.top_begin(); ++k)
    EXPECT_EQ(std::memcmp(&after.position[k], &before.position[k], sizeof(Vec3)), 0);
  // The grains stayed between the plates.
  for (std::size_t k = 0; k < after.n_grains; ++k) {
    EXPECT_GT(after.position[k].z, -0.5);
    EXPECT_LT(after.position[k].z, lz + 0.5);
  }
}

}  // namespace
}  // namespace jammap
