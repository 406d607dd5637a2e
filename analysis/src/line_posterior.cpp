#include "line_posterior.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace jammap::analysis {

const char* const kPosteriorEstimator = "logistic posterior (grid; flat phi_c; log-uniform w)";

namespace {

// Coarse pass: a node every ~3e-4 over a 0.12-wide prior (about one φ step: a gap
// between data holds a node or borders one); fine pass: the region with mass, resolved
// to 1/160 of its width and 1/24 of its log-width range.
constexpr std::size_t kCoarsePhi = 384, kCoarseW = 16, kFinePhi = 160, kFineW = 24;
// Cells below e^-30 of the best carry < 1e-13 of the mass: outside the fine region.
constexpr double kMassCut = 30;

// Beyond |z| = kFar the softplus correction log(1 + e^−|z|) < 2e-9 per run is dropped:
// far below what moves a posterior (log-likelihood differences of order 0.01 matter).
constexpr double kFar = 20;

double softplus(double x) { return std::max(x, 0.0) + std::log1p(std::exp(-std::abs(x))); }

struct Distinct {
  double phi;
  double k, n;
};

std::vector<Distinct> merge(const std::vector<BinaryCounts>& counts) {
  std::vector<Distinct> d;
  for (const BinaryCounts& c : counts)
    if (c.n > 0) d.push_back({c.phi, static_cast<double>(c.k), static_cast<double>(c.n)});
  std::sort(d.begin(), d.end(), [](const Distinct& a, const Distinct& b) { return a.phi < b.phi; });
  return d;
}

// The data sorted by φ with prefix sums, so that the points far from a cell's φ_c
// (|z| > kFar, where log P or log(1 − P) is linear in z) cost O(1) together and only
// the points within kFar w of φ_c are summed one by one.
struct Data {
  std::vector<Distinct> points;
  std::vector<double> k, kphi, m, mphi;  // prefix sums of k, k φ, n − k, (n − k) φ

  explicit Data(std::vector<Distinct> d) : points(std::move(d)) {
    k = kphi = m = mphi = std::vector<double>(points.size() + 1, 0.0);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Distinct& x = points[i];
      k[i + 1] = k[i] + x.k, kphi[i + 1] = kphi[i] + x.k * x.phi;
      m[i + 1] = m[i] + (x.n - x.k), mphi[i + 1] = mphi[i] + (x.n - x.k) * x.phi;
    }
  }

  std::size_t index_above(double phi) const {
    return static_cast<std::size_t>(
        std::lower_bound(points.begin(), points.end(), phi, [](const Distinct& x, double v) { return x.phi < v; }) -
        points.begin());
  }

  double log_likelihood(double phi_c, double w) const {
    const std::size_t a = index_above(phi_c - kFar * w), b = index_above(phi_c + kFar * w);
    // Far below φ_c (z < −kFar): log P = z, log(1 − P) = 0. Far above: log P = 0, log(1 − P) = −z.
    double ll = (kphi[a] - phi_c * k[a]) / w - ((mphi.back() - mphi[b]) - phi_c * (m.back() - m[b])) / w;
    for (std::size_t i = a; i < b; ++i) {
      const Distinct& x = points[i];
      const double z = (x.phi - phi_c) / w;
      // log P = −softplus(−z), log(1 − P) = −softplus(z): stable for |z| ≫ 1.
      ll -= x.k * softplus(-z) + (x.n - x.k) * softplus(z);
    }
    return ll;
  }
};

struct Grid {
  std::vector<double> phi, log_w;  // node centres of equal cells
  std::vector<double> log_post;    // [iw * phi.size() + ip]
};

Grid evaluate(const Data& data, double phi_lo, double phi_hi, std::size_t nphi, double lw_lo,
              double lw_hi, std::size_t nw) {
  Grid g;
  for (std::size_t i = 0; i < nphi; ++i) g.phi.push_back(phi_lo + (phi_hi - phi_lo) * (i + 0.5) / nphi);
  for (std::size_t j = 0; j < nw; ++j) g.log_w.push_back(lw_lo + (lw_hi - lw_lo) * (j + 0.5) / nw);
  g.log_post.resize(nphi * nw);
  for (std::size_t j = 0; j < nw; ++j) {
    const double w = std::exp(g.log_w[j]);
    for (std::size_t i = 0; i < nphi; ++i) g.log_post[j * nphi + i] = data.log_likelihood(g.phi[i], w);
  }
  return g;
}

// The quantile q of a marginal given as masses of equal cells of width h centred at x:
// each cell's mass spread uniformly over it, so the CDF is piecewise linear.
double quantile(const std::vector<double>& x, const std::vector<double>& mass, double h, double q) {
  double cumulative = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (cumulative + mass[i] >= q && mass[i] > 0) return x[i] - h / 2 + h * (q - cumulative) / mass[i];
    cumulative += mass[i];
  }
  return x.back() + h / 2;
}

}  // namespace

LinePrior prior_for_range(double lo, double hi, double w_min, double w_max) {
  const double span = hi - lo;
  LinePrior p;
  p.phi_lo = lo - 0.05 * span;
  p.phi_hi = hi + 0.05 * span;
  p.w_min = w_min;
  p.w_max = w_max > 0 ? w_max : std::max(span / 4, 2 * w_min);
  return p;
}

