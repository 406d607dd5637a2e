// fit_law recovers known parameters from noisy synthetic data within two standard
// errors (in about 95 % of noise seeds, as Gaussian errors should), and fails
// with a reason when the data cannot determine the fit.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fit.h"

using namespace jammap::analysis;

namespace {

// The paper's residual-strain law: b ≈ 1.2, φ_j3 ≈ 0.6495 (docs/physics.md §6.4).
constexpr double kA = 2.0, kPhiJ3 = 0.6495, kB = 1.2;
constexpr int kSeeds = 200;

std::vector<FitPoint> residual_strain_data(unsigned seed, double relative_error) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0, 1);
  std::vector<FitPoint> points;
  for (double phi = 0.600; phi < 0.6451; phi += 0.003) {
    const double truth = kA * std::pow(kPhiJ3 - phi, kB);
    const double error = relative_error * truth;
    points.push_back({phi, truth + error * gauss(rng), error});
  }
  return points;
}

// Fraction of seeds whose fit lies within two standard errors of the truth, per parameter.
std::vector<double> coverage(FitLaw law, const std::vector<double>& truth,
                             const std::function<std::vector<FitPoint>(unsigned)>& make) {
  std::vector<int> inside(truth.size(), 0);
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    const FitResult r = fit_law(law, make(seed));
    EXPECT_TRUE(r.ok) << "seed " << seed << ": " << r.failure;
    if (!r.ok) continue;
    for (std::size_t i = 0; i < truth.size(); ++i) inside[i] += std::abs(r.values[i] - truth[i]) < 2 * r.errors[i];
  }
  std::vector<double> fraction;
  for (const int k : inside) fraction.push_back(static_cast<double>(k) / kSeeds);
  return fraction;
}

TEST(Fit, ResidualStrainRecoversParametersWithinTwoStandardErrors) {
  const auto f = coverage(FitLaw::ResidualStrain, {kA, kPhiJ3, kB},
                          [](unsigned seed) { return residual_strain_data(seed, 0.05); });
  // Gaussian errors put 95.4 % inside 2 σ; with 200 seeds the binomial spread is
  // 1.5 %, and the nonlinearity of the model costs a little more: ask for 88 %.
  for (const double fraction : f) EXPECT_GE(fraction, 0.88);
}

TEST(Fit, ResidualStrainInLogRecoversParametersWithinTwoStandardErrors) {
  // The same data plus the zeros above φ_j3 that a sweep has (value ~0, error 1e-5): the
  // log fit leaves those out and recovers a, φ_j3 and b as the linear fit does.
  const auto f = coverage(FitLaw::ResidualStrainLog, {kA, kPhiJ3, kB}, [](unsigned seed) {
    auto points = residual_strain_data(seed, 0.05);
    for (double phi = 0.650; phi < 0.6601; phi += 0.005) points.push_back({phi, 1e-9, 1e-5});
    return points;
  });
  for (const double fraction : f) EXPECT_GE(fraction, 0.88);
}

TEST(Fit, ResidualStrainInLogUsesOnlyPointsClearlyAboveZero) {
  auto points = residual_strain_data(7, 0.05);
  const std::size_t signal = points.size();
  points.push_back({0.649, 1e-5, 1e-5});  // 1 error above zero: left out
  points.push_back({0.655, -2e-6, 1e-5});
  const FitResult r = fit_law(FitLaw::ResidualStrainLog, points);
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_EQ(r.points_used, static_cast<int>(signal));
  EXPECT_GT(r.values[1], 0.645);  // beyond every fitted point
  // a phi_j3 beyond measured zeros is refused: the fitted points end at 0.645, and zeros
  // at 0.6451-0.646 with tiny errors contradict any phi_j3 past them
  auto contradicted = residual_strain_data(7, 0.05);
  contradicted.push_back({0.6455, 0, 1e-7});
  const FitResult c = fit_law(FitLaw::ResidualStrainLog, contradicted);
  EXPECT_FALSE(c.ok);
  EXPECT_NE(c.failure.find("contradicts the points it leaves out"), std::string::npos) << c.failure;
  // too few clearly positive points: a failure that says so
  const FitResult few = fit_law(FitLaw::ResidualStrainLog,
                                {{0.60, 0.1, 0.01}, {0.62, 0.05, 0.01}, {0.64, 0.01, 0.01}, {0.645, 1e-5, 1e-5}, {0.65, 0, 1e-5}});
  EXPECT_FALSE(few.ok);
  EXPECT_NE(few.failure.find("above zero for the log fit"), std::string::npos) << few.failure;
}

TEST(Fit, JamTimeDivergenceRecoversParametersWithinTwoStandardErrors) {
  constexpr double kAmp = 0.5, kPhiJ1 = 0.585, kNu = 1.5;
  const auto f = coverage(FitLaw::JamTime, {kAmp, kPhiJ1, kNu}, [&](unsigned seed) {
    std::mt19937_64 rng(seed + 1000);
    std::normal_distribution<double> gauss(0, 1);
    std::vector<FitPoint> points;
    for (double phi = 0.590; phi < 0.6301; phi += 0.004) {
      const double truth = kAmp * std::pow(phi - kPhiJ1, -kNu);
      points.push_back({phi, truth * (1 + 0.08 * gauss(rng)), 0.08 * truth});
    }
    return points;
  });
  for (const double fraction : f) EXPECT_GE(fraction, 0.88);
}

TEST(Fit, ReportsFailureForTooFewPoints) {
  const FitResult r = fit_law(FitLaw::ResidualStrain, {{0.60, 0.1, 0.01}, {0.62, 0.05, 0.01}, {0.64, 0.01, 0.01}});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("more points"), std::string::npos) << r.failure;
  EXPECT_TRUE(r.values.empty());
}

TEST(Fit, ReportsFailureWhenDataCannotDetermineTheCriticalPoint) {
  // A constant: any φ_j3 far enough away with b → 0 fits it; nothing is determined.
  std::vector<FitPoint> flat;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> gauss(0, 1);
  for (double phi = 0.60; phi < 0.6451; phi += 0.005) flat.push_back({phi, 0.01 * (1 + 0.01 * gauss(rng)), 1e-4});
  const FitResult r = fit_law(FitLaw::ResidualStrain, flat);
  EXPECT_FALSE(r.ok) << "a = " << (r.values.empty() ? 0 : r.values[0]);
  EXPECT_FALSE(r.failure.empty());
}

TEST(Fit, ReportsFailureForPureNoiseAroundZero) {
  std::vector<FitPoint> noise;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss(0, 1);
  for (double phi = 0.60; phi < 0.6451; phi += 0.005) noise.push_back({phi, 1e-3 * gauss(rng), 1e-3});
  EXPECT_FALSE(fit_law(FitLaw::ResidualStrain, noise).ok);
}

}  // namespace
