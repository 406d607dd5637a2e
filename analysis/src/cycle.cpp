#include "cycle.h"

#include <algorithm>
#include <cmath>

#include "input_error.h"
#include "series_interpolation.h"

namespace jammap::analysis {

nlohmann::json CycleOptions::to_json() const {
  return {{"settle_time", settle_time}, {"settle_fraction", settle_fraction}, {"points", points}};
}

CycleResult analyse_cycle(const std::vector<double>& time, const std::vector<std::array<double, 2>>& position,
                          const std::vector<std::array<double, 2>>& stress, const CycleProtocol& p, double gap,
                          const CycleOptions& options) {
  if (time.size() < 2 || position.size() != time.size() || stress.size() != time.size()) {
    throw InputError("the plate series has fewer than 2 rows");
  }
  CycleResult r;
  r.protocol = p;
  r.gap_between_plates = gap;
  r.t_peak = p.sigma_max / p.rate;
  r.t_end = 2 * r.t_peak;
  r.observed_until = time.back();
  if (time.back() < r.t_end * (1 - 1e-12)) {
    throw InputError("the series ends at t = " + std::to_string(time.back()) +
                     " before the stress is back at 0 at t = " + std::to_string(r.t_end) +
                     " (2 protocol.sigma_max / protocol.rate)");
  }
  std::vector<double> x(time.size()), sx(time.size());
  const double x0 = position.front()[0];
  for (std::size_t i = 0; i < time.size(); ++i) {
    x[i] = position[i][0] - x0;
    sx[i] = stress[i][0];
  }
  const double x_peak = interpolate(time, x, r.t_peak);
  r.peak_strain = x_peak / gap;
  r.max_strain = r.peak_strain;
  for (std::size_t i = 0; i < time.size() && time[i] <= r.t_end; ++i) r.max_strain = std::max(r.max_strain, x[i] / gap);
  if (r.peak_strain != 0) r.secant_modulus = p.sigma_max / r.peak_strain;

  // ∫ σ dε over the cycle (trapezoid between rows, the end point interpolated).
  for (std::size_t i = 0; i + 1 < time.size() && time[i] < r.t_end; ++i) {
    const double tb = std::min(time[i + 1], r.t_end);
    const double xb = interpolate(time, x, tb), sb = interpolate(time, sx, tb);
    r.loop_area += 0.5 * (sx[i] + sb) * (xb - x[i]) / gap;
  }

  // The settle window: the last settle_time of the run, all of it after t_end.
  const double after = time.back() - r.t_end;
  r.window_end = time.back();
  r.window_start = std::max(r.t_end, time.back() - options.settle_time);
  double sw = 0, st = 0, sxx = 0;
  std::vector<double> wt, wx;
  for (std::size_t i = 0; i < time.size(); ++i) {
    if (time[i] < r.window_start) continue;
    wt.push_back(time[i]);
    wx.push_back(x[i]);
  }
  if (wt.empty()) {
    wt.push_back(time.back());
    wx.push_back(x.back());
  }
  for (std::size_t i = 0; i < wt.size(); ++i) sw += 1, st += wt[i], sxx += wx[i];
  const double mean_t = st / sw, mean_x = sxx / sw;
  double ctt = 0, ctx = 0, cxx = 0;
  for (std::size_t i = 0; i < wt.size(); ++i) {
    ctt += (wt[i] - mean_t) * (wt[i] - mean_t);
    ctx += (wt[i] - mean_t) * (wx[i] - mean_x);
    cxx += (wx[i] - mean_x) * (wx[i] - mean_x);
  }
  r.residual_strain = mean_x / gap;
  r.residual_strain_spread = std::sqrt(cxx / sw) / gap;
  r.drift = ctt > 0 ? ctx / ctt * (r.window_end - r.window_start) : 0.0;
  const double tolerance = options.settle_fraction * std::abs(x_peak);
  if (after < options.settle_time * (1 - 1e-12)) {
    r.settled = false;
    r.settle_reason = "the run ends " + std::to_string(after) + " tau after the stress is back at 0, less than settle-time";
  } else if (std::abs(r.drift) >= tolerance) {
    r.settled = false;
    r.settle_reason = "the plate drifts by " + std::to_string(r.drift) + " D over the window, more than settle-fraction" +
                      " x the peak displacement (" + std::to_string(tolerance) + " D)";
  } else {
    r.settled = true;
    r.settle_reason = "drift over the window below settle-fraction x the peak displacement";
  }

  const std::size_t points = std::max<std::size_t>(2, options.points);
  for (std::size_t j = 0; j < points; ++j) {
    const double t = time.front() + (time.back() - time.front()) * static_cast<double>(j) / (points - 1);
    r.t.push_back(t);
    r.sigma.push_back(interpolate(time, sx, t));
    r.strain.push_back(interpolate(time, x, t) / gap);
  }
  return r;
}

nlohmann::json CycleResult::to_json() const {
  return {{"protocol", {{"sigma_max", protocol.sigma_max}, {"rate", protocol.rate}}},
          {"gap", gap_between_plates},
          {"t_peak", t_peak},
          {"t_end", t_end},
          {"observed_until", observed_until},
          {"peak_strain", peak_strain},
          {"max_strain", max_strain},
          {"secant_modulus", secant_modulus ? nlohmann::json(*secant_modulus) : nlohmann::json(nullptr)},
          {"residual_strain", residual_strain},
          {"residual_strain_spread", residual_strain_spread},
          {"settle_window", {window_start, window_end}},
          {"drift", drift},
          {"settled", settled},
          {"settle_reason", settle_reason},
          {"loop_area", loop_area},
          {"curve", {{"t", t}, {"sigma", sigma}, {"strain", strain}}}};
}

}  // namespace jammap::analysis
