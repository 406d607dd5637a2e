// The proposal rule of a precision-driven mapping: from the finished runs and a plan
// (per (σ, μ) a φ range and a target standard error per line), the current estimate of
// every line and the next batch of runs, chosen where they shrink the lines' posterior
// variance most. A deterministic function of its inputs: no clock, no random numbers,
// ties broken towards the smaller φ. docs/analysis.md (propose) states the rule.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "censored_fit.h"
#include "line_posterior.h"
#include "phase.h"

namespace jammap::analysis {

struct PlanTarget {
  double sigma = 0, mu = 0, phi_lo = 0, phi_hi = 0;
  std::array<double, 3> precision{};   // target standard error of φ_j1, φ_j2, φ_j3
  std::optional<std::size_t> budget;   // most runs at this (σ, μ), finished ones included
};

struct Plan {
  std::vector<PlanTarget> targets;
  std::size_t batch = 8;     // new runs per target and round
  std::size_t coarse = 8;    // runs of the coarse start (no runs yet at the target)
  double phi_step = 5e-4;    // candidate lattice: phi_lo + k phi_step
  std::uint64_t first_seed = 1;
  double t_max = 100;        // of a new run
  double t_max_cap = 800;    // an Undecided run is never extended beyond this
  double w_min = 1e-4, w_max = 0;  // the width prior (line_posterior.h); 0: a quarter of the range
};

// Throws InputError "<where>: <key>: expected ..., got ..." for the first bad key.
Plan parse_plan(const nlohmann::json& plan, const std::string& where);

struct LineStatus {
  double sigma = 0, mu = 0;
  int line = 1;  // 1, 2, 3: φ_j1, φ_j2, φ_j3
  LinePosterior posterior;
  double precision = 0;
  bool at_target = false;
  std::size_t decided = 0, undecided = 0;
};

struct ProposedRun {
  double sigma = 0, mu = 0, phi = 0;
  std::uint64_t seed = 0;
};

struct Extension {
  const RunOutcome* run = nullptr;
  double t_max = 0;
};

struct TargetLaw {
  double sigma = 0, mu = 0;
  JamTimeFit jam_time;  // the censored <t_jam> law over the target's runs
};

struct ProposalResult {
  std::vector<LineStatus> lines;
  std::vector<TargetLaw> laws;
  std::vector<ProposedRun> proposals;
  std::vector<Extension> extend;
  bool done = false;
  std::string reason;
  nlohmann::json to_json() const;
};

ProposalResult propose(const std::vector<RunOutcome>& runs, const Plan& plan);

}  // namespace jammap::analysis
