// The censored ⟨t_jam⟩ law against runs drawn from it: recovered within its errors,
// censored runs counted as censored (dropping them biases ν), and a precise failure
// when the data cannot determine it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "censored_fit.h"
#include "phase.h"

using namespace jammap::analysis;

namespace {

// Runs from ⟨t_jam⟩ = A (φ − φ_j1)^−ν, exponential times, censored at t_max.
std::vector<JamTimeRun> draw(unsigned seed, double t_max, int per_phi) {
  constexpr double kA = 0.05, kPhi = 0.585, kNu = 1.5;
  std::mt19937_64 rng(seed);
  std::vector<JamTimeRun> runs;
  for (double phi = 0.575; phi < 0.6201; phi += 0.005)
    for (int i = 0; i < per_phi; ++i) {
      if (phi <= kPhi) {
        runs.push_back({phi, t_max, false});
        continue;
      }
      std::exponential_distribution<double> wait(1 / (kA * std::pow(phi - kPhi, -kNu)));
      const double t = wait(rng);
      runs.push_back(t < t_max ? JamTimeRun{phi, t, true} : JamTimeRun{phi, t_max, false});
    }
  return runs;
}

TEST(CensoredJamTime, RecoversTheLawFromCensoredRuns) {
  int inside = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const JamTimeFit f = fit_jam_time_censored(draw(seed, 100, 8));
    ASSERT_TRUE(f.ok) << f.failure;
    EXPECT_GT(f.censored, 0u);
    inside += std::abs(f.phi_j1 - 0.585) < 2 * f.se_phi_j1 && std::abs(f.nu - 1.5) < 2 * f.se_nu;
  }
  EXPECT_GE(inside, 15);  // ≈ 0.95² of 20 expected for two 2σ conditions
}

TEST(CensoredJamTime, NamesTheMissingDataWhenUndetermined) {
  // Events at two φ only.
  const JamTimeFit f = fit_jam_time_censored(
      {{0.58, 100, false}, {0.59, 30, true}, {0.59, 50, true}, {0.60, 10, true}, {0.60, 100, false}});
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.failure.find("fewer than 3 phi above phi_j1 with an event"), std::string::npos) << f.failure;
  EXPECT_NE(f.failure.find("have 2"), std::string::npos) << f.failure;
}

}  // namespace

namespace {

// The law's data are the flowing state's lifetimes: Flow & Jam arrests are events, runs
// that have not jammed are censored, and Slip & Jam or Jam runs (which never flowed
// steadily; a Jam run arrests at t = 0) are not data for it.
TEST(CensoredJamTime, FitsTheLifetimesOfTheFlowingStateOnly) {
  std::vector<RunOutcome> runs(5);
  runs[0].regime = Regime::Flow, runs[0].observed_until = 100;
  runs[1].regime = Regime::FlowAndJam, runs[1].jammed = true, runs[1].t_jam = 40, runs[1].observed_until = 100;
  runs[2].regime = Regime::SlipAndJam, runs[2].jammed = true, runs[2].t_jam = 3, runs[2].observed_until = 100;
  runs[3].regime = Regime::Jam, runs[3].jammed = true, runs[3].t_jam = 0, runs[3].observed_until = 100;
  runs[4].regime = Regime::Undecided, runs[4].observed_until = 100;
  std::vector<const RunOutcome*> all;
  for (const RunOutcome& r : runs) all.push_back(&r);
  const std::vector<JamTimeRun> data = flowing_state_lifetimes(all);
  ASSERT_EQ(data.size(), 3u);
  EXPECT_FALSE(data[0].jammed);
  EXPECT_TRUE(data[1].jammed);
  EXPECT_DOUBLE_EQ(data[1].time, 40);
  EXPECT_FALSE(data[2].jammed);
  EXPECT_DOUBLE_EQ(data[2].time, 100);
}

}  // namespace