LinePosterior line_posterior(const std::vector<BinaryCounts>& counts, const LinePrior& prior) {
  const Data data(merge(counts));
  LinePosterior post;
  for (const Distinct& x : data.points) post.runs += static_cast<std::size_t>(x.n), post.positive += static_cast<std::size_t>(x.k);
  const double lw_lo = std::log(prior.w_min), lw_hi = std::log(prior.w_max);

  // Coarse pass: the bounding box of the cells that carry mass.
  const Grid coarse = evaluate(data, prior.phi_lo, prior.phi_hi, kCoarsePhi, lw_lo, lw_hi, kCoarseW);
  const double best = *std::max_element(coarse.log_post.begin(), coarse.log_post.end());
  std::size_t ip_lo = kCoarsePhi, ip_hi = 0, iw_lo = kCoarseW, iw_hi = 0;
  for (std::size_t j = 0; j < kCoarseW; ++j)
    for (std::size_t i = 0; i < kCoarsePhi; ++i)
      if (coarse.log_post[j * kCoarsePhi + i] > best - kMassCut) {
        ip_lo = std::min(ip_lo, i), ip_hi = std::max(ip_hi, i);
        iw_lo = std::min(iw_lo, j), iw_hi = std::max(iw_hi, j);
      }
  // One coarse cell of margin on each side (the mass may begin inside the next cell).
  const double hp = (prior.phi_hi - prior.phi_lo) / kCoarsePhi, hw = (lw_hi - lw_lo) / kCoarseW;
  const double f_lo = std::max(prior.phi_lo, coarse.phi[ip_lo] - 1.5 * hp);
  const double f_hi = std::min(prior.phi_hi, coarse.phi[ip_hi] + 1.5 * hp);
  const double fw_lo = std::max(lw_lo, coarse.log_w[iw_lo] - 1.5 * hw);
  const double fw_hi = std::min(lw_hi, coarse.log_w[iw_hi] + 1.5 * hw);

  // Fine pass. Both priors are flat in (φ_c, log w) and the cells are equal, so the
  // posterior mass of a cell is proportional to its likelihood at the centre.
  const Grid fine = evaluate(data, f_lo, f_hi, kFinePhi, fw_lo, fw_hi, kFineW);
  const double top = *std::max_element(fine.log_post.begin(), fine.log_post.end());
  std::vector<double> marginal(kFinePhi, 0.0), w_marginal(kFineW, 0.0);
  double total = 0;
  for (std::size_t j = 0; j < kFineW; ++j)
    for (std::size_t i = 0; i < kFinePhi; ++i) {
      const double m = std::exp(fine.log_post[j * kFinePhi + i] - top);
      post.phi_c.push_back(fine.phi[i]);
      post.w.push_back(std::exp(fine.log_w[j]));
      post.weight.push_back(m);
      marginal[i] += m, w_marginal[j] += m, total += m;
    }
  for (double& m : post.weight) m /= total;
  for (double& m : marginal) m /= total;
  for (double& m : w_marginal) m /= total;
  double mean = 0, second = 0;
  const double h = (f_hi - f_lo) / kFinePhi;
  for (std::size_t i = 0; i < kFinePhi; ++i) {
    mean += marginal[i] * fine.phi[i];
    // A cell's mass is spread over its width: its own variance h²/12 adds to the spread.
    second += marginal[i] * (fine.phi[i] * fine.phi[i] + h * h / 12);
  }
  post.mean = mean;
  post.sd = std::sqrt(std::max(second - mean * mean, 0.0));
  post.lo68 = quantile(fine.phi, marginal, h, 0.15865525393145707);
  post.hi68 = quantile(fine.phi, marginal, h, 0.8413447460685429);
  post.lo95 = quantile(fine.phi, marginal, h, 0.025);
  post.hi95 = quantile(fine.phi, marginal, h, 0.975);
  post.width_median = std::exp(quantile(fine.log_w, w_marginal, (fw_hi - fw_lo) / kFineW, 0.5));
  return post;
}

Boundary posterior_boundary(const std::vector<BinaryCounts>& counts, const LinePrior& prior) {
  Boundary b;
  b.estimator = kPosteriorEstimator;
  std::size_t n = 0, k = 0, distinct = 0;
  double first = std::numeric_limits<double>::infinity(), last = -first;
  for (const BinaryCounts& c : counts)
    if (c.n > 0) {
      n += c.n, k += c.k, ++distinct;
      first = std::min(first, c.phi), last = std::max(last, c.phi);
    }
  if (distinct < 2) {
    b.note = "fewer than two volume fractions with decided runs";
    return b;
  }
  // All negative (or all positive): the data place the line beyond their range, and
  // any number would be the prior's edge, not a measurement.
  if (k == 0) {
    b.note = "outcome never seen: boundary above phi = " + std::to_string(last);
    return b;
  }
  if (k == n) {
    b.note = "outcome always seen: boundary below phi = " + std::to_string(first);
    return b;
  }
  const LinePosterior p = line_posterior(counts, prior);
  b.found = true;
  b.phi = p.mean;
  b.error = p.sd;
  b.lo68 = p.lo68, b.hi68 = p.hi68, b.lo95 = p.lo95, b.hi95 = p.hi95;
  b.width = p.width_median;
  if (b.phi < first || b.phi > last) b.note = "the estimate lies outside the scanned range";
  return b;
}

}  // namespace jammap::analysis
