// The Bayesian estimate of one transition line: the posterior of the logistic
// P(outcome | φ) = 1/(1 + exp(−(φ − φ_c)/w)) over (φ_c, log w) on a deterministic grid.
// It exists for every data set, separated and quasi-separated ones included (where the
// maximum-likelihood estimate does not), and its standard deviation is an honest
// standard error there: for data separated at a gap g it tends to g/√12, the spread of
// a line known only to lie somewhere in the gap. docs/analysis.md (phase) argues the prior.
#pragma once

#include <string>
#include <vector>

#include "statistics.h"

namespace jammap::analysis {

struct LinePrior {
  double phi_lo = 0, phi_hi = 1;  // φ_c flat on [phi_lo, phi_hi]
  double w_min = 1e-4;            // log w flat on [log w_min, log w_max]
  double w_max = 0.02;
};

// The prior for a mapped φ range [lo, hi]: φ_c flat over the range extended by 5 % of
// its span on each side (a line at the very edge is still inside the prior), w between
// 1e-4 (narrower than any φ step the engine could resolve) and a quarter of the span
// (wider, and P would change by less than 0.27 → 0.73 across half the range: no line).
LinePrior prior_for_range(double lo, double hi, double w_min = 1e-4, double w_max = 0);

// The posterior on its grid: cell i has centre (phi_c[i], w[i]) and probability weight[i]
// (the weights sum to 1). The φ_c marginal summaries are computed from the grid.
struct LinePosterior {
  std::vector<double> phi_c, w, weight;
  double mean = 0, sd = 0;             // posterior mean and standard deviation of φ_c
  double lo68 = 0, hi68 = 0;           // equal-tailed credible intervals of φ_c
  double lo95 = 0, hi95 = 0;
  double width_median = 0;             // posterior median of w
  std::size_t runs = 0, positive = 0;  // the data behind it
};

// Grid posterior: a coarse pass over the whole prior finds where the mass is (cells
// within e^-30 of the maximum), a fine pass resolves that region. Deterministic.
LinePosterior line_posterior(const std::vector<BinaryCounts>& counts, const LinePrior& prior);

// The same as a Boundary for `jamana phase`: found unless the outcome was never (or
// always) seen, where the line is outside the data and the estimate would be the prior's.
Boundary posterior_boundary(const std::vector<BinaryCounts>& counts, const LinePrior& prior);

extern const char* const kPosteriorEstimator;

}  // namespace jammap::analysis
