#include "response.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "input_error.h"
#include "series_interpolation.h"

namespace jammap::analysis {
namespace {

using Point = std::array<double, 2>;

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// Solves the n×n system M a = b in place (partial pivoting). Returns false if singular.
template <std::size_t N>
bool solve(std::array<std::array<double, N>, N> m, std::array<double, N>& b) {
  for (std::size_t c = 0; c < N; ++c) {
    std::size_t p = c;
    for (std::size_t r = c + 1; r < N; ++r)
      if (std::abs(m[r][c]) > std::abs(m[p][c])) p = r;
    if (m[p][c] == 0) return false;
    std::swap(m[p], m[c]);
    std::swap(b[p], b[c]);
    for (std::size_t r = c + 1; r < N; ++r) {
      const double f = m[r][c] / m[c][c];
      for (std::size_t k = c; k < N; ++k) m[r][k] -= f * m[c][k];
      b[r] -= f * b[c];
    }
  }
  for (std::size_t c = N; c-- > 0;) {
    for (std::size_t k = c + 1; k < N; ++k) b[c] -= m[c][k] * b[k];
    b[c] /= m[c][c];
  }
  return true;
}

// Weighted mean and standard deviation.
std::pair<double, double> weighted_moments(const std::vector<double>& v, const std::vector<double>& w) {
  double sw = 0, s1 = 0;
  for (std::size_t i = 0; i < v.size(); ++i) sw += w[i], s1 += w[i] * v[i];
  const double mean = s1 / sw;
  double s2 = 0;
  for (std::size_t i = 0; i < v.size(); ++i) s2 += w[i] * (v[i] - mean) * (v[i] - mean);
  return {mean, std::sqrt(s2 / sw)};
}

// The residual e at rows [begin, end) of x, low-passed by a local linear regression
// with a triangular kernel of half-width `width` (in θ) over all rows of x. Where the
// kernel has data on both sides this is the filter of two passes of a moving average
// `width` long. Where it is cut off (no data beyond an end of the series) the local
// linear term removes the bias a one-sided average would have: such an average
// reports the residual's mean over the window, not its value at the end point, and
// the gap test compares exactly those end points.
std::vector<Point> low_passed(const std::vector<double>& x, const std::vector<Point>& e, std::size_t begin,
                              std::size_t end, double width) {
  std::vector<Point> out;
  out.reserve(end - begin);
  std::size_t first = 0, last = 0;  // the kernel's support [first, last)
  for (std::size_t i = begin; i < end; ++i) {
    while (x[first] <= x[i] - width) ++first;
    while (last < x.size() && x[last] < x[i] + width) ++last;
    double s0 = 0, s1 = 0, s2 = 0;
    Point t0{0, 0}, t1{0, 0};
    for (std::size_t j = first; j < last; ++j) {
      const double d = x[j] - x[i];
      const double w = 1 - std::abs(d) / width;
      s0 += w, s1 += w * d, s2 += w * d * d;
      for (int a = 0; a < 2; ++a) t0[a] += w * e[j][a], t1[a] += w * d * e[j][a];
    }
    const double det = s0 * s2 - s1 * s1;
    Point q;
    for (int a = 0; a < 2; ++a) q[a] = det > 1e-12 * s0 * s2 ? (s2 * t0[a] - s1 * t1[a]) / det : e[i][a];
    out.push_back(q);
  }
  return out;
}

// r(θ) = c + a cos θ + b sin θ + v θ/2π, each axis; coefficients in that order.
struct PathFit {
  std::array<double, 4> x{}, y{};
  static std::array<double, 4> basis(double th) { return {1.0, std::cos(th), std::sin(th), th / (2 * M_PI)}; }
  Point operator()(double th) const {
    const auto f = basis(th);
    Point q{0, 0};
    for (std::size_t a = 0; a < 4; ++a) q[0] += f[a] * x[a], q[1] += f[a] * y[a];
    return q;
  }
};

// Weighted least squares of the path on PathFit's basis.
PathFit fit_path(const std::vector<double>& theta, const std::vector<Point>& path, const std::vector<double>& w) {
  std::array<std::array<double, 4>, 4> normal{};
  PathFit fit;
  for (std::size_t i = 0; i < theta.size(); ++i) {
    const auto f = PathFit::basis(theta[i]);
    for (std::size_t a = 0; a < 4; ++a) {
      for (std::size_t b = 0; b < 4; ++b) normal[a][b] += w[i] * f[a] * f[b];
      fit.x[a] += w[i] * f[a] * path[i][0];
      fit.y[a] += w[i] * f[a] * path[i][1];
    }
  }
  if (!solve(normal, fit.x) || !solve(normal, fit.y)) throw InputError("the rotation path cannot be fitted (singular)");
  return fit;
}

}  // namespace

std::string reference_name(ResponseReference reference) {
  return reference == ResponseReference::start ? "start" : "center";
}

nlohmann::json ResponseOptions::to_json() const {
  return {{"reference", reference_name(reference)},
          {"gap_tolerance", gap_tolerance},
          {"min_rows_per_turn", min_rows_per_turn},
          {"points_per_turn", points_per_turn},
          {"smooth", smooth}};
}

ResponseResult analyse_response(const std::vector<double>& time, const std::vector<Point>& position,
                                const RotateProtocol& p, double gap, const ResponseOptions& options) {
  if (time.size() < 2 || time.size() != position.size()) throw InputError("the plate series has fewer than 2 rows");
  ResponseResult r;
  r.protocol = p;
  r.gap_between_plates = gap;
  r.reference = options.reference;
  const double t_last = time.back();
  const double available = std::floor((t_last - p.t_hold) / p.period * (1 + 1e-12));
  r.complete_turns = static_cast<int>(std::max(0.0, std::min(std::floor(p.turns * (1 + 1e-12)), available)));
  r.protocol_complete = t_last >= (p.t_hold + p.turns * p.period) * (1 - 1e-12);
  if (r.complete_turns < 1) {
    throw InputError("the series ends at t = " + std::to_string(t_last) + " before the first turn completes at t = " +
                     std::to_string(p.t_hold + p.period) + " (protocol.t_hold + protocol.period)");
  }
  const int n = r.complete_turns;
  const double t_end = p.t_hold + n * p.period;

  // The turning path: exact end points at t_hold and t_end, and every row in between.
  std::vector<double> theta{0.0};
  std::vector<Point> path{interpolate(time, position, p.t_hold)};
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (time[i] <= p.t_hold || time[i] >= t_end) continue;
    theta.push_back(2 * M_PI * (time[i] - p.t_hold) / p.period);
    path.push_back(position[i]);
  }
  theta.push_back(2 * M_PI * n);
  path.push_back(interpolate(time, position, t_end));
  r.rows_per_turn = static_cast<double>(path.size() - 2) / n;
  if (r.rows_per_turn < options.min_rows_per_turn) {
    throw InputError("only " + std::to_string(static_cast<long>(r.rows_per_turn)) +
                     " series rows per turn (output.series_interval vs protocol.period = " + std::to_string(p.period) +
                     "), expected >= " + std::to_string(static_cast<long>(options.min_rows_per_turn)));
  }
  const std::vector<double> w = trapezoid_weights(theta);

