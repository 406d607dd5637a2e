// Numbers derived from the contact law that validation and presets need
// (docs/physics.md §2). Equal spheres of mass m; reduced mass m/2.
#pragma once

#include <cmath>

namespace jammap {

// Duration of a binary collision of equal spheres (contact ends at delta = 0).
inline double collision_time(double k_n, double gamma_n, double mass = 1.0) {
  const double w2 = 2.0 * k_n / mass - 0.25 * gamma_n * gamma_n;
  return w2 > 0 ? M_PI / std::sqrt(w2) : INFINITY;
}

// Normal restitution coefficient of that collision: the dashpot (gamma_n m_eff v_n)
// damps the relative motion at rate gamma_n / 2 for a time t_c.
inline double restitution_coefficient(double k_n, double gamma_n, double mass = 1.0) {
  return std::exp(-0.5 * gamma_n * collision_time(k_n, gamma_n, mass));
}

// Velocity-Verlet stability bound for a grain with Z_max = 12 springs of k_n:
// dt < 2 / (sqrt(Z_max) * omega_0), omega_0 = sqrt(k_n / m_eff), m_eff = m/2.
inline double stable_time_step(double k_n, double mass = 1.0) {
  const double omega0 = std::sqrt(k_n / (0.5 * mass));
  return 2.0 / (std::sqrt(12.0) * omega0);
}

}  // namespace jammap

namespace jammap {

// The step a scene asks for: dt_over_tc * t_c when dt_over_tc > 0, else dt.
inline double effective_time_step(double dt, double dt_over_tc, double k_n, double gamma_n) {
  return dt_over_tc > 0 ? dt_over_tc * collision_time(k_n, gamma_n) : dt;
}

}  // namespace jammap
