#include "classify.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace jammap::analysis {
namespace {

// Block-averaged velocities: displacement over a block divided by its duration,
// so an oscillation of amplitude A contributes at most 2A/block_time.
struct Blocks {
  std::vector<double> velocity;
  std::vector<std::size_t> first, last;  // sample indices bounding each block
};

Blocks block_velocities(const std::vector<double>& t, const std::vector<double>& x, double block_time) {
  Blocks b;
  const std::size_t n = t.size();
  if (n < 2) return b;
  const double dt = (t.back() - t.front()) / static_cast<double>(n - 1);
  const auto per_block = static_cast<std::size_t>(std::max(1.0, std::round(block_time / dt)));
  for (std::size_t i = 0; i + per_block < n; i += per_block) {
    const std::size_t j = i + per_block;
    b.velocity.push_back((x[j] - x[i]) / (t[j] - t[i]));
    b.first.push_back(i);
    b.last.push_back(j);
  }
  return b;
}

struct Episode {
  std::size_t first = 0, last = 0;  // block indices, inclusive
  bool found = false;
};

// A run of consecutive blocks, all flowing, whose velocities agree within `ratio`.
bool steady_run(const std::vector<double>& v, std::size_t i, std::size_t j, const ClassifyThresholds& th) {
  const auto [lo, hi] = std::minmax_element(v.begin() + static_cast<long>(i), v.begin() + static_cast<long>(j) + 1);
  return *lo >= th.flow_velocity && *hi <= th.steady_ratio * *lo;
}

// Longest steady run among blocks [0, limit).
Episode longest_steady(const std::vector<double>& v, std::size_t limit, const ClassifyThresholds& th) {
  Episode best;
  for (std::size_t i = 0; i < limit; ++i) {
    if (best.found && limit - i <= best.last - best.first + 1) break;  // cannot be beaten
    double lo = v[i], hi = v[i];
    if (lo < th.flow_velocity) continue;
    std::size_t j = i;
    while (j + 1 < limit) {
      const double next = v[j + 1];
      const double new_lo = std::min(lo, next), new_hi = std::max(hi, next);
      if (new_lo < th.flow_velocity || new_hi > th.steady_ratio * new_lo) break;
      lo = new_lo;
      hi = new_hi;
      ++j;
    }
    if (!best.found || j - i > best.last - best.first) best = {i, j, true};
  }
  return best;
}

// The steady run that reaches the last block, extended as far back as it holds.
Episode final_steady(const std::vector<double>& v, const ClassifyThresholds& th) {
  Episode e;
  if (v.empty() || !steady_run(v, v.size() - 1, v.size() - 1, th)) return e;
  std::size_t i = v.size() - 1;
  while (i > 0 && steady_run(v, i - 1, v.size() - 1, th)) --i;
  return {i, v.size() - 1, true};
}

// Earliest sample after which the plate never leaves a band of width `band`:
// the peak-to-peak excursion of the remainder shrinks monotonically with k.
std::size_t arrest_index(const std::vector<double>& x, double band) {
  std::size_t k = x.size() - 1;
  double lo = x[k], hi = x[k];
  while (k > 0) {
    const double new_lo = std::min(lo, x[k - 1]), new_hi = std::max(hi, x[k - 1]);
    if (new_hi - new_lo > band) break;
    lo = new_lo;
    hi = new_hi;
    --k;
  }
  return k;
}

}  // namespace

std::string regime_name(Regime regime) {
  switch (regime) {
    case Regime::Flow:
      return "Flow";
    case Regime::FlowAndJam:
      return "Flow & Jam";
    case Regime::SlipAndJam:
      return "Slip & Jam";
    case Regime::Jam:
      return "Jam";
    case Regime::Undecided:
      return "Undecided";
  }
  return "Undecided";
}

std::optional<Regime> regime_from_name(const std::string& name) {
  for (const Regime r : {Regime::Flow, Regime::FlowAndJam, Regime::SlipAndJam, Regime::Jam, Regime::Undecided}) {
    if (regime_name(r) == name) return r;
  }
  return std::nullopt;
}

nlohmann::json ClassifyThresholds::to_json() const {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& f : kClassifyThresholdFields) out[std::string(f.key)] = this->*f.member;
  return out;
}

