// Estimators for aggregating runs over seeds: binomial proportions (Wilson score
// interval), survival with right censoring (Kaplan-Meier), and the volume
// fraction at which a binary outcome switches (logistic maximum likelihood).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace jammap::analysis {

struct Interval {
  double lo = 0, hi = 1;
};

// Wilson score interval for k successes in n trials at z standard deviations.
Interval wilson_interval(std::size_t k, std::size_t n, double z);

struct Observation {
  double time = 0;
  bool event = false;  // false: right-censored at `time`
};

struct Survival {
  std::vector<double> time, survival;  // S(t) just after each distinct event time
  std::size_t events = 0, censored = 0;
  std::optional<double> median;      // none if S never falls to 1/2
  double restricted_mean = 0;        // ∫ S dt up to the last observation
  double horizon = 0;                // the last observation time
  bool mean_is_lower_bound = false;  // S > 0 at the horizon: true mean is larger
};

Survival kaplan_meier(std::vector<Observation> observations);

// Counts at one φ: k of n runs show the outcome.
struct BinaryCounts {
  double phi = 0;
  std::size_t k = 0, n = 0;
};

struct Boundary {
  bool found = false;
  double phi = 0, error = 0;  // estimate and one standard error
  double width = 0;           // logistic width (φ over which P goes from 27 % to 73 %)
  double lo68 = 0, hi68 = 0, lo95 = 0, hi95 = 0;  // intervals (credible, or ±z·error for the MLE)
  std::string estimator;      // which estimator gave the numbers
  std::string note;           // why not found, or a caveat
};

// P(outcome | φ) = 1 / (1 + exp(-(φ - φ_c)/w)) fitted by maximum likelihood, with the
// standard error of φ_c from the inverse Fisher information. Separated and
// quasi-separated data have no MLE: not found, with the reason. `jamana phase` uses
// the posterior of line_posterior.h, which exists for those too; this is its
// large-sample reference (the tests check that the two agree on rich data).
Boundary estimate_boundary(const std::vector<BinaryCounts>& counts);

}  // namespace jammap::analysis
