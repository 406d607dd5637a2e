#include "phase.h"

#include "line_posterior.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace jammap::analysis {

std::vector<JamTimeRun> flowing_state_lifetimes(const std::vector<const RunOutcome*>& runs) {
  std::vector<JamTimeRun> out;
  for (const RunOutcome* r : runs) {
    if (r->regime == Regime::FlowAndJam && r->jammed && r->t_jam) {
      out.push_back({r->phi, *r->t_jam, true});
    } else if (!r->jammed && (r->regime == Regime::Flow || r->regime == Regime::Undecided)) {
      out.push_back({r->phi, r->observed_until, false});
    }
  }
  return out;
}

bool regime_above_line(int line, Regime r) {
  switch (line) {
    case 1:
      return r != Regime::Flow;
    case 2:
      return r == Regime::SlipAndJam || r == Regime::Jam;
    default:
      return r == Regime::Jam;
  }
}
namespace {

using Key = std::array<double, 3>;  // σ, μ, φ as stored in the scenes

std::string number(double x, int digits = 6) {
  std::ostringstream out;
  out << std::setprecision(digits) << x;
  return out.str();
}

nlohmann::json boundary_json(const Boundary& b) {
  nlohmann::json out{{"found", b.found}, {"estimator", b.estimator}, {"note", b.note}};
  out["phi"] = b.found ? nlohmann::json(b.phi) : nlohmann::json(nullptr);
  out["error"] = b.found ? nlohmann::json(b.error) : nlohmann::json(nullptr);
  if (b.found) {
    out["se"] = b.error;
    out["interval68"] = {b.lo68, b.hi68};
    out["interval95"] = {b.lo95, b.hi95};
  }
  if (b.found && b.width > 0) out["logistic_width"] = b.width;
  return out;
}

std::string boundary_cell(const Boundary& b) { return b.found ? number(b.phi, 5) + " ± " + number(b.error, 2) : "–"; }

}  // namespace

PhaseDiagram build_phase_diagram(const std::vector<RunOutcome>& runs, double z, double w_min, double w_max) {
  PhaseDiagram d;
  d.z = z;
  std::map<Key, std::vector<const RunOutcome*>> grouped;
  for (const RunOutcome& r : runs) grouped[{r.sigma, r.mu, r.phi}].push_back(&r);
  std::map<std::array<double, 2>, std::vector<const PhasePoint*>> by_line;
  d.points.reserve(grouped.size());
  for (const auto& [key, members] : grouped) {
    PhasePoint p;
    p.sigma = key[0], p.mu = key[1], p.phi = key[2];
    p.runs = members.size();
    std::vector<Observation> observations;
    for (const RunOutcome* r : members) {
      if (r->regime == Regime::Undecided) ++p.undecided;
      for (std::size_t i = 0; i < kDecidedRegimes.size(); ++i) p.counts[i] += r->regime == kDecidedRegimes[i];
      // A run that has not jammed by its end jams later, if at all: censored.
      observations.push_back(r->jammed && r->t_jam ? Observation{*r->t_jam, true}
                                                   : Observation{r->observed_until, false});
    }
    const std::size_t decided = p.runs - p.undecided;
    for (std::size_t i = 0; i < 4; ++i) {
      p.probability[i] = decided ? static_cast<double>(p.counts[i]) / static_cast<double>(decided) : 0;
      p.interval[i] = wilson_interval(p.counts[i], decided, z);
    }
    p.t_jam = kaplan_meier(observations);
    d.points.push_back(p);
  }
  for (const PhasePoint& p : d.points) by_line[{p.sigma, p.mu}].push_back(&p);
  for (const auto& [key, points] : by_line) {
    PhaseLine line;
    line.sigma = key[0], line.mu = key[1];
    // The mapped range is the scanned one: φ_c's flat prior covers it (slightly extended).
    double lo = points.front()->phi, hi = lo;
    for (const PhasePoint* p : points) lo = std::min(lo, p->phi), hi = std::max(hi, p->phi);
    const LinePrior prior = prior_for_range(lo, hi > lo ? hi : lo + 1e-3, w_min, w_max);
    for (int which = 1; which <= 3; ++which) {
      std::vector<BinaryCounts> counts;
      for (const PhasePoint* p : points) {
        BinaryCounts c{p->phi, 0, p->runs - p->undecided};
        for (std::size_t i = 0; i < 4; ++i)
          if (regime_above_line(which, kDecidedRegimes[i])) c.k += p->counts[i];
        counts.push_back(c);
      }
      (which == 1 ? line.j1 : which == 2 ? line.j2 : line.j3) = posterior_boundary(counts, prior);
    }
    // The paper's φ_j1: where <t_jam> diverges, from every run (censored ones as censored).
    std::vector<const RunOutcome*> here;
    for (const RunOutcome& r : runs)
      if (r.sigma == line.sigma && r.mu == line.mu) here.push_back(&r);
    line.jam_time = fit_jam_time_censored(flowing_state_lifetimes(here));
    if (line.j1.found)
      line.j1.note += (line.j1.note.empty() ? "" : "; ") +
                      std::string(
                          "P(jammed within the run) = 1/2: depends on run length; "
                          "the divergence of <t_jam> (jamana fit --law jam_time) is the paper's definition");
    d.lines.push_back(line);
  }
  return d;
}