nlohmann::json Classification::to_json() const {
  auto optional = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  nlohmann::json out{{"regime", regime_name(regime)},
                     {"jammed", jammed},
                     {"censored", censored},
                     {"observed_until", observed_until},
                     {"t_jam", optional(t_jam)},
                     {"steady", steady},
                     {"steady_velocity", steady ? nlohmann::json(steady_velocity) : nlohmann::json(nullptr)},
                     {"steady_start", steady ? nlohmann::json(steady_start) : nlohmann::json(nullptr)},
                     {"steady_end", steady ? nlohmann::json(steady_end) : nlohmann::json(nullptr)},
                     {"steady_duration", steady ? nlohmann::json(steady_end - steady_start) : nlohmann::json(nullptr)},
                     {"slip_displacement", optional(slip_displacement)},
                     {"slip_strain", optional(slip_strain)},
                     {"final_displacement", final_displacement},
                     {"reason", reason}};
  return out;
}

Classification classify_regime(const std::vector<double>& t, const std::vector<double>& x, double gap,
                               const ClassifyThresholds& th) {
  Classification c;
  if (t.size() != x.size() || t.size() < 2) {
    c.reason = "fewer than two samples: nothing can be decided";
    return c;
  }
  c.observed_until = t.back();
  c.final_displacement = x.back() - x.front();
  const Blocks blocks = block_velocities(t, x, th.block_time);

  const std::size_t k = arrest_index(x, th.arrest_displacement);
  const double arrested_for = t.back() - t[k];
  c.jammed = arrested_for >= th.arrest_hold;

  auto adopt = [&](const Episode& e) {
    c.steady = true;
    c.steady_start = t[blocks.first[e.first]];
    c.steady_end = t[blocks.last[e.last]];
    c.steady_velocity = (x[blocks.last[e.last]] - x[blocks.first[e.first]]) / (c.steady_end - c.steady_start);
  };
  std::ostringstream why;

  if (c.jammed) {
    c.censored = false;
    c.t_jam = t[k];
    double sum = 0;
    for (std::size_t i = k; i < x.size(); ++i) sum += x[i];
    c.slip_displacement = sum / static_cast<double>(x.size() - k) - x.front();
    c.slip_strain = *c.slip_displacement / gap;
    // Only blocks that end before the arrest can hold the flow that preceded it.
    std::size_t before = 0;
    while (before < blocks.last.size() && blocks.last[before] <= k) ++before;
    const Episode e = longest_steady(blocks.velocity, before, th);
    const bool flowed = e.found && t[blocks.last[e.last]] - t[blocks.first[e.first]] >= th.steady_duration;
    why << "arrested at t = " << t[k] << " (excursion < " << th.arrest_displacement << " D for " << arrested_for
        << " tau); ";
    if (flowed) {
      adopt(e);
      c.regime = Regime::FlowAndJam;
      why << "steady flow at " << c.steady_velocity << " D/tau for " << c.steady_end - c.steady_start << " tau before";
    } else if (std::abs(*c.slip_strain) >= th.slip_strain) {
      c.regime = Regime::SlipAndJam;
      why << "no steady flow; slip strain " << *c.slip_strain << " >= " << th.slip_strain;
    } else {
      c.regime = Regime::Jam;
      why << "no steady flow; strain " << *c.slip_strain << " < " << th.slip_strain << " (elastic)";
    }
  } else {
    c.censored = true;
    const Episode e = final_steady(blocks.velocity, th);
    const bool flowing = e.found && t[blocks.last[e.last]] - t[blocks.first[e.first]] >= th.steady_duration;
    if (flowing) {
      adopt(e);
      c.regime = Regime::Flow;
      why << "steady flow at " << c.steady_velocity << " D/tau for the last " << c.steady_end - c.steady_start
          << " tau; not jammed by t = " << t.back() << " (t_jam censored)";
    } else {
      c.regime = Regime::Undecided;
      if (arrested_for >= th.block_time) {
        why << "arrested only for the last " << arrested_for << " tau (< " << th.arrest_hold << ")";
      } else {
        why << "still moving at the end but not in steady flow";
      }
      why << "; the run is too short to decide";
    }
  }
  c.reason = why.str();
  return c;
}

}  // namespace jammap::analysis
