#include "protocol.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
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

std::array<double, 2> stress(const RotatingStress& p, double t) { return rotate_stress(p, t, p.t_settle); }

double duration(const NoStress&) { return 0; }
double duration(const ConstantStress&) { return 0; }
double duration(const StressRamp& p) { return p.sigma / p.rate; }
double duration(const StressCycle& p) { return 2 * p.sigma_max / p.rate; }
double duration(const RotatingStress& p) { return p.t_hold + p.turns * p.period; }

}  // namespace

std::array<double, 2> rotate_stress(const RotatingStress& p, double t, double settle_end) {
  // sigma alone until the settle ends; delta_sigma rises as (1 - cos)/2 over t_ramp (no
  // kick to set the plate ringing); theta turns from t_hold (each moved by the delay).
  if (!(t >= settle_end)) return {p.sigma, 0};  // also while settle_end is +inf
  const double delay = settle_end - p.t_settle;  // 0 for a settle of exactly t_settle
  double on = 1;
  if (t < settle_end + p.t_ramp) on = 0.5 * (1 - std::cos(M_PI * (t - settle_end) / p.t_ramp));
  const double turning = std::clamp(t - (p.t_hold + delay), 0.0, p.turns * p.period);
  const double theta = 2 * M_PI * turning / p.period;
  const double d = on * p.delta_sigma;
  return {p.sigma + d * std::cos(theta), d * std::sin(theta)};
}

std::array<double, 2> applied_stress(const ProtocolSpec& p, double t) {
  return std::visit([t](const auto& protocol) { return stress(protocol, t); }, p);
}

double protocol_duration(const ProtocolSpec& p) {
  return std::visit([](const auto& protocol) { return duration(protocol); }, p);
}

bool settles_until_arrested(const ProtocolSpec& p) {
  const auto* rotate = std::get_if<RotatingStress>(&p);
  return rotate && rotate->settle.until == SettleUntil::arrested;
}

std::function<std::array<double, 2>(double)> make_stress_protocol(const ProtocolSpec& p, const double* settle_end) {
  if (settles_until_arrested(p)) {
    if (!settle_end) throw std::invalid_argument("make_stress_protocol: a settle until arrested needs its end");
    const RotatingStress rotate = std::get<RotatingStress>(p);
    return [rotate, settle_end](double t) { return rotate_stress(rotate, t, *settle_end); };
  }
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
