// Aggregation over seeds: Wilson intervals and Kaplan–Meier against hand values,
// and transition lines recovered from synthetic classifications with known boundaries.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "line_posterior.h"
#include "phase.h"
#include "statistics.h"

using namespace jammap::analysis;

namespace {

TEST(Statistics, WilsonIntervalMatchesHandValues) {
  // k = 5 of 10 at z = 1.96: 0.5 ± 0.2634 (closed form).
  const Interval half = wilson_interval(5, 10, 1.96);
  EXPECT_NEAR(half.lo, 0.2366, 1e-4);
  EXPECT_NEAR(half.hi, 0.7634, 1e-4);
  // k = 0: the interval still has width, z²/(n + z²) = 0.2775.
  const Interval none = wilson_interval(0, 10, 1.96);
  EXPECT_DOUBLE_EQ(none.lo, 0.0);
  EXPECT_NEAR(none.hi, 0.2775, 1e-4);
}

TEST(Statistics, KaplanMeierTreatsCensoredRunsAsCensored) {
  // Events at 1, 3, 4; a run censored at 2. S = 3/4, then 3/4 · 1/2, then 0.
  const Survival s = kaplan_meier({{1, true}, {2, false}, {3, true}, {4, true}});
  ASSERT_EQ(s.survival.size(), 3u);
  EXPECT_DOUBLE_EQ(s.survival[0], 0.75);
  EXPECT_DOUBLE_EQ(s.survival[1], 0.375);
  EXPECT_DOUBLE_EQ(s.survival[2], 0.0);
  ASSERT_TRUE(s.median.has_value());
  EXPECT_DOUBLE_EQ(*s.median, 3.0);
  // ∫S: 1·1 + 0.75·2 + 0.375·1 = 2.875.
  EXPECT_DOUBLE_EQ(s.restricted_mean, 2.875);
  EXPECT_FALSE(s.mean_is_lower_bound);
  // Counting the censored run as jamming at 2 would give a median of 2.
  const Survival all_censored = kaplan_meier({{10, false}, {10, false}});
  EXPECT_FALSE(all_censored.median.has_value());
  EXPECT_TRUE(all_censored.mean_is_lower_bound);
}

double logistic(double phi, double centre, double width) { return 1 / (1 + std::exp(-(phi - centre) / width)); }

TEST(Statistics, LogisticBoundaryIsWithinTwoStandardErrorsForMostSeeds) {
  constexpr double kCentre = 0.6200, kWidth = 0.004;
  int inside = 0, trials = 0;
  for (unsigned seed = 1; seed <= 100; ++seed) {
    std::mt19937_64 rng(seed);
    std::vector<BinaryCounts> counts;
    for (double phi = 0.600; phi < 0.6401; phi += 0.004) {
      std::binomial_distribution<std::size_t> draw(20, logistic(phi, kCentre, kWidth));
      counts.push_back({phi, draw(rng), 20});
    }
    const Boundary b = estimate_boundary(counts);
    ASSERT_TRUE(b.found) << b.note;
    ++trials;
    inside += std::abs(b.phi - kCentre) < 2 * b.error;
  }
  EXPECT_GE(static_cast<double>(inside) / trials, 0.88);  // 95 % expected; binomial spread 2 %
}

TEST(Statistics, SeparatedDataHaveNoMaximumLikelihoodEstimate) {
  const Boundary b = estimate_boundary({{0.60, 0, 5}, {0.61, 0, 5}, {0.62, 5, 5}, {0.63, 5, 5}});
  EXPECT_FALSE(b.found);
  EXPECT_NE(b.note.find("separated"), std::string::npos);
  const Boundary q = estimate_boundary({{0.59, 0, 4}, {0.60, 0, 4}, {0.61, 2, 4}, {0.62, 4, 4}, {0.63, 4, 4}});
  EXPECT_FALSE(q.found);
  EXPECT_NE(q.note.find("quasi-separated"), std::string::npos);
}

TEST(Phase, RecoversThreeKnownLinesFromSyntheticClassifications) {
  // Each run's regime follows from a latent threshold per line: a run at φ is past
  // line i with probability logistic(φ; φ_i, w). Lines at 0.590, 0.615, 0.645.
  const double lines[3] = {0.590, 0.615, 0.645}, width = 0.003;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::vector<RunOutcome> runs;
  for (double phi = 0.570; phi < 0.6651; phi += 0.0025) {
    for (std::uint64_t seed = 0; seed < 16; ++seed) {
      const double u = uniform(rng);  // one latent "hardness" per run keeps the lines ordered
      int passed = 0;
      for (const double line : lines) passed += u < logistic(phi, line, width);
      RunOutcome r;
      r.sigma = 0.5, r.mu = 0.8, r.phi = phi, r.seed = seed, r.observed_until = 100;
      r.regime = kDecidedRegimes[static_cast<std::size_t>(passed)];
      r.jammed = passed > 0;
      if (r.jammed) r.t_jam = 10.0;
      runs.push_back(r);
    }
  }
  // One undecided run must not count towards any probability.
  runs.push_back({0.5, 0.8, 0.570, 99, Regime::Undecided, false, std::nullopt, 3, ""});
  const PhaseDiagram d = build_phase_diagram(runs, 1.96);
  ASSERT_EQ(d.lines.size(), 1u);
  const Boundary* found[3] = {&d.lines[0].j1, &d.lines[0].j2, &d.lines[0].j3};
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(found[i]->found) << found[i]->note;
    EXPECT_NEAR(found[i]->phi, lines[i], 2.5 * found[i]->error) << "line " << i + 1;
    EXPECT_LT(found[i]->error, 0.003);
    EXPECT_EQ(found[i]->estimator, kPosteriorEstimator);
    EXPECT_LT(found[i]->lo95, found[i]->lo68);
    EXPECT_LT(found[i]->hi68, found[i]->hi95);
  }
  EXPECT_EQ(d.points.front().undecided, 1u);
  EXPECT_EQ(d.points.front().runs, 17u);
  EXPECT_FALSE(d.points_csv().empty());
  EXPECT_NE(d.lines_markdown().find("φ_j1"), std::string::npos);
}

