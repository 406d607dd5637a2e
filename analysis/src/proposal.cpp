#include "proposal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "input_error.h"

namespace jammap::analysis {
namespace {

const char* const kLineNames[3] = {"phi_j1", "phi_j2", "phi_j3"};

bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a) + std::abs(b)); }

// Lattice values are rounded to 1e-10 so that they print as the decimals they are.
double tidy(double x) { return std::round(x * 1e10) / 1e10; }

// ---- plan parsing: every failure names its key and what was expected ----

[[noreturn]] void bad(const std::string& where, const std::string& key, const std::string& expected,
                      const nlohmann::json* got) {
  throw InputError(where + ": " + key + ": expected " + expected +
                   (got ? ", got " + got->dump() : std::string(", missing")));
}

// j[key], shown as prefix + key in messages ("targets[0].precision").
double number(const nlohmann::json& j, const std::string& where, const std::string& prefix, const std::string& key,
              const std::string& expected, bool required, double fallback) {
  if (!j.contains(key)) {
    if (required) bad(where, prefix + key, expected, nullptr);
    return fallback;
  }
  if (!j.at(key).is_number()) bad(where, prefix + key, expected, &j.at(key));
  return j.at(key).get<double>();
}

double whole(const nlohmann::json& j, const std::string& where, const std::string& prefix, const std::string& key,
             double minimum, bool required, double fallback) {
  const std::string expected = "an integer >= " + std::to_string(static_cast<long long>(minimum));
  const double x = number(j, where, prefix, key, expected, required, fallback);
  if (j.contains(key) && (x < minimum || x != std::floor(x) || x > 1e15)) bad(where, prefix + key, expected, &j.at(key));
  return x;
}

}  // namespace

