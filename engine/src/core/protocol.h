// The applied shear stress on the top plate as a function of the run's time.
#pragma once

#include <array>
#include <functional>

#include "scene.h"

namespace jammap {

// (sigma_zx, sigma_zy) at time t since the start of the run, as each protocol struct
// in scene.h defines it (docs/scene.md).
std::array<double, 2> applied_stress(const ProtocolSpec& p, double t);

// Simulated time the protocol needs to finish (0 for constant/none).
double protocol_duration(const ProtocolSpec& p);

// sigma(t) of the chosen protocol; empty for NoStress, so the plate stage does no
// work at all.
std::function<std::array<double, 2>(double)> make_stress_protocol(const ProtocolSpec& p);

}  // namespace jammap
