// Spatial reordering moves grains in memory only: output stays in original ids, the
// physics is the same to round-off (the order of force sums changes), springs follow
// their pairs, and a checkpoint taken between reorderings resumes bit for bit.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>

#include "checkpoint.h"
#include "test_support.h"

namespace jammap {
namespace {

// A thin skin, so that the sheared packing is relisted (and reordered) often.
SimulationSettings sheared(int reorder_every) {
  SimulationSettings s = testing::shear_settings(testing::paper_contact(0.8), 0.5);
  s.skin = 1e-4;
  s.reorder_every = reorder_every;
  return s;
}

bool is_identity(const std::vector<std::uint32_t>& id) {
  for (std::size_t k = 0; k < id.size(); ++k)
    if (id[k] != k) return false;
  return true;
}

TEST(Reordering, SwappedEndsNegateShiftAndSpring) {
  PairList list;
  list.pairs = {{0, 2, image_code(1), image_code(-1)}, {1, 2, 0, 0}, {1, 7, 0, 0}};  // 7: a plate sphere (3 grains)
  list.shifts = ImageShifts(4, 5);
  set_springs_per_pair(list, {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}});
  rename_grains(list, {2, 0, 1}, 3);  // grain 0 -> 2, 1 -> 0, 2 -> 1
  const std::vector<Vec3> spring = springs_per_pair(list);
  ASSERT_EQ(list.pairs.size(), 3u);
  // (0, 2) became (2, 1), stored as (1, 2) with r, and so shift and spring, negated.
  EXPECT_EQ(list.pairs[0].key(), (std::uint64_t{0} << 32) | 1);  // was (1, 2)
  EXPECT_EQ(spring[0], (Vec3{4, 5, 6}));
  EXPECT_EQ(list.pairs[1].key(), (std::uint64_t{0} << 32) | 7);  // was (1, 7): plate id kept
  EXPECT_EQ(spring[1], (Vec3{7, 8, 9}));
  EXPECT_EQ(list.pairs[2].key(), (std::uint64_t{1} << 32) | 2);
  // Shifts were (-4, +5): now (+4, -5).
  EXPECT_EQ(list.shifts.x[list.pairs[2].image_x], 4.0);
  EXPECT_EQ(list.shifts.y[list.pairs[2].image_y], -5.0);
  EXPECT_EQ(spring[2], (Vec3{-1, -2, -3}));
}

TEST(Reordering, EveryBuildAgreesWithNeverToRoundOffInOriginalIds) {
  const StateRecord start = testing::quick_packing({8, 8, 5}, 0.64);
  Simulation never(System::from_record(start), sheared(0));
  Simulation always(System::from_record(start), sheared(1));
  // The initial state: same forces on the same (original) grains, sums reordered.
  EXPECT_TRUE(is_identity(never.stored_system().grain_id));
  EXPECT_FALSE(is_identity(always.stored_system().grain_id));
  for (int k = 0; k < 300; ++k) {
    never.step();
    always.step();
  }
  EXPECT_GT(always.neighbour_builds(), 3u);  // reordered more than once
  const System &a = never.system(), &b = always.system();
  ASSERT_EQ(a.n_grains, b.n_grains);
  double scale = 0, worst_force = 0, worst_position = 0;
  for (std::size_t i = 0; i < a.n_grains; ++i) scale = std::max(scale, norm(a.force[i]));
  for (std::size_t i = 0; i < a.n_grains; ++i) {
    worst_force = std::max(worst_force, norm(a.force[i] - b.force[i]));
    worst_position = std::max(worst_position, norm(a.position[i] - b.position[i]));
  }
  // Round-off of reordered sums (1e-16 relative per step), not yet amplified by chaos.
  EXPECT_LT(worst_position, 1e-12);
  EXPECT_LT(worst_force / scale, 1e-9);
  EXPECT_EQ(a.top.motion.image, b.top.motion.image);
  EXPECT_NEAR(a.top.motion.frac[0], b.top.motion.frac[0], 1e-12);

  // Records come out in original ids, grain by grain, whatever the memory order.
  const StateRecord ra = never.stored_system().to_record(0, 0), rb = always.stored_system().to_record(0, 0);
  for (std::size_t i = 0; i < a.n_grains; ++i) {
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(ra.position[i][c], rb.position[i][c], 1e-12) << i;
    ASSERT_EQ(rb.position[i][0], b.position[i].x) << i;  // system() is the original order
  }
  // Contact records: the same pairs in the same order, forces to round-off.
  std::vector<ContactRecord> ca, cb;
  never.measure(&ca);
  always.measure(&cb);
  ASSERT_EQ(ca.size(), cb.size());
  ASSERT_GT(ca.size(), 100u);
  for (std::size_t c = 0; c < ca.size(); ++c) {
    ASSERT_EQ(ca[c].pair, cb[c].pair) << c;
    for (int d = 0; d < 3; ++d) {
      ASSERT_NEAR(ca[c].normal_force[d], cb[c].normal_force[d], 1e-9 * scale);
      ASSERT_NEAR(ca[c].tangential_force[d], cb[c].tangential_force[d], 1e-9 * scale);
    }
  }
  // The springs, listed in original ids, match pair for pair.
  const auto &la = never.neighbour_lists().grain_grain, &lb = always.neighbour_lists().grain_grain;
  const std::vector<Vec3> sa = springs_per_pair(la), sb = springs_per_pair(lb);
  std::size_t live = 0;
  for (std::size_t p = 0, q = 0; p < la.pairs.size(); ++p) {
    while (q < lb.pairs.size() && lb.pairs[q].key() < la.pairs[p].key()) ++q;
    if (norm(sa[p]) == 0) continue;
    ASSERT_TRUE(q < lb.pairs.size() && lb.pairs[q].key() == la.pairs[p].key());
    ASSERT_LT(norm(sa[p] - sb[q]), 1e-9 * norm(sa[p]));
    ++live;
  }
  EXPECT_GT(live, 50u);
}

// A snapshot's record array by array (frame_header, record_grain_array) is to_record's,
// bit for bit, in original ids, for reordered grains whose positions left the box.
TEST(Reordering, RecordArrayByArrayIsTheWholeRecord) {
  const StateRecord start = testing::quick_packing({8, 8, 5}, 0.64);
  Simulation sim(System::from_record(start), sheared(1));
  for (int k = 0; k < 200; ++k) sim.step();
  ASSERT_GT(sim.neighbour_builds(), 1u);
  System s = sim.stored_system();
  ASSERT_FALSE(is_identity(s.grain_id));
  s.position[3].x += 2 * s.box[0];  // unwrapped, as between builds
  const StateRecord whole = s.to_record(sim.step_count(), sim.time());
  StateRecord parts = s.frame_header(sim.step_count(), sim.time());
  EXPECT_TRUE(parts.position.empty() && parts.bottom_plate.empty());
  EXPECT_EQ(parts.box, whole.box);
  EXPECT_EQ(parts.step, whole.step);
  EXPECT_EQ(parts.time, whole.time);
  EXPECT_EQ(parts.grain_diameter, whole.grain_diameter);
  EXPECT_EQ(parts.top_mass, whole.top_mass);
  EXPECT_EQ(parts.top.frac, whole.top.frac);
  EXPECT_EQ(parts.top.image, whole.top.image);
  for (GrainArray array : kGrainArrays) s.record_grain_array(array, parts);
  ASSERT_EQ(parts.position.size(), whole.position.size());
  EXPECT_EQ(std::memcmp(parts.position.data(), whole.position.data(), whole.position.size() * sizeof(Triple)), 0);
  EXPECT_EQ(parts.image, whole.image);
  EXPECT_EQ(std::memcmp(parts.velocity.data(), whole.velocity.data(), whole.velocity.size() * sizeof(Triple)), 0);
  EXPECT_EQ(std::memcmp(parts.angular_velocity.data(), whole.angular_velocity.data(),
                        whole.angular_velocity.size() * sizeof(Triple)),
            0);
  const std::size_t moved = s.grain_id[3];
  EXPECT_EQ(whole.image[moved][0], s.image[3][0] + 2);  // wrapped in the record, the wrap counted
}

// The cell lists are scratch of a build: none held between builds (the run's memory).
TEST(Reordering, BuilderHoldsNoCellListsBetweenBuilds) {
  System s = System::from_record(testing::quick_packing({8, 8, 5}, 0.64));
  NeighbourBuilder builder(0.2, true, 1);
  NeighbourLists lists;
  builder.build(s, lists);
  builder.build(s, lists);  // reordering and carrying springs over
  EXPECT_GT(lists.grain_grain.pairs.size(), s.n_grains);
  EXPECT_EQ(builder.scratch_capacity_bytes(), 0u);
  EXPECT_EQ(builder.position_at_build().size(), s.n_grains);
}

TEST(Reordering, ResumeAcrossReorderingsIsBitwise) {
  const StateRecord start = testing::quick_packing({6, 6, 5}, 0.62);
  const SimulationSettings settings = sheared(1);
  Simulation straight(System::from_record(start), settings);
  for (int k = 0; k < 2000; ++k) straight.step();
  Simulation first(System::from_record(start), settings);
  for (int k = 0; k < 900; ++k) first.step();
  const std::string path = (std::filesystem::temp_directory_path() / "jammap_reorder_test.state.h5").string();
  write_checkpoint(path, {first.state(), RunProgress{}, {{"scene", 1}}, {{"source", "test"}}, {}});
  Checkpoint back = read_checkpoint(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.simulation.system.grain_id, first.stored_system().grain_id);
  Simulation resumed(std::move(back.simulation), settings);
  for (int k = 0; k < 1100; ++k) resumed.step();
  EXPECT_GT(straight.neighbour_builds(), 3u);
  EXPECT_GT(straight.neighbour_builds(), first.neighbour_builds());  // reorderings after the checkpoint
  EXPECT_EQ(straight.stored_system().grain_id, resumed.stored_system().grain_id);
  const System &a = straight.system(), &b = resumed.system();
  for (std::size_t i = 0; i < a.n_grains; ++i) {
    ASSERT_EQ(a.position[i], b.position[i]) << i;
    ASSERT_EQ(a.velocity[i], b.velocity[i]) << i;
    ASSERT_EQ(a.angular_velocity[i], b.angular_velocity[i]) << i;
    ASSERT_EQ(a.force[i], b.force[i]) << i;
  }
}

}  // namespace
}  // namespace jammap