Plan parse_plan(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw InputError(where + ": expected a JSON object with targets, batch, phi_step, first_seed, t_max");
  for (const auto& [key, unused] : j.items()) {
    static const char* known[] = {"targets", "batch", "coarse", "phi_step", "first_seed", "t_max", "t_max_cap", "w_min", "w_max"};
    if (std::find(std::begin(known), std::end(known), key) == std::end(known))
      throw InputError(where + ": " + key + ": unknown key (expected targets, batch, coarse, phi_step, first_seed, t_max, "
                                            "t_max_cap, w_min, w_max)");
  }
  Plan plan;
  plan.batch = static_cast<std::size_t>(whole(j, where, "", "batch", 1, true, 0));
  plan.coarse = static_cast<std::size_t>(whole(j, where, "", "coarse", 2, false, std::max<double>(plan.batch, 2)));
  plan.first_seed = static_cast<std::uint64_t>(whole(j, where, "", "first_seed", 0, true, 0));
  plan.phi_step = number(j, where, "", "phi_step", "a number > 0", true, 0);
  if (!(plan.phi_step > 0)) bad(where, "phi_step", "a number > 0", &j.at("phi_step"));
  plan.t_max = number(j, where, "", "t_max", "a number > 0", true, 0);
  if (!(plan.t_max > 0)) bad(where, "t_max", "a number > 0", &j.at("t_max"));
  plan.t_max_cap = number(j, where, "", "t_max_cap", "a number >= t_max", false, 8 * plan.t_max);
  if (!(plan.t_max_cap >= plan.t_max)) bad(where, "t_max_cap", "a number >= t_max", &j.at("t_max_cap"));
  plan.w_min = number(j, where, "", "w_min", "a number > 0", false, 1e-4);
  if (!(plan.w_min > 0)) bad(where, "w_min", "a number > 0", &j.at("w_min"));
  plan.w_max = number(j, where, "", "w_max", "0 (a quarter of the range) or a number > w_min", false, 0);
  if (plan.w_max != 0 && !(plan.w_max > plan.w_min)) bad(where, "w_max", "0 or a number > w_min", &j.at("w_max"));
  if (!j.contains("targets")) bad(where, "targets", "a non-empty array of {sigma, mu, phi, precision}", nullptr);
  const auto& targets = j.at("targets");
  if (!targets.is_array() || targets.empty())
    bad(where, "targets", "a non-empty array of {sigma, mu, phi, precision}", &targets);
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const auto& t = targets[i];
    const std::string key = "targets[" + std::to_string(i) + "]";
    if (!t.is_object()) bad(where, key, "an object {sigma, mu, phi, precision}", &t);
    for (const auto& [k, unused] : t.items())
      if (k != "sigma" && k != "mu" && k != "phi" && k != "precision" && k != "budget")
        throw InputError(where + ": " + key + "." + k + ": unknown key (expected sigma, mu, phi, precision, budget)");
    PlanTarget target;
    target.sigma = number(t, where, key + ".", "sigma", "a number", true, 0);
    target.mu = number(t, where, key + ".", "mu", "a number >= 0", true, 0);
    if (target.mu < 0) bad(where, key + ".mu", "a number >= 0", &t.at("mu"));
    if (!t.contains("phi") || !t.at("phi").is_array() || t.at("phi").size() != 2 || !t.at("phi")[0].is_number() ||
        !t.at("phi")[1].is_number())
      bad(where, key + ".phi", "[lo, hi] with 0 < lo < hi < 0.74", t.contains("phi") ? &t.at("phi") : nullptr);
    target.phi_lo = t.at("phi")[0].get<double>(), target.phi_hi = t.at("phi")[1].get<double>();
    if (!(target.phi_lo > 0 && target.phi_lo < target.phi_hi && target.phi_hi < 0.74))
      bad(where, key + ".phi", "[lo, hi] with 0 < lo < hi < 0.74", &t.at("phi"));
    if (target.phi_hi - target.phi_lo < plan.phi_step)
      bad(where, key + ".phi", "a range at least phi_step wide", &t.at("phi"));
    if (!t.contains("precision")) bad(where, key + ".precision", "a number > 0 or {phi_j1, phi_j2, phi_j3}", nullptr);
    const auto& p = t.at("precision");
    for (int k = 0; k < 3; ++k) {
      const nlohmann::json* value = p.is_object() ? (p.contains(kLineNames[k]) ? &p.at(kLineNames[k]) : nullptr) : &p;
      const std::string name = key + ".precision" + (p.is_object() ? std::string(".") + kLineNames[k] : "");
      if (!value || !value->is_number() || !(value->get<double>() > 0))
        bad(where, name, "a number > 0 (or an object of one per line)", value);
      target.precision[static_cast<std::size_t>(k)] = value->get<double>();
    }
    if (t.contains("budget"))
      target.budget = static_cast<std::size_t>(whole(t, where, key + ".", "budget", 1, true, 0));
    plan.targets.push_back(target);
  }
  return plan;
}

namespace {

// The state of one line during the greedy batch: its posterior cells, reweighted by
// the fantasised outcomes of the runs chosen so far in this batch.
struct LineState {
  std::vector<double> phi_c, w, weight;
  double precision = 0, mean = 0, var = 0;
  double expected_var = 0;  // Var(φ_c) expected after the runs chosen so far
  bool active = false;

