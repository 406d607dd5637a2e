// run(N + M) == run(N) + checkpoint + resume + run(M), bit for bit.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "checkpoint.h"
#include "prepare.h"
#include "protocol.h"
#include "run_file.h"
#include "test_support.h"

namespace jammap {
namespace {

SimulationSettings sheared_settings(double mu) { return testing::shear_settings(testing::paper_contact(mu), 0.5); }

StateRecord small_packing() { return testing::quick_packing({6, 6, 5}, 0.62); }

void expect_bitwise_equal(const System& a, const System& b) {
  ASSERT_EQ(a.n_grains, b.n_grains);
  for (std::size_t i = 0; i < a.n_grains; ++i) {
    ASSERT_EQ(a.position[i], b.position[i]) << i;
    ASSERT_EQ(a.velocity[i], b.velocity[i]) << i;
    ASSERT_EQ(a.angular_velocity[i], b.angular_velocity[i]) << i;
    ASSERT_EQ(a.force[i], b.force[i]) << i;
  }
  EXPECT_EQ(a.top.motion.frac, b.top.motion.frac);
  EXPECT_EQ(a.top.motion.velocity, b.top.motion.velocity);
}

TEST(Checkpoint, ResumedRunIsBitwiseTheUninterruptedOne) {
  const StateRecord start = small_packing();
  const SimulationSettings settings = sheared_settings(0.8);
  Simulation straight(System::from_record(start), settings);
  for (int k = 0; k < 3000; ++k) straight.step();

  Simulation first(System::from_record(start), settings);
  for (int k = 0; k < 1700; ++k) first.step();
  const std::string path = (std::filesystem::temp_directory_path() / "jammap_checkpoint_test.state.h5").string();
  const RunProgress progress{ArrestWatch{0.25, {1, 2}, {3, 4}, true}, ArrestWatch{7.5, {5, 6}, {7, 8}, true}, 42.5, true};
  Checkpoint c{first.state(), progress, {{"scene", 1}}, {{"source", "test"}}, {1, 2, 3}};
  write_checkpoint(path, c);
  Checkpoint back = read_checkpoint(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.progress.arrest.quiet_since, 0.25);
  EXPECT_EQ(back.progress.arrest.low, progress.arrest.low);
  EXPECT_EQ(back.progress.arrest.high, progress.arrest.high);
  EXPECT_TRUE(back.progress.arrest.started);
  // the settle's arrest window and end (protocol.settle until arrested)
  EXPECT_EQ(back.progress.settle.quiet_since, 7.5);
  EXPECT_EQ(back.progress.settle.low, progress.settle.low);
  EXPECT_EQ(back.progress.settle.high, progress.settle.high);
  EXPECT_EQ(back.progress.settle_end, 42.5);
  EXPECT_TRUE(back.progress.settle_arrested);
  EXPECT_EQ(back.scene, c.scene);
  EXPECT_EQ(back.run_file_image, c.run_file_image);
  Simulation resumed(std::move(back.simulation), settings);
  EXPECT_EQ(resumed.step_count(), 1700);
  for (int k = 0; k < 1300; ++k) resumed.step();
  expect_bitwise_equal(straight.system(), resumed.system());
  EXPECT_EQ(straight.neighbour_builds(), resumed.neighbour_builds());
}

// A bidisperse packing: the checkpoint keeps each grain's size and mass (in memory order).
TEST(Checkpoint, ResumedBidisperseRunIsBitwiseTheUninterruptedOne) {
  Scene scene = testing::small_slab(0.6, 5);
  scene.system.size_distribution = SizeDistribution::bidisperse;
  const StateRecord start = prepare_packing(scene).state;
  ASSERT_FALSE(start.diameter.empty());
  const SimulationSettings settings = sheared_settings(0.8);
  Simulation straight(System::from_record(start), settings);
  for (int k = 0; k < 3000; ++k) straight.step();
  Simulation first(System::from_record(start), settings);
  for (int k = 0; k < 1700; ++k) first.step();
  const std::string path = (std::filesystem::temp_directory_path() / "jammap_checkpoint_sized.state.h5").string();
  write_checkpoint(path, Checkpoint{first.state(), {}, {{"scene", 1}}, {{"source", "test"}}, {}});
  Checkpoint back = read_checkpoint(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.simulation.system.size, first.stored_system().size);
  EXPECT_EQ(back.simulation.system.mass, first.stored_system().mass);
  EXPECT_EQ(back.simulation.system.largest_size, 1.4);
  Simulation resumed(std::move(back.simulation), settings);
  for (int k = 0; k < 1300; ++k) resumed.step();
  expect_bitwise_equal(straight.system(), resumed.system());
  EXPECT_EQ(straight.system().to_record(0, 0).diameter, start.diameter);  // sizes follow the grains' ids
}

TEST(Checkpoint, MissingOrIncompleteFileIsRejected) {
  EXPECT_THROW(read_checkpoint("/nonexistent/run.state.h5"), InputError);
  const std::string junk = (std::filesystem::temp_directory_path() / "jammap_junk.state.h5").string();
  std::FILE* f = std::fopen(junk.c_str(), "w");
  std::fputs("junk", f);
  std::fclose(f);
  try {
    read_checkpoint(junk);
    ADD_FAILURE() << "accepted junk";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(junk), std::string::npos);
  }
  std::filesystem::remove(junk);
}

TEST(Checkpoint, PathNextToOutput) {
  EXPECT_EQ(checkpoint_path_for("runs/a.h5"), "runs/a.state.h5");
  EXPECT_EQ(checkpoint_path_for("a"), "a.state.h5");
}

}  // namespace
}  // namespace jammap
