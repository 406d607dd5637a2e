// Runs → phase diagram: per (σ, μ, φ) regime probabilities over seeds and t_jam
// survival; per (σ, μ) the transition lines φ_j1 < φ_j2 < φ_j3, each the φ at
// which one group of regimes becomes more likely than its complement.
#pragma once

#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "censored_fit.h"
#include "classify.h"
#include "statistics.h"

namespace jammap::analysis {

struct RunOutcome {
  double sigma = 0, mu = 0, phi = 0;
  std::uint64_t seed = 0;
  Regime regime = Regime::Undecided;
  bool jammed = false;
  std::optional<double> t_jam;
  double observed_until = 0;
  std::string source;
};

// Which decided regimes lie above each line (1, 2, 3): φ_j1 separates Flow from jamming
// within the run, φ_j2 flow-before-jamming from none, φ_j3 everything from Jam. The one
// definition of the lines, shared by `phase` and `propose`.
bool regime_above_line(int line, Regime r);

constexpr std::array<Regime, 4> kDecidedRegimes{Regime::Flow, Regime::FlowAndJam, Regime::SlipAndJam, Regime::Jam};

struct PhasePoint {
  double sigma = 0, mu = 0, phi = 0;
  std::size_t runs = 0, undecided = 0;
  std::array<std::size_t, 4> counts{};  // in kDecidedRegimes order, over decided runs
  std::array<double, 4> probability{};
  std::array<Interval, 4> interval{};
  Survival t_jam;  // Kaplan–Meier over all runs; not-jammed runs censored at their end
};

struct PhaseLine {
  double sigma = 0, mu = 0;
  Boundary j1, j2, j3;
  JamTimeFit jam_time;  // the censored <t_jam> law over all runs at (σ, μ)
};

struct PhaseDiagram {
  std::vector<PhasePoint> points;
  std::vector<PhaseLine> lines;
  double z = 1.96;
  nlohmann::json to_json() const;
  std::string points_csv() const, lines_csv() const, points_markdown() const, lines_markdown() const;
};

// Lines: the posterior of line_posterior.h, φ_c flat over each (σ, μ)'s scanned φ range
// (extended by 5 %), w log-uniform on [w_min, w_max] (w_max = 0: a quarter of the range).
// The runs the ⟨t_jam⟩ law is fitted to: the lifetimes of the steadily flowing state.
// A Flow & Jam run is an event at its t_jam; a run that has not jammed (Flow, or
// Undecided and not arrested) is censored at observed_until. Slip & Jam and Jam runs
// never flowed steadily, so their arrest time is the length of a slip, not the lifetime
// of a flowing state: they are not data for this law (an arrest at t = 0 would also have
// no density under any waiting-time model).
std::vector<JamTimeRun> flowing_state_lifetimes(const std::vector<const RunOutcome*>& runs);

PhaseDiagram build_phase_diagram(const std::vector<RunOutcome>& runs, double z, double w_min = 1e-4,
                                 double w_max = 0);

}  // namespace jammap::analysis