  void moments() {
    double s = 0, m = 0, q = 0;
    for (std::size_t i = 0; i < weight.size(); ++i) s += weight[i], m += weight[i] * phi_c[i];
    m /= s;
    for (std::size_t i = 0; i < weight.size(); ++i) q += weight[i] * (phi_c[i] - m) * (phi_c[i] - m);
    for (double& x : weight) x /= s;
    mean = m, var = q / s;
  }
};

double probability(double phi, double phi_c, double w) { return 1 / (1 + std::exp(-(phi - phi_c) / w)); }

// Expected reduction of Var(φ_c) by one outcome y at φ: Var − E_y Var(φ_c | y)
// = Cov(φ_c, P(φ))² / (p̄ (1 − p̄)), p̄ = E P(φ) (law of total variance for a binary y).
double variance_reduction(const LineState& s, double phi) {
  double pbar = 0, cov = 0;
  for (std::size_t i = 0; i < s.weight.size(); ++i) {
    const double p = probability(phi, s.phi_c[i], s.w[i]);
    pbar += s.weight[i] * p;
    cov += s.weight[i] * p * (s.phi_c[i] - s.mean);
  }
  const double denominator = pbar * (1 - pbar);
  return denominator > 1e-15 ? cov * cov / denominator : 0.0;
}

// The fantasy for the rest of the batch: the more probable outcome (p̄ ≥ 1/2: y = 1),
// applied as a real observation ("believer"). Deterministic, and it spreads a batch:
// for a sharp line in a gap the next run goes into the half the fantasy leaves open,
// as bisection would, where the expected outcome as a fractional observation
// (weights × P^p̄ (1 − P)^(1−p̄)) piles every run of the batch onto one φ.
void fantasise(LineState& s, double phi) {
  double pbar = 0;
  for (std::size_t i = 0; i < s.weight.size(); ++i) pbar += s.weight[i] * probability(phi, s.phi_c[i], s.w[i]);
  const bool positive = pbar >= 0.5;
  for (std::size_t i = 0; i < s.weight.size(); ++i) {
    const double p = probability(phi, s.phi_c[i], s.w[i]);
    s.weight[i] *= positive ? p : 1 - p;
  }
  s.moments();
}

struct TargetRuns {
  std::vector<const RunOutcome*> all;
  std::map<double, std::size_t> runs_at, undecided_at;  // by φ (exact φ of the runs)
};

std::size_t count_near(const std::map<double, std::size_t>& m, double phi) {
  std::size_t n = 0;
  for (auto it = m.lower_bound(phi - 1e-9); it != m.end() && it->first <= phi + 1e-9; ++it) n += it->second;
  return n;
}

std::uint64_t next_seed(const TargetRuns& t, const std::vector<ProposedRun>& proposed, const PlanTarget& target,
                        double phi, std::uint64_t first) {
  std::vector<std::uint64_t> used;
  for (const RunOutcome* r : t.all)
    if (same(r->phi, phi)) used.push_back(r->seed);
  for (const ProposedRun& p : proposed)
    if (same(p.sigma, target.sigma) && same(p.mu, target.mu) && same(p.phi, phi)) used.push_back(p.seed);
  std::uint64_t seed = first;
  while (std::find(used.begin(), used.end(), seed) != used.end()) ++seed;
  return seed;
}

std::string line_list(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}

std::string number_text(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

}  // namespace

ProposalResult propose(const std::vector<RunOutcome>& runs, const Plan& plan) {
  ProposalResult result;
  std::vector<std::string> open, spent;
  for (const PlanTarget& target : plan.targets) {
    TargetRuns t;
    for (const RunOutcome& r : runs)
      if (same(r.sigma, target.sigma) && same(r.mu, target.mu)) {
        t.all.push_back(&r);
        ++t.runs_at[r.phi];
        if (r.regime == Regime::Undecided) ++t.undecided_at[r.phi];
      }
    // The paper's φ_j1 law, so that a driver sees when its runs (docs: "where runs must
    // go for it") have made it determined.
    result.laws.push_back({target.sigma, target.mu, fit_jam_time_censored(flowing_state_lifetimes(t.all))});
    const std::string where = "sigma=" + number_text(target.sigma) + " mu=" + number_text(target.mu);
    const LinePrior prior = prior_for_range(target.phi_lo, target.phi_hi, plan.w_min, plan.w_max);
    std::array<LineState, 3> state;
    std::vector<std::string> above_target;
    for (int k = 1; k <= 3; ++k) {
      // Undecided runs have shown no regime: they are not data for any line.
      std::map<double, BinaryCounts> counts;
      LineStatus status;
      status.sigma = target.sigma, status.mu = target.mu, status.line = k;
      for (const RunOutcome* r : t.all) {
        if (r->regime == Regime::Undecided) {
          ++status.undecided;
          continue;
        }
        BinaryCounts& c = counts[r->phi];
        c.phi = r->phi, ++c.n, c.k += regime_above_line(k, r->regime) ? 1 : 0;
        ++status.decided;
      }
      std::vector<BinaryCounts> list;
      for (const auto& [phi, c] : counts) list.push_back(c);
      status.posterior = line_posterior(list, prior);
      status.precision = target.precision[static_cast<std::size_t>(k - 1)];
      status.at_target = status.decided > 0 && status.posterior.sd <= status.precision;
      if (!status.at_target) above_target.push_back(where + " " + kLineNames[k - 1]);
      LineState& s = state[static_cast<std::size_t>(k - 1)];
      // Cells with less than 1e-12 of the mass cannot change any expectation here.
      for (std::size_t i = 0; i < status.posterior.weight.size(); ++i)
        if (status.posterior.weight[i] > 1e-12) {
          s.phi_c.push_back(status.posterior.phi_c[i]);
          s.w.push_back(status.posterior.w[i]);
          s.weight.push_back(status.posterior.weight[i]);
        }
      s.moments();
      s.expected_var = status.posterior.sd * status.posterior.sd;
      s.precision = status.precision;
      s.active = !status.at_target;
      result.lines.push_back(status);
    }
    if (above_target.empty()) continue;
    const std::size_t have = t.all.size();
    if (target.budget && have >= *target.budget) {
      spent.push_back(where);
      continue;
    }
    open.insert(open.end(), above_target.begin(), above_target.end());
    const std::size_t room = target.budget ? *target.budget - have : std::numeric_limits<std::size_t>::max();
    const auto steps = static_cast<std::size_t>(std::floor((target.phi_hi - target.phi_lo) / plan.phi_step + 1e-9));
    std::vector<double> lattice;
    for (std::size_t i = 0; i <= steps; ++i) lattice.push_back(tidy(target.phi_lo + static_cast<double>(i) * plan.phi_step));

    if (t.all.empty()) {
      // Coarse start: evenly over the range (cell centres), snapped to the lattice.
      const std::size_t n = std::min(plan.coarse, room);
      for (std::size_t i = 0; i < n; ++i) {
        const double x = target.phi_lo + (target.phi_hi - target.phi_lo) * (static_cast<double>(i) + 0.5) / n;
        const double phi = tidy(target.phi_lo + std::round((x - target.phi_lo) / plan.phi_step) * plan.phi_step);
        result.proposals.push_back({target.sigma, target.mu, phi, next_seed(t, result.proposals, target, phi, plan.first_seed)});
      }
      continue;
    }

    // Candidates: the lattice and the φ of the finished runs inside the range.
    std::vector<double> candidates = lattice;
    for (const auto& [phi, n] : t.runs_at)
      if (phi >= target.phi_lo - 1e-12 && phi <= target.phi_hi + 1e-12) candidates.push_back(phi);
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end(), [](double a, double b) { return same(a, b); }),
                     candidates.end());
    std::vector<const RunOutcome*> extended;
    const std::size_t batch = std::min(plan.batch, room);
    for (std::size_t b = 0; b < batch; ++b) {
      double best_score = 0, best_phi = 0;
      for (const double phi : candidates) {
        // A new run at φ adds an outcome only if it decides: discount by the
        // undecided fraction seen there, U/(N + 1) (zero where nothing ran).
        const double decides =
            1 - static_cast<double>(count_near(t.undecided_at, phi)) / static_cast<double>(count_near(t.runs_at, phi) + 1);
        double score = 0;
        for (const LineState& s : state)
          if (s.active) score += variance_reduction(s, phi) / (s.precision * s.precision);
        score *= decides;
        if (score > best_score * (1 + 1e-12)) best_score = score, best_phi = phi;  // ties: the smaller φ
      }
      if (!(best_score > 0)) break;
      const double decides = 1 - static_cast<double>(count_near(t.undecided_at, best_phi)) /
                                     static_cast<double>(count_near(t.runs_at, best_phi) + 1);
      // Extension rule: where at least half of the runs at φ are Undecided, a new run
      // there would likely be Undecided too; resume one of them to twice its length
      // (capped at t_max_cap) instead — for the same cost as a new run of its length.
      const std::size_t n_at = count_near(t.runs_at, best_phi), u_at = count_near(t.undecided_at, best_phi);
      const RunOutcome* to_extend = nullptr;
      if (2 * u_at >= n_at && u_at > 0)
        for (const RunOutcome* r : t.all)
          if (r->regime == Regime::Undecided && same(r->phi, best_phi) && r->observed_until < plan.t_max_cap &&
              std::find(extended.begin(), extended.end(), r) == extended.end() &&
              (!to_extend || r->seed < to_extend->seed))
            to_extend = r;
      if (to_extend) {
        extended.push_back(to_extend);
        result.extend.push_back({to_extend, std::min(plan.t_max_cap, 2 * std::max(to_extend->observed_until, plan.t_max / 2))});
      } else {
        result.proposals.push_back(
            {target.sigma, target.mu, best_phi, next_seed(t, result.proposals, target, best_phi, plan.first_seed)});
      }
      bool any = false;
      for (LineState& s : state) {
        // The expected variance after the outcome (law of total variance) decides when a
        // line needs no more runs in this batch; the fantasy only steers the next choice.
        s.expected_var -= variance_reduction(s, best_phi) * decides;
        fantasise(s, best_phi);
        if (s.active && s.expected_var <= s.precision * s.precision) s.active = false;
        any = any || s.active;
      }
      if (!any) break;
    }
  }
  result.done = open.empty();
  if (result.done)
    result.reason = spent.empty() ? "every line at its target precision"
                                  : "budget spent at " + line_list(spent) + "; every other line at its target";
  else
    result.reason = "above target: " + line_list(open) + (spent.empty() ? "" : "; budget spent at " + line_list(spent));
  return result;
}

