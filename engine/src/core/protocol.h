// The applied shear stress on the top plate as a function of the run's time.
#pragma once

#include <array>
#include <functional>

#include "scene.h"

namespace jammap {

// (sigma_zx, sigma_zy) at time t since the start of the run, as each protocol struct
// in scene.h defines it (docs/scene.md).
std::array<double, 2> applied_stress(const ProtocolSpec& p, double t);

// The rotate protocol with its settle ending at `settle_end` (>= t_settle; +inf while a
// settle `until: arrested` has not ended): sigma alone before it, then delta_sigma's ramp
// and theta's turns, each later by settle_end - t_settle. settle_end = t_settle is
// applied_stress() bit for bit.
std::array<double, 2> rotate_stress(const RotatingStress& p, double t, double settle_end);

// Simulated time the protocol needs to finish (0 for constant/none), with a rotate
// settle that ended at t_settle.
double protocol_duration(const ProtocolSpec& p);

// Whether the protocol's settle waits for the arrest test (rotate, settle.until arrested).
bool settles_until_arrested(const ProtocolSpec& p);

// sigma(t) of the chosen protocol; empty for NoStress, so the plate stage does no
// work at all. With a settle `until: arrested`, `settle_end` is where the run loop
// records the settle's end (read at every evaluation; +inf until the arrest test holds).
std::function<std::array<double, 2>(double)> make_stress_protocol(const ProtocolSpec& p,
                                                                  const double* settle_end = nullptr);

}  // namespace jammap
