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
PhaseDiagram build_phase_diagram(const std::vector<RunOutcome>& runs, double z, double w_min = 1e-4,
                                 double w_max = 0);

}  // namespace jammap::analysis
