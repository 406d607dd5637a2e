#include "protocol.h"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <variant>

namespace jammap {

namespace {

// One stress(p, t) and duration(p) per protocol (duration: the time it needs to
// finish; 0 for those that never do).
std::array<double, 2> stress(const NoStress&, double) { return {0, 0}; }
std::array<double, 2> stress(const ConstantStress& p, double) { return {p.sigma, 0}; }
std::array<double, 2> stress(const StressRamp& p, double t) { return {std::min(p.sigma, p.rate * t), 0}; }

std::array<double, 2> stress(const StressCycle& p, double t) {
  const double t_peak = p.sigma_max / p.rate;
  if (t <= t_peak) return {p.rate * t, 0};
  return {std::max(0.0, p.sigma_max - p.rate * (t - t_peak)), 0};
}

std::array<double, 2> stress(const RotatingStress& p, double t) {
  // sigma alone until t_settle; delta_sigma rises as (1 - cos)/2 over t_ramp (no
  // kick to set the plate ringing); theta turns from t_hold.
  double on = 1;
  if (t < p.t_settle) {
    on = 0;
  } else if (t < p.t_settle + p.t_ramp) {
    on = 0.5 * (1 - std::cos(M_PI * (t - p.t_settle) / p.t_ramp));
  }
  const double turning = std::clamp(t - p.t_hold, 0.0, p.turns * p.period);
  const double theta = 2 * M_PI * turning / p.period;
  const double d = on * p.delta_sigma;
  return {p.sigma + d * std::cos(theta), d * std::sin(theta)};
}

double duration(const NoStress&) { return 0; }
double duration(const ConstantStress&) { return 0; }
double duration(const StressRamp& p) { return p.sigma / p.rate; }
double duration(const StressCycle& p) { return 2 * p.sigma_max / p.rate; }
double duration(const RotatingStress& p) { return p.t_hold + p.turns * p.period; }

}  // namespace

std::array<double, 2> applied_stress(const ProtocolSpec& p, double t) {
  return std::visit([t](const auto& protocol) { return stress(protocol, t); }, p);
}

double protocol_duration(const ProtocolSpec& p) {
  return std::visit([](const auto& protocol) { return duration(protocol); }, p);
}

std::function<std::array<double, 2>(double)> make_stress_protocol(const ProtocolSpec& p) {
  return std::visit(
      [](const auto& protocol) -> std::function<std::array<double, 2>(double)> {
        if constexpr (std::is_same_v<std::decay_t<decltype(protocol)>, NoStress>) {
          return {};
        } else {
          return [protocol](double t) { return stress(protocol, t); };
        }
      },
      p);
}

}  // namespace jammap
