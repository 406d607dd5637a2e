// The censored ⟨t_jam⟩ law against runs drawn from it: recovered within its errors,
// censored runs counted as censored (dropping them biases ν), and a precise failure
// when the data cannot determine it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "censored_fit.h"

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
