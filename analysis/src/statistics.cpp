#include "statistics.h"

#include <algorithm>
#include <cmath>

namespace jammap::analysis {

Interval wilson_interval(std::size_t k, std::size_t n, double z) {
  if (n == 0) return {0, 1};
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn, z2 = z * z;
  const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn)) / (1 + z2 / nn);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

Survival kaplan_meier(std::vector<Observation> obs) {
  Survival s;
  if (obs.empty()) return s;
  // Events before censorings at equal times: the usual convention.
  std::sort(obs.begin(), obs.end(), [](const Observation& a, const Observation& b) {
    return a.time < b.time || (a.time == b.time && a.event && !b.event);
  });
  double survival = 1, last_time = 0;
  std::size_t at_risk = obs.size();
  for (std::size_t i = 0; i < obs.size();) {
    const double t = obs[i].time;
    std::size_t events = 0, leaving = 0;
    for (; i < obs.size() && obs[i].time == t; ++i, ++leaving) events += obs[i].event ? 1 : 0;
    s.restricted_mean += survival * (t - last_time);
    last_time = t;
    if (events > 0) {
      survival *= 1 - static_cast<double>(events) / static_cast<double>(at_risk);
      s.time.push_back(t);
      s.survival.push_back(survival);
      if (!s.median && survival <= 0.5) s.median = t;
    }
    s.events += events;
    s.censored += leaving - events;
    at_risk -= leaving;
  }
  s.horizon = last_time;
  s.mean_is_lower_bound = survival > 0;
  return s;
}

namespace {

// Newton iterations on the log-likelihood of P = 1/(1+exp(-(b0 + b1 x))).
struct LogisticFit {
  bool converged = false;
  double b0 = 0, b1 = 0;
  double cov00 = 0, cov01 = 0, cov11 = 0;
};

LogisticFit logistic(const std::vector<double>& x, const std::vector<BinaryCounts>& c) {
  LogisticFit f;
  for (int iteration = 0; iteration < 100; ++iteration) {
    double g0 = 0, g1 = 0, h00 = 0, h01 = 0, h11 = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const double p = 1 / (1 + std::exp(-(f.b0 + f.b1 * x[i])));
      const double n = static_cast<double>(c[i].n), r = static_cast<double>(c[i].k) - n * p, w = n * p * (1 - p);
      g0 += r, g1 += r * x[i];
      h00 += w, h01 += w * x[i], h11 += w * x[i] * x[i];
    }
    const double det = h00 * h11 - h01 * h01;
    if (!(det > 1e-300)) return f;
    const double d0 = (h11 * g0 - h01 * g1) / det, d1 = (h00 * g1 - h01 * g0) / det;
    f.b0 += d0, f.b1 += d1;
    f.cov00 = h11 / det, f.cov01 = -h01 / det, f.cov11 = h00 / det;
    if (std::abs(d0) < 1e-10 && std::abs(d1) < 1e-10) {
      f.converged = true;
      return f;
    }
  }
  return f;
}

}  // namespace

Boundary estimate_boundary(const std::vector<BinaryCounts>& input) {
  Boundary b;
  std::vector<BinaryCounts> c;
  for (const BinaryCounts& x : input)
    if (x.n > 0) c.push_back(x);
  std::sort(c.begin(), c.end(), [](const BinaryCounts& a, const BinaryCounts& b2) { return a.phi < b2.phi; });
  if (c.size() < 2) {
    b.note = "fewer than two volume fractions with runs";
    return b;
  }
  std::size_t k = 0;
  for (const BinaryCounts& x : c) k += x.k;
  if (k == 0) {
    b.note = "outcome never seen: boundary above phi = " + std::to_string(c.back().phi);
    return b;
  }
  bool all = true;
  for (const BinaryCounts& x : c) all = all && x.k == x.n;
  if (all) {
    b.note = "outcome always seen: boundary below phi = " + std::to_string(c.front().phi);
    return b;
  }
  // Perfect separation: every φ is all-negative or all-positive, and in order.
  const auto first_positive = std::find_if(c.begin(), c.end(), [](const BinaryCounts& x) { return x.k > 0; });
  const bool separated = std::all_of(c.begin(), first_positive, [](const BinaryCounts& x) { return x.k == 0; }) &&
                         std::all_of(first_positive, c.end(), [](const BinaryCounts& x) { return x.k == x.n; });
  b.estimator = "logistic maximum likelihood";
  if (separated) {
    b.note = "perfectly separated: no maximum-likelihood estimate";
    return b;
  }
  // Centred, scaled coordinates keep the Newton steps well conditioned.
  const double centre = (c.front().phi + c.back().phi) / 2;
  const double scale = std::max((c.back().phi - c.front().phi) / 2, 1e-12);
  std::vector<double> x;
  for (const BinaryCounts& v : c) x.push_back((v.phi - centre) / scale);
  const LogisticFit f = logistic(x, c);
  if (!f.converged) {
    // Quasi-separation (mixed outcomes at only one phi, say): the likelihood keeps
    // growing as the slope grows, so there is no maximum.
    b.note = "quasi-separated: the logistic fit does not converge";
    return b;
  }
  if (!(f.b1 > 0)) {
    b.note = "the outcome does not become more likely with phi";
    return b;
  }
  const double cx = -f.b0 / f.b1;
  const double g0 = -1 / f.b1, g1 = f.b0 / (f.b1 * f.b1);  // gradient of -b0/b1
  const double var = g0 * g0 * f.cov00 + 2 * g0 * g1 * f.cov01 + g1 * g1 * f.cov11;
  b.phi = centre + scale * cx;
  b.error = scale * std::sqrt(std::max(var, 0.0));
  b.width = scale / f.b1;
  b.lo68 = b.phi - b.error, b.hi68 = b.phi + b.error;
  b.lo95 = b.phi - 1.959963984540054 * b.error, b.hi95 = b.phi + 1.959963984540054 * b.error;
  if (b.phi < c.front().phi || b.phi > c.back().phi) {
    b.note = "the estimate lies outside the scanned range: extrapolated";
  }
  b.found = true;
  return b;
}

}  // namespace jammap::analysis
