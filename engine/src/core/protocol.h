// The applied shear stress on the top plate as a function of the run's time.
#pragma once

#include <array>
#include <functional>

#include "scene.h"

namespace jammap {

// (sigma_zx, sigma_zy) at time t since the start of the run:
//   none:     (0, 0)
//   constant: (sigma, 0)
//   ramp:     (min(sigma, rate t), 0)
//   cycle:    0 -> sigma_max at `rate`, back to 0 at the same rate, then 0
//   rotate:   sigma x alone for t < t_settle, then + delta_sigma (cos theta, sin theta)
//             with delta_sigma rising smoothly over t_ramp; theta = 0 for t < t_hold,
//             then turns at 2 pi / period for `turns` turns and stays there.
std::array<double, 2> applied_stress(const ProtocolSpec& p, double t);

// Simulated time the protocol needs to finish (0 for constant/none).
double protocol_duration(const ProtocolSpec& p);

// sigma(t) of the chosen protocol; empty for NoStress, so the plate stage does no
// work at all.
std::function<std::array<double, 2>(double)> make_stress_protocol(const ProtocolSpec& p);

}  // namespace jammap
