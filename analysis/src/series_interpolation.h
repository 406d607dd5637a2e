// Linear interpolation in a sampled time series (time increasing), shared by the
// response and cycle analyses.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <type_traits>
#include <vector>

namespace jammap::analysis {

// Index i with time[i] <= t < time[i + 1], clamped to [0, n − 2] (n >= 2).
inline std::size_t bracket(const std::vector<double>& time, double t) {
  const auto upper = std::upper_bound(time.begin(), time.end(), t);
  const auto i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, upper - time.begin())) - 1;
  return std::min(i, time.size() - 2);
}

// The value at t by linear interpolation; constant extrapolation outside the series.
template <typename T>
T interpolate(const std::vector<double>& time, const std::vector<T>& values, double t) {
  if (time.size() == 1 || t <= time.front()) return values.front();
  if (t >= time.back()) return values.back();
  const std::size_t i = bracket(time, t);
  const double w = (t - time[i]) / (time[i + 1] - time[i]);
  if constexpr (std::is_same_v<T, double>) {
    return values[i] + w * (values[i + 1] - values[i]);
  } else {
    T out{};
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = values[i][k] + w * (values[i + 1][k] - values[i][k]);
    return out;
  }
}

// Trapezoid weights for samples at abscissae x (increasing), summing to x.back() − x.front().
inline std::vector<double> trapezoid_weights(const std::vector<double>& x) {
  std::vector<double> w(x.size(), 0.0);
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    const double h = 0.5 * (x[i + 1] - x[i]);
    w[i] += h;
    w[i + 1] += h;
  }
  return w;
}

}  // namespace jammap::analysis