TEST(Phase, TheDefaultSweepGivesEveryLineAnEstimateWithAnError) {
  // config/uniform.yaml's grid (11 φ, σ = 0.3 and 0.5, 4 seeds) with the regimes its
  // comment places at σ = 0.5: Flow ≤ 0.58, Flow & Jam to 0.60, Slip & Jam to 0.62, Jam
  // above; at σ = 0.3 one φ step later, with a mixed point. Perfectly separated data,
  // where the MLE does not exist: every line must still be an estimate with an error
  // no larger than its gap would allow.
  const double grid[] = {0.56, 0.57, 0.58, 0.585, 0.59, 0.595, 0.6, 0.61, 0.62, 0.63, 0.64};
  std::vector<RunOutcome> runs;
  for (const double sigma : {0.3, 0.5})
    for (const double phi : grid)
      for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        const double shift = sigma == 0.3 ? 0.005 : 0;
        int passed = (phi > 0.58 + shift) + (phi >= 0.60 + shift) + (phi >= 0.625 + shift);
        if (sigma == 0.3 && phi == 0.59 && seed == 1) passed = 1;  // one early Flow & Jam
        RunOutcome r;
        r.sigma = sigma, r.mu = 0.8, r.phi = phi, r.seed = seed, r.observed_until = 100;
        r.regime = kDecidedRegimes[static_cast<std::size_t>(passed)];
        r.jammed = passed > 0;
        if (r.jammed) r.t_jam = 5 + 100 * (0.64 - phi);
        runs.push_back(r);
      }
  const PhaseDiagram d = build_phase_diagram(runs, 1.96);
  ASSERT_EQ(d.lines.size(), 2u);
  for (const PhaseLine& l : d.lines)
    for (const Boundary* b : {&l.j1, &l.j2, &l.j3}) {
      ASSERT_TRUE(b->found) << "sigma " << l.sigma << ": " << b->note;
      EXPECT_EQ(b->estimator, kPosteriorEstimator);
      EXPECT_GT(b->error, 0);
      EXPECT_LT(b->error, 0.01);  // the widest gap is 0.01
      EXPECT_LE(b->lo95, b->phi);
      EXPECT_GE(b->hi95, b->phi);
    }
  // σ = 0.5, φ_j1 in the gap 0.58–0.585; φ_j3 in 0.62–0.63.
  EXPECT_GT(d.lines[1].j1.phi, 0.578);
  EXPECT_LT(d.lines[1].j1.phi, 0.587);
  EXPECT_GT(d.lines[1].j3.phi, 0.618);
  EXPECT_LT(d.lines[1].j3.phi, 0.632);
  EXPECT_NE(d.lines_csv().find("lo95_j1"), std::string::npos);
}

}  // namespace
