// classify_regime on synthetic plate trajectories with known answers, with the
// ringing amplitudes and periods of docs/physics.md §4, and one file-level check.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "classify.h"
#include "run_file_reader.h"
#include "synthetic_run.h"

using namespace jammap::analysis;

namespace {

constexpr double kGap = 8.0;      // l_z, D
constexpr double kSample = 0.01;  // τ, the engine's default series interval

struct Trajectory {
  std::vector<double> t, x;
};

// Samples x(t) on [0, t_max]; `noise` adds independent Gaussian displacement noise (D).
Trajectory sample(double t_max, const std::function<double(double)>& x, double noise = 0, unsigned seed = 1) {
  Trajectory tr;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0, 1);
  const auto n = static_cast<long>(std::llround(t_max / kSample));
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * kSample;
    tr.t.push_back(t);
    tr.x.push_back(x(t) + noise * gauss(rng));
  }
  return tr;
}

// Ringing of a jammed plate: a decaying oscillation of displacement amplitude
// `amplitude` (D) and period `period` (τ), i.e. velocity amplitude 2π A / period.
double ringing(double t, double amplitude = 1e-3, double period = 1.0, double decay = 50.0) {
  return amplitude * std::exp(-t / decay) * std::sin(2 * M_PI * t / period);
}

Classification run(const Trajectory& tr) { return classify_regime(tr.t, tr.x, kGap, ClassifyThresholds{}); }

TEST(Classify, SteadyFlowIsFlowAndCensored) {
  const auto tr = sample(
      60, [](double t) { return 0.3 * t + 0.02 * std::sin(3 * t); }, 1e-3);
  const Classification c = run(tr);
  EXPECT_EQ(c.regime, Regime::Flow) << c.reason;
  EXPECT_TRUE(c.censored);
  EXPECT_FALSE(c.jammed);
  EXPECT_FALSE(c.t_jam.has_value());
  EXPECT_NEAR(c.steady_velocity, 0.3, 0.01);  // oscillation of 0.02 D over ≥ 5 τ: < 0.01 D/τ
  EXPECT_GT(c.steady_end - c.steady_start, 50.0);
}

TEST(Classify, FlowThenSuddenArrestGivesTJam) {
  const double t_arrest = 37.3;
  const auto tr = sample(80, [&](double t) {
    const double transient = 0.2 * (t - 2 * (1 - std::exp(-t / 2)));  // accelerates to 0.2 D/τ
    if (t < t_arrest) return transient;
    const double at_arrest = 0.2 * (t_arrest - 2 * (1 - std::exp(-t_arrest / 2)));
    return at_arrest + ringing(t - t_arrest, 3e-3, 0.8, 20);
  });
  const Classification c = run(tr);
  EXPECT_EQ(c.regime, Regime::FlowAndJam) << c.reason;
  EXPECT_FALSE(c.censored);
  ASSERT_TRUE(c.t_jam.has_value());
  // The arrest is dated to the first sample after which the plate stays within
  // 1e-2 D: within a ringing period of the true arrest.
  EXPECT_NEAR(*c.t_jam, t_arrest, 1.0);
  EXPECT_NEAR(c.steady_velocity, 0.2, 0.02);
}

TEST(Classify, SmallSlipThenArrestIsSlipAndJam) {
  // 0.3 D of slip (strain 0.0375) in ~2 τ, never steady, then arrest with ringing.
  const auto tr = sample(40, [](double t) { return 0.3 * (1 - std::exp(-t / 0.7)) + ringing(t); });
  const Classification c = run(tr);
  EXPECT_EQ(c.regime, Regime::SlipAndJam) << c.reason;
  EXPECT_FALSE(c.steady);
  ASSERT_TRUE(c.slip_displacement.has_value());
  EXPECT_NEAR(*c.slip_displacement, 0.3, 0.01);
  EXPECT_NEAR(*c.slip_strain, 0.3 / kGap, 0.002);
}