  // Least squares, each axis: r = c + a cos θ + b sin θ + v θ/2π.
  const PathFit raw_fit = fit_path(theta, path, w);
  double residual2 = 0, sw = 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Point q = raw_fit(theta[i]);
    residual2 += w[i] * ((path[i][0] - q[0]) * (path[i][0] - q[0]) + (path[i][1] - q[1]) * (path[i][1] - q[1]));
    sw += w[i];
  }
  PathFit fit = raw_fit;
  if (options.smooth > 0) {
    // The fit plus its low-passed residual. Rows outside the turns at constant stress
    // (δσ fully on, θ held at 0 before t_hold or at its final value after the turns)
    // extend the kernel past the ends of the path, in time, so that the end points,
    // which the gap test compares, are filtered like any other point.
    const double width = 2 * M_PI * options.smooth / p.period;
    auto time_angle = [&](double t) { return 2 * M_PI * (t - p.t_hold) / p.period; };
    const double final_angle = 2 * M_PI * p.turns;
    std::vector<double> x;
    std::vector<Point> at;
    std::vector<double> stress_angle;
    auto add = [&](double angle, const Point& q, double stress) {
      x.push_back(angle);
      at.push_back(q);
      stress_angle.push_back(stress);
    };
    for (std::size_t i = 0; i < time.size(); ++i)
      if (time[i] >= p.t_on && time[i] < p.t_hold && time_angle(time[i]) > -width) add(time_angle(time[i]), position[i], 0);
    const std::size_t begin = x.size();
    for (std::size_t i = 0; i < path.size(); ++i) add(theta[i], path[i], theta[i]);
    const std::size_t end = x.size();
    for (std::size_t i = 0; i < time.size(); ++i)
      if (time[i] > t_end && time_angle(time[i]) < 2 * M_PI * n + width)
        add(time_angle(time[i]), position[i], std::min(time_angle(time[i]), final_angle));
    r.smooth_support = {std::min(1.0, (x[begin] - x.front()) / width),
                        std::min(1.0, (x.back() - x[end - 1]) / width)};
    auto smooth_about = [&](const PathFit& f) {
      std::vector<Point> e(x.size());
      for (std::size_t i = 0; i < x.size(); ++i) {
        const Point q = f(stress_angle[i]);
        e[i] = {at[i][0] - q[0], at[i][1] - q[1]};
      }
      const std::vector<Point> low = low_passed(x, e, begin, end, width);
      for (std::size_t i = 0; i < path.size(); ++i) {
        const Point q = f(theta[i]);
        path[i] = {q[0] + low[i][0], q[1] + low[i][1]};
      }
    };
    // Ringing much larger than the response leaks into the fit of the raw path (its
    // centre and drift, through the ends of the window): refit the smoothed path and
    // smooth the raw one again about the new fit, until the fit stops moving (each
    // round removes most of what is left; 8 rounds at most).
    smooth_about(raw_fit);
    for (int round = 0; round < 8; ++round) {
      const PathFit next = fit_path(theta, path, w);
      double change = 0, size = 0;
      for (std::size_t a = 0; a < 4; ++a) {
        change = std::max({change, std::abs(next.x[a] - fit.x[a]), std::abs(next.y[a] - fit.y[a])});
        if (a == 1 || a == 2) size = std::max({size, std::abs(next.x[a]), std::abs(next.y[a])});
      }
      fit = next;
      smooth_about(fit);
      if (change <= 1e-6 * size) break;
    }
  }
  r.fit_center = {fit.x[0], fit.y[0]};
  r.drift_per_turn = {fit.x[3], fit.y[3]};
  const std::array<double, 4> A{fit.x[1], fit.x[2], fit.y[1], fit.y[2]};  // row-major
  for (std::size_t k = 0; k < 4; ++k) r.compliance_matrix[k] = A[k] / p.delta_sigma;

  r.start_position = position.front();
  r.reference_position = options.reference == ResponseReference::start ? r.start_position : r.fit_center;
  const Point r0 = r.reference_position;

  std::vector<double> radius(path.size());
  for (std::size_t i = 0; i < path.size(); ++i) radius[i] = std::hypot(path[i][0] - r0[0], path[i][1] - r0[1]);
  const auto [mean_radius, radius_sd] = weighted_moments(radius, w);
  (void)radius_sd;
  if (!(mean_radius > 0)) throw InputError("the top plate does not move during the rotation (<|dr|> = 0)");
  r.mean_radius = mean_radius;
  double xi2 = 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const double xi = (radius[i] - mean_radius) / mean_radius;
    r.max_abs_xi = std::max(r.max_abs_xi, std::abs(xi));
    xi2 += w[i] * xi * xi;
  }
  r.rms_xi = std::sqrt(xi2 / sw);
  r.residual_rms = std::sqrt(residual2 / sw) / mean_radius;
  r.start_offset = std::hypot(r.start_position[0] - r.fit_center[0], r.start_position[1] - r.fit_center[1]) / mean_radius;

  // Closure, turn by turn; the gap does not depend on the reference.
  for (int k = 0; k < n; ++k) {
    const Point a = interpolate(theta, path, 2 * M_PI * k);
    const Point b = interpolate(theta, path, 2 * M_PI * (k + 1));
    r.gaps.push_back(std::hypot(b[0] - a[0], b[1] - a[1]) / mean_radius);
  }
  r.max_gap = *std::max_element(r.gaps.begin(), r.gaps.end());
  r.closed = r.max_gap < options.gap_tolerance;

  // Ellipse: singular values and left singular vector of A; lag: its rotation part.
  const double frob = A[0] * A[0] + A[1] * A[1] + A[2] * A[2] + A[3] * A[3];
  const double det = std::abs(A[0] * A[3] - A[1] * A[2]);
  r.semi_major = std::sqrt(0.5 * (frob + std::sqrt(std::max(0.0, frob * frob - 4 * det * det))));
  r.semi_minor = r.semi_major > 0 ? det / r.semi_major : 0;
  const double m00 = A[0] * A[0] + A[1] * A[1], m11 = A[2] * A[2] + A[3] * A[3], m01 = A[0] * A[2] + A[1] * A[3];
  r.major_axis_angle = 0.5 * std::atan2(2 * m01, m00 - m11);
  r.phase_lag = std::atan2(A[1] - A[2], A[0] + A[3]);

  // Modulus G = δσ / ε, ε = ⟨|δr|⟩ / l_z, with its spread over θ and over turns.
  r.strain = mean_radius / gap;
  r.modulus = p.delta_sigma / r.strain;
  const bool any_zero = *std::min_element(radius.begin(), radius.end()) <= 0;
  if (any_zero) {
    r.modulus_spread = std::numeric_limits<double>::infinity();
  } else {
    std::vector<double> g(radius.size());
    for (std::size_t i = 0; i < g.size(); ++i) g[i] = p.delta_sigma * gap / radius[i];
    r.modulus_spread = weighted_moments(g, w).second;
  }
  for (int k = 0; k < n; ++k) {
    std::vector<double> rk, wk;
    const double lo = 2 * M_PI * k, hi = 2 * M_PI * (k + 1);
    std::vector<double> th;
    for (std::size_t i = 0; i < theta.size(); ++i) {
      if (theta[i] < lo || theta[i] > hi) continue;
      th.push_back(theta[i]);
      rk.push_back(radius[i]);
    }
    wk = trapezoid_weights(th);
    r.modulus_per_turn.push_back(p.delta_sigma * gap / weighted_moments(rk, wk).first);
  }
  if (n > 1) {
    const std::vector<double> ones(r.modulus_per_turn.size(), 1.0);
    r.modulus_turn_spread = weighted_moments(r.modulus_per_turn, ones).second;
  }

  // The decimated path.
  const std::size_t points = std::max<std::size_t>(4, options.points_per_turn) * static_cast<std::size_t>(n);
  for (std::size_t j = 0; j <= points; ++j) {
    const double th = 2 * M_PI * n * static_cast<double>(j) / static_cast<double>(points);
    const Point q = interpolate(theta, path, th);
    const double dx = q[0] - r0[0], dy = q[1] - r0[1];
    r.theta.push_back(th);
    r.dx.push_back(dx);
    r.dy.push_back(dy);
    r.xi.push_back((std::hypot(dx, dy) - mean_radius) / mean_radius);
  }
  return r;
}

