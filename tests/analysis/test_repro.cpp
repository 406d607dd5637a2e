// repro: identical content, one changed value, timing-only changes, missing data.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <fstream>

#include "hdf5_file.h"
#include "input_error.h"
#include "repro.h"
#include "synthetic_run.h"

namespace fs = std::filesystem;
using namespace jammap;
using namespace jammap::analysis;
using jammap::testing::SyntheticRun;
using jammap::testing::write_synthetic_run;

namespace {

class Repro : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("jamana_repro_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
    run_.t_max = 1;
    run_.displacement = [](double t) { return 0.1 * t + 1e-3 * std::sin(7 * t); };
    run_.velocity = [](double t) { return 0.1 + 7e-3 * std::cos(7 * t); };
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
  SyntheticRun run_;
};

TEST_F(Repro, SameContentIsIdentical) {
  write_synthetic_run(path("a.h5"), run_);
  write_synthetic_run(path("b.h5"), run_);
  const ReproResult result = compare_physics_content(path("a.h5"), path("b.h5"));
  EXPECT_TRUE(result.identical());
  EXPECT_EQ(to_json(result)["identical"], true);
}

TEST_F(Repro, OneValueDifferingInTheLastBitIsReportedWithItsIndex) {
  write_synthetic_run(path("a.h5"), run_);
  write_synthetic_run(path("b.h5"), run_, [](SeriesRow& row) {
    if (row.step == 4200) row.plate_velocity[1] = std::nextafter(0.0, 1.0);
  });
  const ReproResult result = compare_physics_content(path("a.h5"), path("b.h5"));
  ASSERT_FALSE(result.identical());
  const ContentDifference& d = *result.first_difference;
  EXPECT_EQ(d.path, "/observables/plate_velocity/value");
  EXPECT_EQ(d.kind, "value");
  EXPECT_EQ(d.index, (std::vector<std::uint64_t>{42, 1}));
  EXPECT_EQ(d.a, 0.0);
  EXPECT_EQ(d.b, std::nextafter(0.0, 1.0));
}

TEST_F(Repro, NegativeZeroDiffersFromZeroBitwise) {
  write_synthetic_run(path("a.h5"), run_);
  write_synthetic_run(path("b.h5"), run_, [](SeriesRow& row) {
    if (row.step == 0) row.kinetic_energy = -0.0;
  });
  const ReproResult result = compare_physics_content(path("a.h5"), path("b.h5"));
  ASSERT_FALSE(result.identical());
  EXPECT_EQ(result.first_difference->path, "/observables/kinetic_energy/value");
}

// Files from before the timing sidecar hold the wall clock in /jammap/timing.
TEST_F(Repro, DifferencesOnlyInTimingCountAsIdentical) {
  run_.legacy_timing = true;
  write_synthetic_run(path("a.h5"), run_);
  run_.timing_note = "a different and much longer wall-clock profile";
  write_synthetic_run(path("b.h5"), run_);
  EXPECT_TRUE(compare_physics_content(path("a.h5"), path("b.h5")).identical());
  // ...but not when timing is not excluded.
  EXPECT_FALSE(compare_physics_content(path("a.h5"), path("b.h5"), {}).identical());
}

TEST_F(Repro, AttributeDifferenceNamesTheAttribute) {
  write_synthetic_run(path("a.h5"), run_);
  run_.seed = 2;
  write_synthetic_run(path("b.h5"), run_);
  const ReproResult result = compare_physics_content(path("a.h5"), path("b.h5"));
  ASSERT_FALSE(result.identical());
  EXPECT_EQ(result.first_difference->path, "/parameters");
  // `scene` sorts before `seed`: the JSON text differs first.
  EXPECT_EQ(result.first_difference->attribute, "scene");
}

TEST_F(Repro, MissingDatasetIsAStructuralDifference) {
  write_synthetic_run(path("a.h5"), run_);
  write_synthetic_run(path("b.h5"), run_);
  {
    h5::quiet_hdf5();
    const hid_t file = H5Fopen(path("b.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    ASSERT_GE(H5Ldelete(file, "/observables/stress/value", H5P_DEFAULT), 0);
    H5Fclose(file);
  }
  const ReproResult result = compare_physics_content(path("a.h5"), path("b.h5"));
  ASSERT_FALSE(result.identical());
  EXPECT_EQ(result.first_difference->path, "/observables/stress/value");
  EXPECT_EQ(result.first_difference->kind, "missing");
  EXPECT_EQ(result.first_difference->a, "present");
  EXPECT_TRUE(result.first_difference->b.is_null());
}

TEST_F(Repro, DifferentLengthIsAShapeDifference) {
  write_synthetic_run(path("a.h5"), run_);
  run_.t_max = 1.5;
  write_synthetic_run(path("b.h5"), run_);
  // Leave out everything but the series, whose length is what differs.
  const ReproResult result =
      compare_physics_content(path("a.h5"), path("b.h5"), {"/jammap", "/connectivity", "/parameters", "/particles"});
  ASSERT_FALSE(result.identical());
  EXPECT_EQ(result.first_difference->path, "/observables/applied_stress/step");
  EXPECT_EQ(result.first_difference->kind, "shape");
  EXPECT_EQ(result.first_difference->a, nlohmann::json({101}));
  EXPECT_EQ(result.first_difference->b, nlohmann::json({151}));
}

TEST_F(Repro, UnreadableInputThrowsNamingTheFile) {
  write_synthetic_run(path("a.h5"), run_);
  std::ofstream(path("text.h5")) << "not hdf5\n";
  try {
    compare_physics_content(path("a.h5"), path("text.h5"));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("text.h5: not an HDF5 file"), std::string::npos) << e.what();
  }
}

}  // namespace
