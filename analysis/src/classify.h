// The regime of one run from the top plate's trajectory (physics.md §5), decided
// on displacement and block-averaged velocity, never on the instantaneous velocity:
// a jammed plate rings (§4) with a velocity of up to ~1e-2 D/τ but a displacement
// of only ~1e-3 D, and ringing must not read as flow.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace jammap::analysis {

enum class Regime { Flow, FlowAndJam, SlipAndJam, Jam, Undecided };

std::string regime_name(Regime regime);  // "Flow", "Flow & Jam", ...
std::optional<Regime> regime_from_name(const std::string& name);

// Defaults are argued in docs/analysis.md; all are CLI flags of `jamana classify`.
struct ClassifyThresholds {
  double block_time = 2.0;            // τ: velocity is averaged over blocks this long
  double arrest_displacement = 1e-2;  // D: peak-to-peak plate excursion allowed once arrested
  double arrest_hold = 10.0;          // τ: an arrest must last this long before the end
  double flow_velocity = 1e-2;        // D/τ: block velocity below this is not flow
  double steady_ratio = 3.0;          // max/min of block velocities within a steady episode
  double steady_duration = 5.0;       // τ: shortest steady episode that counts as steady flow
  double slip_strain = 5e-3;          // plate strain (displacement / l_z) that separates slip from elastic
  // τ: classify only the series up to this time, as if the run had ended there (the
  // run-length knob of docs/accuracy.md; an early-stopped run is such a prefix). 0: all.
  double until = 0;

  nlohmann::json to_json() const;
};

struct Classification {
  Regime regime = Regime::Undecided;
  bool jammed = false;          // arrested for at least arrest_hold before the end
  bool censored = true;         // the run ended before the jamming outcome was decided
  double observed_until = 0;    // τ, last time in the series
  std::optional<double> t_jam;  // τ, time of arrest (jammed runs only)
  // Longest steady episode before arrest (or in the whole run if not arrested).
  bool steady = false;
  double steady_velocity = 0;               // D/τ, mean over the episode
  double steady_start = 0, steady_end = 0;  // τ
  // Plate displacement from t = 0 to the arrested position (mean over the arrest),
  // D and as strain; it includes the elastic displacement σ l_z / G.
  std::optional<double> slip_displacement, slip_strain;
  double final_displacement = 0;  // D, at the last time
  std::string reason;             // one sentence: why this regime

  nlohmann::json to_json() const;
};

// time: τ, uniformly sampled; displacement: plate displacement along the applied
// stress, D; gap: l_z, D.
Classification classify_regime(const std::vector<double>& time, const std::vector<double>& displacement, double gap,
                               const ClassifyThresholds& thresholds);

}  // namespace jammap::analysis
