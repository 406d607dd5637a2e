// The regime of one run from the top plate's trajectory (docs/physics.md §5), decided
// on displacement and block-averaged velocity, never on the instantaneous velocity:
// a jammed plate rings (§4) with a velocity of up to ~1e-2 D/τ but a displacement
// of only ~1e-3 D, and ringing must not read as flow.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace jammap::analysis {

enum class Regime { Flow, FlowAndJam, SlipAndJam, Jam, Undecided };

std::string regime_name(Regime regime);  // "Flow", "Flow & Jam", ...
std::optional<Regime> regime_from_name(const std::string& name);

// Defaults are argued in docs/analysis.md; all are CLI flags of `jamana classify` (and of
// `phase` and `early-stop`) and keys of the workflow config's `classify:` section, all
// read from kClassifyThresholdFields below.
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

// The one list of the thresholds: the CLI flag (also the workflow config key), the key in
// outputs, the member, and the allowed range. Options, parsing, validation, outputs and
// --help all iterate it; tests/workflow checks the config schema against it.
struct ClassifyThresholdField {
  std::string_view flag;  // without "--"
  std::string_view key;   // in the JSON outputs
  double ClassifyThresholds::*member;
  double minimum;
  bool minimum_allowed;   // true: value >= minimum; false: value > minimum
  std::string_view unit;
};

inline constexpr std::array kClassifyThresholdFields{
    ClassifyThresholdField{"block-time", "block_time", &ClassifyThresholds::block_time, 0, false, "τ"},
    ClassifyThresholdField{"arrest-displacement", "arrest_displacement", &ClassifyThresholds::arrest_displacement, 0,
                           false, "D"},
    ClassifyThresholdField{"arrest-hold", "arrest_hold", &ClassifyThresholds::arrest_hold, 0, false, "τ"},
    ClassifyThresholdField{"flow-velocity", "flow_velocity", &ClassifyThresholds::flow_velocity, 0, false, "D/τ"},
    ClassifyThresholdField{"steady-ratio", "steady_ratio", &ClassifyThresholds::steady_ratio, 1, true, "-"},
    ClassifyThresholdField{"steady-duration", "steady_duration", &ClassifyThresholds::steady_duration, 0, true, "τ"},
    ClassifyThresholdField{"slip-strain", "slip_strain", &ClassifyThresholds::slip_strain, 0, true, "-"},
    ClassifyThresholdField{"until", "until", &ClassifyThresholds::until, 0, true, "τ (0 = the whole run)"},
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
