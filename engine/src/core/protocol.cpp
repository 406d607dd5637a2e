#include "protocol.h"

#include <algorithm>
#include <cmath>

namespace jammap {

std::array<double, 2> applied_stress(const ProtocolSpec& p, double t) {
  switch (p.kind) {
    case ProtocolKind::none:
      return {0, 0};
    case ProtocolKind::constant:
      return {p.sigma, 0};
    case ProtocolKind::ramp:
      return {std::min(p.sigma, p.rate * t), 0};
    case ProtocolKind::cycle: {
      const double t_peak = p.sigma_max / p.rate;
      if (t <= t_peak) return {p.rate * t, 0};
      return {std::max(0.0, p.sigma_max - p.rate * (t - t_peak)), 0};
    }
    case ProtocolKind::rotate: {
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
  }
  return {0, 0};
}

double protocol_duration(const ProtocolSpec& p) {
  switch (p.kind) {
    case ProtocolKind::ramp:
      return p.sigma / p.rate;
    case ProtocolKind::cycle:
      return 2 * p.sigma_max / p.rate;
    case ProtocolKind::rotate:
      return p.t_hold + p.turns * p.period;
    default:
      return 0;
  }
}

std::function<std::array<double, 2>(double)> make_stress_protocol(const ProtocolSpec& p) {
  if (p.kind == ProtocolKind::none) return {};
  return [p](double t) { return applied_stress(p, t); };
}

}  // namespace jammap