nlohmann::json ProposalResult::to_json() const {
  nlohmann::json lines_json = nlohmann::json::array();
  for (const LineStatus& l : lines) {
    const LinePosterior& p = l.posterior;
    lines_json.push_back({{"sigma", l.sigma},
                          {"mu", l.mu},
                          {"line", kLineNames[l.line - 1]},
                          {"phi", p.mean},
                          {"se", p.sd},
                          {"lo68", p.lo68},
                          {"hi68", p.hi68},
                          {"lo95", p.lo95},
                          {"hi95", p.hi95},
                          {"width", p.width_median},
                          {"precision", l.precision},
                          {"at_target", l.at_target},
                          {"decided_runs", l.decided},
                          {"undecided_runs", l.undecided},
                          {"estimator", kPosteriorEstimator}});
  }
  nlohmann::json proposals_json = nlohmann::json::array();
  for (const ProposedRun& p : proposals)
    proposals_json.push_back({{"sigma", p.sigma}, {"mu", p.mu}, {"phi", p.phi}, {"seed", p.seed}});
  nlohmann::json extend_json = nlohmann::json::array();
  for (const Extension& e : extend)
    extend_json.push_back({{"source", e.run->source},
                           {"sigma", e.run->sigma},
                           {"mu", e.run->mu},
                           {"phi", e.run->phi},
                           {"seed", e.run->seed},
                           {"observed_until", e.run->observed_until},
                           {"t_max", e.t_max}});
  nlohmann::json laws_json = nlohmann::json::array();
  for (const TargetLaw& l : laws) laws_json.push_back({{"sigma", l.sigma}, {"mu", l.mu}, {"jam_time", l.jam_time.to_json()}});
  return {{"lines", lines_json}, {"laws", laws_json}, {"proposals", proposals_json}, {"extend", extend_json}, {"done", done}, {"reason", reason}};
}

}  // namespace jammap::analysis