nlohmann::json PhaseDiagram::to_json() const {
  nlohmann::json points_json = nlohmann::json::array();
  for (const PhasePoint& p : points) {
    nlohmann::json regimes = nlohmann::json::object();
    for (std::size_t i = 0; i < 4; ++i) {
      regimes[regime_name(kDecidedRegimes[i])] = {{"count", p.counts[i]},
                                                  {"probability", p.probability[i]},
                                                  {"interval", {p.interval[i].lo, p.interval[i].hi}}};
    }
    nlohmann::json km{{"events", p.t_jam.events},
                      {"censored", p.t_jam.censored},
                      {"median", p.t_jam.median ? nlohmann::json(*p.t_jam.median) : nlohmann::json(nullptr)},
                      {"restricted_mean", p.t_jam.restricted_mean},
                      {"horizon", p.t_jam.horizon},
                      {"mean_is_lower_bound", p.t_jam.mean_is_lower_bound},
                      {"time", p.t_jam.time},
                      {"survival", p.t_jam.survival}};
    points_json.push_back({{"sigma", p.sigma},
                           {"mu", p.mu},
                           {"phi", p.phi},
                           {"runs", p.runs},
                           {"undecided", p.undecided},
                           {"regimes", regimes},
                           {"t_jam_kaplan_meier", km}});
  }
  nlohmann::json lines_json = nlohmann::json::array();
  for (const PhaseLine& l : lines) {
    lines_json.push_back({{"sigma", l.sigma},
                          {"mu", l.mu},
                          {"phi_j1", boundary_json(l.j1)},
                          {"phi_j2", boundary_json(l.j2)},
                          {"phi_j3", boundary_json(l.j3)},
                          {"jam_time_law", l.jam_time.to_json()}});
  }
  return {{"points", points_json}, {"lines", lines_json}, {"interval", "Wilson score, z = " + number(z)}};
}

std::string PhaseDiagram::points_csv() const {
  std::ostringstream out;
  out << "sigma,mu,phi,runs,undecided";
  for (const Regime r : kDecidedRegimes) {
    std::string name = regime_name(r);
    for (char& ch : name)
      if (ch == ' ' || ch == '&') ch = '_';
    out << ",p_" << name << ",lo_" << name << ",hi_" << name;
  }
  out << ",t_jam_median,t_jam_restricted_mean,t_jam_mean_is_lower_bound,t_jam_censored\n";
  for (const PhasePoint& p : points) {
    out << number(p.sigma, 17) << ',' << number(p.mu, 17) << ',' << number(p.phi, 17) << ',' << p.runs << ','
        << p.undecided;
    for (std::size_t i = 0; i < 4; ++i)
      out << ',' << number(p.probability[i]) << ',' << number(p.interval[i].lo) << ',' << number(p.interval[i].hi);
    out << ',' << (p.t_jam.median ? number(*p.t_jam.median) : "") << ',' << number(p.t_jam.restricted_mean) << ','
        << (p.t_jam.mean_is_lower_bound ? "true" : "false") << ',' << p.t_jam.censored << '\n';
  }
  return out.str();
}