TEST(Classify, ElasticLoadingWithRealisticRingingIsJam) {
  // Elastic displacement 4e-3 D, ringing of 1e-3 D at period 1 τ: the plate velocity
  // peaks near 6e-3 D/τ, which an instantaneous-velocity criterion would call flow.
  const auto tr = sample(40, [](double t) { return 4e-3 * (1 - std::exp(-t / 0.3)) + ringing(t, 1e-3, 1.0, 50); });
  const Classification c = run(tr);
  EXPECT_EQ(c.regime, Regime::Jam) << c.reason;
  EXPECT_FALSE(c.censored);
  ASSERT_TRUE(c.t_jam.has_value());
  EXPECT_LT(*c.t_jam, 1.0);
  EXPECT_LT(*c.slip_strain, 1e-3);
}

TEST(Classify, RingingAtTheBriefsUpperVelocityAmplitudeIsStillJam) {
  // Velocity amplitude 1e-2 D/τ at period 1 τ (displacement amplitude 1.6e-3 D).
  const double amplitude = 1e-2 / (2 * M_PI);
  const auto tr = sample(30, [&](double t) { return 2e-3 + ringing(t, amplitude, 1.0, 1e9); });
  EXPECT_EQ(run(tr).regime, Regime::Jam);
}

TEST(Classify, NoisyFlowThatSlowsButNeverStopsIsNotJammed) {
  // v(t) = 0.2/(1 + t/2): displacement keeps growing logarithmically, 0.04 D over the
  // last 10 τ (> the 1e-2 D arrest band), while v falls below the flow threshold.
  const auto tr = sample(
      100, [](double t) { return 0.4 * std::log1p(t / 2); }, 2e-3, 7);
  const Classification c = run(tr);
  EXPECT_FALSE(c.jammed) << c.reason;
  EXPECT_TRUE(c.censored);
  EXPECT_EQ(c.regime, Regime::Undecided) << c.reason;
  EXPECT_FALSE(c.t_jam.has_value());
}

TEST(Classify, RunTooShortToDecideIsCensored) {
  // 6 τ of an accelerating plate: no steady episode of 5 τ, no arrest of 10 τ.
  const auto tr = sample(6, [](double t) { return 0.05 * t * t; });
  const Classification c = run(tr);
  EXPECT_EQ(c.regime, Regime::Undecided);
  EXPECT_TRUE(c.censored);
  // A plate at rest for only 4 τ is not yet jammed either.
  const auto rest = sample(4, [](double t) { return ringing(t); });
  const Classification r = run(rest);
  EXPECT_EQ(r.regime, Regime::Undecided);
  EXPECT_TRUE(r.censored);
}

TEST(Classify, ThresholdsAreParameters) {
  // A 0.03 D displacement (strain 3.75e-3) is elastic by default (< 5e-3) and a
  // slip once the threshold is lowered below its strain.
  const auto tr = sample(30, [](double t) { return 0.03 * (1 - std::exp(-t / 0.5)); });
  ClassifyThresholds th;
  EXPECT_EQ(classify_regime(tr.t, tr.x, kGap, th).regime, Regime::Jam);
  th.slip_strain = 1e-3;
  EXPECT_EQ(classify_regime(tr.t, tr.x, kGap, th).regime, Regime::SlipAndJam);
}

TEST(ClassifyFile, ReadsTheSeriesAndParametersOfARunFile) {
  const std::string path = (std::filesystem::temp_directory_path() / "jamana_classify_file.h5").string();
  jammap::testing::SyntheticRun spec;
  spec.t_max = 30;
  spec.phi = 0.629;
  spec.displacement = [](double t) { return 0.3 * (1 - std::exp(-t / 0.7)) + ringing(t); };
  jammap::testing::write_synthetic_run(path, spec);
  const jammap::RunParameters p = jammap::RunFileReader(path).parameters();
  EXPECT_DOUBLE_EQ(p.phi, 0.629);
  EXPECT_DOUBLE_EQ(p.sigma, 0.5);
  EXPECT_DOUBLE_EQ(p.box[2], 8.0);
  const jammap::PlateSeries s = jammap::RunFileReader(path).plate_series();
  ASSERT_EQ(s.time.size(), 3001u);
  std::vector<double> x;
  for (const auto& d : s.displacement) x.push_back(d[0]);
  EXPECT_EQ(classify_regime(s.time, x, p.box[2], {}).regime, Regime::SlipAndJam);
  std::filesystem::remove(path);
}

}  // namespace
