// The grid posterior of a transition line against answers known in closed form: the
// sharp limit of separated data (φ_c uniform over the gap), the large-sample limit
// (the MLE and its Fisher standard error), mirror symmetry, more data → smaller error,
// and the coverage of its intervals on data drawn from known curves.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "line_posterior.h"
#include "statistics.h"

using namespace jammap::analysis;

namespace {

double logistic(double phi, double centre, double width) { return 1 / (1 + std::exp(-(phi - centre) / width)); }

TEST(LinePosterior, SeparatedDataGiveAUniformLineOverTheGap) {
  // All-negative at 0.60, all-positive at 0.61, widths ≤ 1e-5 ≪ gap: the likelihood is
  // ≈ 1 for φ_c in the gap and ≈ 0 outside (n runs at a φ cut ≈ w ln n off each end),
  // so φ_c ~ U(0.60, 0.61): mean 0.605, sd 0.01/√12 = 0.0028868, 95 % in 0.60025–0.60975.
  LinePrior prior = prior_for_range(0.55, 0.66, 1e-6, 1e-5);
  const LinePosterior p = line_posterior({{0.59, 0, 5}, {0.60, 0, 5}, {0.61, 5, 5}, {0.62, 5, 5}}, prior);
  EXPECT_NEAR(p.mean, 0.605, 2e-5);
  EXPECT_NEAR(p.sd, 0.01 / std::sqrt(12.0), 0.02 * 0.01 / std::sqrt(12.0));
  EXPECT_NEAR(p.lo95, 0.60025, 2e-4);
  EXPECT_NEAR(p.hi95, 0.60975, 2e-4);
  EXPECT_NEAR(p.hi68 - p.lo68, 0.0068, 3e-4);
  // With the default ceiling (a quarter of the range) wide curves also fit the data a
  // little: the tails grow beyond the gap, the error grows, the mean stays central.
  const LinePosterior wide = line_posterior({{0.60, 0, 3}, {0.61, 3, 3}}, prior_for_range(0.55, 0.66));
  EXPECT_NEAR(wide.mean, 0.605, 1e-4);
  EXPECT_GT(wide.sd, p.sd);
  const Boundary b = posterior_boundary({{0.60, 0, 3}, {0.61, 3, 3}}, prior_for_range(0.55, 0.66));
  ASSERT_TRUE(b.found);
  EXPECT_EQ(b.estimator, kPosteriorEstimator);
  EXPECT_GT(b.error, 0);
}

TEST(LinePosterior, LargeSamplesRecoverTheMaximumLikelihoodFit) {
  std::mt19937_64 rng(5);
  std::vector<BinaryCounts> counts;
  for (double phi = 0.600; phi < 0.6401; phi += 0.004) {
    std::binomial_distribution<std::size_t> draw(2000, logistic(phi, 0.62, 0.004));
    counts.push_back({phi, draw(rng), 2000});
  }
  const Boundary mle = estimate_boundary(counts);
  ASSERT_TRUE(mle.found) << mle.note;
  const LinePosterior p = line_posterior(counts, prior_for_range(0.60, 0.64));
  EXPECT_NEAR(p.mean, mle.phi, 0.1 * mle.error);
  EXPECT_NEAR(p.sd, mle.error, 0.05 * mle.error);
  EXPECT_NEAR(p.width_median, mle.width, 0.05 * mle.width);
}

TEST(LinePosterior, MirroredDataGiveTheMirroredLine) {
  // φ → 2c − φ with outcomes swapped is the same problem reflected about c.
  const std::vector<BinaryCounts> data{{0.58, 0, 4}, {0.59, 1, 4}, {0.60, 1, 3}, {0.61, 4, 4}};
  std::vector<BinaryCounts> mirror;
  for (const BinaryCounts& c : data) mirror.push_back({1.2 - c.phi, c.n - c.k, c.n});
  const LinePrior prior = prior_for_range(0.55, 0.65);
  const LinePosterior a = line_posterior(data, prior), b = line_posterior(mirror, prior);
  EXPECT_NEAR(a.mean, 1.2 - b.mean, 1e-9);
  EXPECT_NEAR(a.sd, b.sd, 1e-9);
  EXPECT_NEAR(a.lo95, 1.2 - b.hi95, 1e-9);
}

TEST(LinePosterior, MoreRunsGiveSmallerErrors) {
  // The same proportions with m times the runs: the error falls with m.
  const std::vector<BinaryCounts> base{{0.59, 0, 2}, {0.60, 1, 4}, {0.61, 3, 4}, {0.62, 2, 2}};
  double previous = 1;
  for (std::size_t m : {1, 2, 4, 8, 16}) {
    std::vector<BinaryCounts> scaled;
    for (const BinaryCounts& c : base) scaled.push_back({c.phi, c.k * m, c.n * m});
    const LinePosterior p = line_posterior(scaled, prior_for_range(0.55, 0.65));
    EXPECT_LT(p.sd, previous) << "m = " << m;
    previous = p.sd;
  }
}

TEST(LinePosterior, QuasiSeparatedDataGiveAnEstimateInsideTheMixedRegion) {
  const Boundary b =
      posterior_boundary({{0.59, 0, 4}, {0.60, 0, 4}, {0.61, 2, 4}, {0.62, 4, 4}, {0.63, 4, 4}}, prior_for_range(0.59, 0.63));
  ASSERT_TRUE(b.found);
  EXPECT_NEAR(b.phi, 0.61, 1e-4);  // symmetric data
  EXPECT_GT(b.error, 0.001);
  EXPECT_LT(b.error, 0.01 / std::sqrt(3.0));  // narrower than uniform over the two gaps
  EXPECT_FALSE(posterior_boundary({{0.60, 0, 5}, {0.61, 0, 5}}, prior_for_range(0.6, 0.61)).found);
}

TEST(LinePosterior, IntervalsCoverTheTrueLineAtTheirLevel) {
  // 300 data sets from a known curve (w = 0.003, 6 runs at each of 9 φ): the 68 % and
  // 95 % intervals must contain 0.6137 about that often (binomial sd 2.7 % and 1.3 %).
  int in68 = 0, in95 = 0;
  const int trials = 300;
  for (int seed = 1; seed <= trials; ++seed) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
    std::vector<BinaryCounts> counts;
    for (double phi = 0.600; phi < 0.6281; phi += 0.0035) {
      std::binomial_distribution<std::size_t> draw(6, logistic(phi, 0.6137, 0.003));
      counts.push_back({phi, draw(rng), 6});
    }
    const LinePosterior p = line_posterior(counts, prior_for_range(0.60, 0.628));
    in68 += p.lo68 <= 0.6137 && 0.6137 <= p.hi68;
    in95 += p.lo95 <= 0.6137 && 0.6137 <= p.hi95;
  }
  EXPECT_NEAR(static_cast<double>(in68) / trials, 0.68, 0.08);
  EXPECT_NEAR(static_cast<double>(in95) / trials, 0.95, 0.04);
}

}  // namespace