std::string PhaseDiagram::lines_csv() const {
  std::ostringstream out;
  // The first eleven columns are those of the MLE/bracket era; the intervals follow.
  out << "sigma,mu,phi_j1,err_j1,phi_j2,err_j2,phi_j3,err_j3,estimator_j1,estimator_j2,estimator_j3";
  for (const char* k : {"j1", "j2", "j3"})
    out << ",lo68_" << k << ",hi68_" << k << ",lo95_" << k << ",hi95_" << k;
  out << ",phi_j1_tjam,err_j1_tjam,nu_tjam,err_nu_tjam,tjam_note\n";
  for (const PhaseLine& l : lines) {
    out << number(l.sigma, 17) << ',' << number(l.mu, 17);
    for (const Boundary* b : {&l.j1, &l.j2, &l.j3})
      out << ',' << (b->found ? number(b->phi) : "") << ',' << (b->found ? number(b->error) : "");
    for (const Boundary* b : {&l.j1, &l.j2, &l.j3}) out << ',' << b->estimator;
    for (const Boundary* b : {&l.j1, &l.j2, &l.j3})
      for (const double v : {b->lo68, b->hi68, b->lo95, b->hi95}) out << ',' << (b->found ? number(v) : "");
    const JamTimeFit& t = l.jam_time;
    out << ',' << (t.ok ? number(t.phi_j1) : "") << ',' << (t.ok ? number(t.se_phi_j1) : "") << ','
        << (t.ok ? number(t.nu) : "") << ',' << (t.ok ? number(t.se_nu) : "") << ",\""
        << (t.ok ? "censored exponential likelihood" : "not determined: " + t.failure) << "\"\n";
  }
  return out.str();
}

std::string PhaseDiagram::points_markdown() const {
  std::ostringstream out;
  out << "| σ | μ | φ | runs | Flow | Flow & Jam | Slip & Jam | Jam | undecided | median t_jam (KM) |\n"
      << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const PhasePoint& p : points) {
    out << "| " << number(p.sigma) << " | " << number(p.mu) << " | " << number(p.phi) << " | " << p.runs;
    for (std::size_t i = 0; i < 4; ++i) {
      out << " | " << number(p.probability[i], 2) << " [" << number(p.interval[i].lo, 2) << ", "
          << number(p.interval[i].hi, 2) << "]";
    }
    out << " | " << p.undecided << " | "
        << (p.t_jam.median ? number(*p.t_jam.median, 4) : "> " + number(p.t_jam.horizon, 4)) << " |\n";
  }
  return out.str();
}

std::string PhaseDiagram::lines_markdown() const {
  std::ostringstream out;
  out << "| σ | μ | φ_j1 | φ_j2 | φ_j3 |\n|---|---|---|---|---|\n";
  for (const PhaseLine& l : lines) {
    out << "| " << number(l.sigma) << " | " << number(l.mu) << " | " << boundary_cell(l.j1) << " | "
        << boundary_cell(l.j2) << " | " << boundary_cell(l.j3) << " |\n";
  }
  out << "\nφ_j1 from the divergence of ⟨t_jam⟩ (censored law fit, `jamana fit --law jam_time_censored`):\n\n";
  for (const PhaseLine& l : lines) {
    const JamTimeFit& t = l.jam_time;
    out << "- σ = " << number(l.sigma) << ", μ = " << number(l.mu) << ": "
        << (t.ok ? "φ_j1 = " + number(t.phi_j1, 5) + " ± " + number(t.se_phi_j1, 2) + ", ν = " + number(t.nu, 3) +
                       " ± " + number(t.se_nu, 2)
                 : "not determined: " + t.failure)
        << "\n";
  }
  return out.str();
}

}  // namespace jammap::analysis