nlohmann::json ResponseResult::to_json() const {
  return {
      {"protocol",
       {{"sigma", protocol.sigma},
        {"delta_sigma", protocol.delta_sigma},
        {"t_hold", protocol.t_hold},
        {"t_on", protocol.t_on},
        {"period", protocol.period},
        {"turns", protocol.turns}}},
      {"gap", gap_between_plates},
      {"complete_turns", complete_turns},
      {"protocol_complete", protocol_complete},
      {"rows_per_turn", rows_per_turn},
      {"reference", reference_name(reference)},
      {"reference_position", reference_position},
      {"start_position", start_position},
      {"fit_center", fit_center},
      {"start_offset", start_offset},
      {"mean_displacement", mean_radius},
      {"max_abs_xi", max_abs_xi},
      {"rms_xi", rms_xi},
      {"closed", closed},
      {"gaps", gaps},
      {"max_gap", max_gap},
      {"drift_per_turn", drift_per_turn},
      {"residual_rms", residual_rms},
      {"smooth_support", smooth_support},
      {"ellipse",
       {{"compliance_matrix", compliance_matrix},
        {"semi_major", semi_major},
        {"semi_minor", semi_minor},
        {"axis_ratio", semi_major > 0 ? semi_minor / semi_major : 0.0},
        {"major_axis_angle", major_axis_angle}}},
      {"phase_lag", phase_lag},
      {"strain", strain},
      {"modulus", modulus},
      {"modulus_spread", finite_or_null(modulus_spread)},
      {"modulus_per_turn", modulus_per_turn},
      {"modulus_turn_spread", modulus_turn_spread},
      {"path", {{"theta", theta}, {"dx", dx}, {"dy", dy}, {"xi", xi}}},
  };
}

}  // namespace jammap::analysis
