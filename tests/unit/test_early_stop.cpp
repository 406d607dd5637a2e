// The early stop (early_stop.h): a ringing but arrested plate stops the run by the
// displacement rule, a drifting one does not, and an early-stopped run is exactly the
// beginning of the full run, so the rule can be judged offline on full runs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include "commands.h"
#include "early_stop.h"
#include "run_file_reader.h"
#include "test_support.h"

namespace jammap {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Plate ringing at amplitude `a` (D) and angular frequency 10 /τ around x0 + drift t.
int rows_until_arrest(StopSpec stop, double amplitude, double drift, double t_end) {
  ArrestWatch watch;
  const double dt = 0.01, omega = 10;
  for (int k = 0; k * dt <= t_end; ++k) {
    const double t = k * dt;
    const std::array<double, 2> x{3 + drift * t + amplitude * std::sin(omega * t), 0.5};
    const std::array<double, 2> v{drift + amplitude * omega * std::cos(omega * t), 0};
    if (watch.update(stop, t, x, v)) return k;
  }
  return -1;
}

TEST(EarlyStop, RingingPlateIsArrestedByDisplacementButNotByVelocity) {
  StopSpec stop;  // displacement rule, band 1e-2 D, 10 τ
  EXPECT_EQ(rows_until_arrest(stop, 1e-3, 0, 50), 1000);  // the window opens at the first row
  stop.rule = StopRule::velocity;
  EXPECT_EQ(rows_until_arrest(stop, 1e-3, 0, 50), -1);  // speed 1e-2 D/τ never drops below 1e-5
}

TEST(EarlyStop, SlowCreepRestartsTheWindow) {
  StopSpec stop;
  // 2e-3 D/τ leaves a 1e-2 D band every 5 τ: never 10 τ inside it.
  EXPECT_EQ(rows_until_arrest(stop, 0, 2e-3, 100), -1);
  // 5e-4 D/τ stays inside for 20 τ: stops after 10 τ.
  EXPECT_EQ(rows_until_arrest(stop, 0, 5e-4, 100), 1000);
}

TEST(EarlyStop, StoppedRunIsThePrefixOfTheFullRun) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("jammap_early_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  Scene scene = testing::small_slab(0.66, 3);
  scene.contact.k_n = 2e4;
  scene.contact.gamma_n = 50 * std::sqrt(0.1);
  scene.contact.mu = 0.8;
  scene.protocol = ConstantStress{0.5};
  scene.stop.t_max = 25;
  const std::string packing = (dir / "packing.h5").string();
  prepare_command(scene, packing);

  run_command(scene, packing, (dir / "full.h5").string());
  scene.stop.early = true;
  run_command(scene, packing, (dir / "early.h5").string());
  const RunHistory full = RunFileReader((dir / "full.h5").string()).history();
  const RunHistory early = RunFileReader((dir / "early.h5").string()).history();
  fs::remove_all(dir);

  ASSERT_LT(early.series.size(), full.series.size());
  const double t_stop = early.series.back().time;
  EXPECT_GE(t_stop, scene.stop.jam_duration);
  EXPECT_LT(t_stop, 0.8 * scene.stop.t_max) << "a phi = 0.66 slab under sigma = 0.5 jams at once";
  for (std::size_t k = 0; k < early.series.size(); ++k) {
    ASSERT_EQ(early.series[k].time, full.series[k].time) << k;
    ASSERT_EQ(early.series[k].plate_position, full.series[k].plate_position) << k;
    ASSERT_EQ(early.series[k].kinetic_energy, full.series[k].kinetic_energy) << k;
  }
}

// protocol.settle until arrested (issue 20, item 4): delta_sigma comes in only once the
// plate has stayed within the settle's band for its duration (the arrest test above),
// the whole schedule moving with it; a test that never holds ends the settle at max.
TEST(EarlyStop, SettleUntilArrestedStartsThePerturbationOnlyAfterArrest) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("jammap_settle_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  Scene scene = testing::small_slab(0.66, 3);
  scene.contact.k_n = 2e4;
  scene.contact.gamma_n = 50 * std::sqrt(0.1);
  scene.contact.mu = 0.8;
  const std::string packing = (dir / "packing.h5").string();
  prepare_command(scene, packing);
  RotatingStress rotate;
  rotate.sigma = 0.01;
  rotate.delta_sigma = 1e-3;
  rotate.t_settle = 1;
  rotate.t_ramp = 1;
  rotate.t_hold = 2;
  rotate.period = 2;
  const double band = 2e-4, window = 2;
  rotate.settle = {SettleUntil::arrested, 30, band, window};
  scene.protocol = rotate;
  scene.stop.t_max = 5;
  run_command(scene, packing, (dir / "arrested.h5").string());
  rotate.settle.displacement = 1e-14;  // never quiet enough: the settle lasts until max
  rotate.settle.max = 4;
  scene.protocol = rotate;
  run_command(scene, packing, (dir / "max.h5").string());
  const RunFileReader arrested((dir / "arrested.h5").string()), at_max((dir / "max.h5").string());
  const PlateSeries s = arrested.plate_series(), m = at_max.plate_series();
  const std::optional<double> end = arrested.parameters().settle_end, end_max = at_max.parameters().settle_end;
  fs::remove_all(dir);

  ASSERT_TRUE(end.has_value());
  EXPECT_GT(*end, rotate.t_settle + 0.5) << "the slab still moves at t_settle: the test would not see the wait";
  EXPECT_LT(*end, 30) << "the phi = 0.66 slab arrests under sigma = 0.01";
  bool perturbed_after = false;
  std::array<double, 2> low{1e9, 1e9}, high{-1e9, -1e9};
  for (std::size_t k = 0; k < s.time.size(); ++k) {
    if (s.time[k] <= *end) {
      ASSERT_EQ(s.applied_stress[k][0], rotate.sigma) << s.time[k];  // sigma alone until the arrest
      ASSERT_EQ(s.applied_stress[k][1], 0) << s.time[k];
    } else {
      perturbed_after = perturbed_after || s.applied_stress[k][1] != 0;
    }
    if (s.time[k] >= *end - window && s.time[k] <= *end)
      for (int a = 0; a < 2; ++a) {
        low[a] = std::min(low[a], s.displacement[k][a]);
        high[a] = std::max(high[a], s.displacement[k][a]);
      }
  }
  EXPECT_TRUE(perturbed_after);
  for (int a = 0; a < 2; ++a) EXPECT_LE(high[a] - low[a], band) << a;
  // The run's end moved with the settle's: t_max + (settle_end - t_settle).
  EXPECT_NEAR(s.time.back(), scene.stop.t_max + *end - rotate.t_settle, 1e-9);

  ASSERT_TRUE(end_max.has_value());
  EXPECT_NEAR(*end_max, 4, 1e-9);
  EXPECT_NEAR(m.time.back(), scene.stop.t_max + 3, 1e-9);
  for (std::size_t k = 0; k < m.time.size() && m.time[k] <= 4; ++k) ASSERT_EQ(m.applied_stress[k][1], 0) << m.time[k];
}

}  // namespace
}  // namespace jammap
