// The response to a stress cycle (docs/physics.md §6.4, the paper's Figs. 7–9): σ ramps
// 0 → σ_m → 0 at `rate`; the strain is ε(t) = Δx_plate(t)/l_z, and the residual strain
// ε_r = ΔL/l_z is the plate displacement once the stress is back at 0 and the plate
// has settled.
#pragma once

#include <array>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace jammap::analysis {

// protocol.type "cycle" as stored in the run's scene (docs/scene.md).
struct CycleProtocol {
  double sigma_max = 0;  // σ_m, m/(D τ²)
  double rate = 0;       // |dσ/dt|, m/(D τ³)
};

// Defaults are argued in docs/analysis.md; all are flags of `jamana cycle`.
struct CycleOptions {
  double settle_time = 10;       // τ: ε_r is the mean over the last settle_time of the run, after the cycle
  double settle_fraction = 0.05;  // settled iff the drift over that window < this × the peak displacement
  std::size_t points = 400;       // samples of the output curve

  nlohmann::json to_json() const;
};

struct CycleResult {
  CycleProtocol protocol;
  double gap_between_plates = 0;  // l_z, D
  double t_peak = 0, t_end = 0;   // τ: σ = σ_m, and σ back at 0
  double observed_until = 0;      // τ
  double peak_strain = 0;         // ε at t_peak
  double max_strain = 0;          // max ε over [0, t_end]
  std::optional<double> secant_modulus;  // σ_m / ε(t_peak)
  double residual_strain = 0;            // ε_r: mean ε over the settle window
  double residual_strain_spread = 0;     // standard deviation of ε over the window (ringing)
  double window_start = 0, window_end = 0;  // τ
  double drift = 0;                      // D: least-squares slope × window length
  bool settled = false;
  std::string settle_reason;
  double loop_area = 0;  // ∫ σ dε over [0, t_end]: the work per unit volume done by the applied stress
  std::vector<double> t, sigma, strain;  // decimated curve

  nlohmann::json to_json() const;
};

// time: τ, increasing, from 0; position: unwrapped top-plate displacement, D; stress:
// applied (σ_zx, σ_zy); gap: l_z, D. Throws InputError (no file name) if the series
// ends before the stress is back at 0.
CycleResult analyse_cycle(const std::vector<double>& time, const std::vector<std::array<double, 2>>& position,
                          const std::vector<std::array<double, 2>>& stress, const CycleProtocol& protocol, double gap,
                          const CycleOptions& options);

}  // namespace jammap::analysis
