#include "censored_fit.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_min.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

namespace jammap::analysis {
namespace {

constexpr double kNuMin = 1e-3, kNuMax = 30;

struct Problem {
  const std::vector<JamTimeRun>* runs;
  double events = 0;
  double phi_event_min = 0;
};

// Full log-likelihood in (a = log A, φ_j1, ν): Σ_events (−a + ν log d) − Σ t e^(−a) d^ν,
// d = φ − φ_j1; runs with d ≤ 0 are censored ones below the line (they contribute 0).
double log_likelihood(const Problem& p, double a, double phi_j1, double nu) {
  double ll = 0;
  for (const JamTimeRun& r : *p.runs) {
    const double d = r.phi - phi_j1;
    if (d <= 0) {
      if (r.jammed) return -std::numeric_limits<double>::infinity();
      continue;
    }
    const double log_rate = -a + nu * std::log(d);
    if (r.jammed) ll += log_rate;
    ll -= r.time * std::exp(log_rate);
  }
  return ll;
}

// For fixed (φ_j1, ν) the best a is closed-form: e^(−a) = E / Σ t d^ν.
double best_a(const Problem& p, double phi_j1, double nu) {
  double s = 0;
  for (const JamTimeRun& r : *p.runs) {
    const double d = r.phi - phi_j1;
    if (d > 0) s += r.time * std::pow(d, nu);
  }
  return std::log(s / p.events);
}

// The runs above a fixed φ_j1 as (log d, t, event): the inner maximisation over ν
// evaluates only these, without recomputing logarithms.
struct Bound {
  std::vector<double> log_d, t;
  double event_log_d_sum = 0, events = 0;
  bool impossible = false;  // an event at or below φ_j1

  Bound(const Problem& p, double phi_j1) : events(p.events) {
    for (const JamTimeRun& r : *p.runs) {
      const double d = r.phi - phi_j1;
      if (d <= 0) {
        impossible = impossible || r.jammed;
        continue;
      }
      log_d.push_back(std::log(d));
      t.push_back(r.time);
      if (r.jammed) event_log_d_sum += log_d.back();
    }
  }

  // max over a of log L at ν: with e^(−a) = E / Σ t d^ν, log L = E log(E / S) + ν Σ log d − E.
  double profile(double nu) const {
    if (impossible) return -std::numeric_limits<double>::infinity();
    double sum = 0;
    for (std::size_t i = 0; i < t.size(); ++i) sum += t[i] * std::exp(nu * log_d[i]);
    return events * std::log(events / sum) + nu * event_log_d_sum - events;
  }
};

double minus_profile_nu(double log_nu, void* params) { return -static_cast<const Bound*>(params)->profile(std::exp(log_nu)); }

// Brent's method (GSL) on a bracket [lo, hi] around the best of a coarse scan.
double brent(double (*f)(double, void*), void* params, double lo, double best, double hi) {
  gsl_min_fminimizer* m = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
  gsl_function fn{f, params};
  double x = best;
  if (f(best, params) < f(lo, params) && f(best, params) < f(hi, params) &&
      gsl_min_fminimizer_set(m, &fn, best, lo, hi) == GSL_SUCCESS) {
    for (int i = 0; i < 200; ++i) {
      if (gsl_min_fminimizer_iterate(m) != GSL_SUCCESS) break;
      x = gsl_min_fminimizer_x_minimum(m);
      if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(m), gsl_min_fminimizer_x_upper(m), 1e-12, 1e-10) ==
          GSL_SUCCESS)
        break;
    }
  }
  gsl_min_fminimizer_free(m);
  return x;
}

// max over ν for fixed φ_j1: a scan in log ν, then Brent.
double best_log_nu(const Problem& p, double phi_j1) {
  Bound b(p, phi_j1);
  constexpr int kScan = 24;  // the profile is concave in ν: the scan only brackets it
  const double lo = std::log(kNuMin), hi = std::log(kNuMax);
  int best = 0;
  double best_f = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kScan; ++i) {
    const double f = minus_profile_nu(lo + (hi - lo) * i / kScan, &b);
    if (f < best_f) best_f = f, best = i;
  }
  if (best == 0 || best == kScan) return lo + (hi - lo) * best / kScan;
  return brent(minus_profile_nu, &b, lo + (hi - lo) * (best - 1) / kScan, lo + (hi - lo) * best / kScan,
               lo + (hi - lo) * (best + 1) / kScan);
}

// φ_j1 = φ_event_min − δ, δ = e^s: the profile over s.
struct Outer {
  const Problem* p;
};

double minus_profile_s(double s, void* params) {
  const auto* o = static_cast<const Outer*>(params);
  const double phi_j1 = o->p->phi_event_min - std::exp(s);
  return -Bound(*o->p, phi_j1).profile(std::exp(best_log_nu(*o->p, phi_j1)));
}

std::string join_phis(const std::set<double>& s) {
  std::ostringstream out;
  out.precision(6);
  bool first = true;
  for (const double x : s) out << (first ? "" : ", ") << x, first = false;
  return out.str();
}

}  // namespace

nlohmann::json JamTimeFit::to_json() const {
  nlohmann::json out{{"ok", ok},
                     {"model", "t_jam ~ Exponential(mean A (phi - phi_j1)^-nu) per run, right-censored at observed_until"},
                     {"runs", runs},
                     {"events", events},
                     {"censored", censored},
                     {"phis_with_event", event_phis}};
  if (!ok) {
    out["failure"] = failure;
    return out;
  }
  out["parameters"] = {{"A", {{"value", A}, {"error", se_A}}},
                       {"phi_j1", {{"value", phi_j1}, {"error", se_phi_j1}}},
                       {"nu", {{"value", nu}, {"error", se_nu}}}};
  out["log_likelihood"] = log_likelihood;
  out["errors_are"] = "from the inverse observed information (numerical Hessian of the log-likelihood)";
  return out;
}

JamTimeFit fit_jam_time_censored(const std::vector<JamTimeRun>& runs) {
  gsl_set_error_handler_off();
  JamTimeFit fit;
  fit.runs = runs.size();
  std::set<double> event_phis, all_phis;
  for (const JamTimeRun& r : runs) {
    if (!(r.time > 0) || !std::isfinite(r.time) || !std::isfinite(r.phi)) {
      fit.failure = "every run needs a finite time > 0 (t_jam or observed_until)";
      return fit;
    }
    (r.jammed ? fit.events : fit.censored) += 1;
    if (r.jammed) event_phis.insert(r.phi);
    all_phis.insert(r.phi);
  }
  fit.event_phis = event_phis.size();
  // Three parameters need events at three φ at least: two fix a power of the distance,
  // the third where the distance is measured from.
  if (event_phis.size() < 3) {
    fit.failure = "fewer than 3 phi above phi_j1 with an event (a jammed run): have " +
                  std::to_string(event_phis.size()) + (event_phis.empty() ? "" : " (phi = " + join_phis(event_phis) + ")");
    return fit;
  }
  Problem p{&runs, static_cast<double>(fit.events), *event_phis.begin()};
  const double span = std::max(*event_phis.rbegin() - *event_phis.begin(), 1e-4);
  // δ = φ_event_min − φ_j1 from 1e-6 of the span to 3 spans (and at least 0.03 in φ).
  const double s_lo = std::log(1e-6 * span), s_hi = std::log(std::max(3 * span, 0.03));
  Outer o{&p};
  constexpr int kScan = 48;  // over 7.5 decades of δ: Brent refines within one step
  int best = 0;
  double best_f = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kScan; ++i) {
    const double f = minus_profile_s(s_lo + (s_hi - s_lo) * i / kScan, &o);
    if (f < best_f) best_f = f, best = i;
  }
  if (best == kScan) {
    fit.failure = "no divergence in the data: <t_jam> does not grow towards the lowest event phi (" +
                  join_phis({*event_phis.begin()}) +
                  "); needs runs just below it that stay unjammed for longer than the times above it";
    return fit;
  }
  auto at = [&](int i) { return s_lo + (s_hi - s_lo) * i / kScan; };
  const double s = best == 0 ? at(0) : brent(minus_profile_s, &o, at(best - 1), at(best), at(best + 1));
  if (s <= at(1)) {
    // The likelihood keeps rising as φ_j1 approaches the lowest event φ from below (within
    // 1e-6 of the events' span of it): an edge of the parameter space, where the observed
    // information is no standard error.
    fit.failure = "phi_j1 runs to the lowest phi with an event (" + join_phis({*event_phis.begin()}) +
                  "): the data do not place the divergence below it; runs just below it, observed longer "
                  "than the times above it, are needed";
    return fit;
  }
  fit.phi_j1 = p.phi_event_min - std::exp(s);
  fit.nu = std::exp(best_log_nu(p, fit.phi_j1));
  // A run that did not jam contributes −t (φ − φ_j1)^ν / A above φ_j1 and nothing below
  // it: with ν < 1 that has an infinite slope at its φ, a cusp. An optimum on that cusp is
  // a bracket (between that φ and the lowest event), not a smooth maximum, and the
  // observed information there is no standard error. (With ν > 1 the likelihood is
  // differentiable through it, and the errors hold: CensoredJamTime tests.)
  for (const JamTimeRun& r : runs) {
    if (fit.nu < 1 && !r.jammed && std::abs(r.phi - fit.phi_j1) <= 1e-6 * span) {
      fit.failure = "phi_j1 sits at the phi of a run that did not jam (" + join_phis({r.phi}) +
                    "), just below the lowest phi with an event (" + join_phis({*event_phis.begin()}) +
                    "): the runs bracket phi_j1 between the two but give no standard error; runs between "
                    "them, or longer runs at " + join_phis({r.phi}) + ", are needed";
      return fit;
    }
  }
  const double a = best_a(p, fit.phi_j1, fit.nu);
  fit.A = std::exp(a);
  fit.log_likelihood = log_likelihood(p, a, fit.phi_j1, fit.nu);
  if (fit.nu <= 1.01 * kNuMin || fit.nu >= 0.99 * kNuMax) {
    fit.failure = "the exponent nu runs to the edge of (0.001, 30): the events' phi (" + join_phis(event_phis) +
                  ") do not fix a power law; more phi with events are needed";
    return fit;
  }
  // Observed information: the numerical Hessian of −log L in (a, φ_j1, ν).
  const double x[3] = {a, fit.phi_j1, fit.nu};
  const double h[3] = {1e-4, std::min(1e-3 * std::exp(s), 1e-5), 1e-4 * fit.nu};
  auto f = [&](const double* y) { return -log_likelihood(p, y[0], y[1], y[2]); };
  gsl_matrix* H = gsl_matrix_alloc(3, 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double y[3];
      auto eval = [&](double di, double dj) {
        std::copy(x, x + 3, y);
        y[i] += di, y[j] += dj;
        return f(y);
      };
      const double v = (eval(h[i], h[j]) - eval(h[i], -h[j]) - eval(-h[i], h[j]) + eval(-h[i], -h[j])) / (4 * h[i] * h[j]);
      gsl_matrix_set(H, i, j, v);
    }
  const int status = gsl_linalg_cholesky_decomp1(H);
  bool determined = status == GSL_SUCCESS;
  if (determined) {
    gsl_linalg_cholesky_invert(H);
    const double va = gsl_matrix_get(H, 0, 0), vp = gsl_matrix_get(H, 1, 1), vn = gsl_matrix_get(H, 2, 2);
    determined = va > 0 && vp > 0 && vn > 0 && std::isfinite(va + vp + vn);
    fit.se_A = fit.A * std::sqrt(va);
    fit.se_phi_j1 = std::sqrt(vp);
    fit.se_nu = std::sqrt(vn);
  }
  gsl_matrix_free(H);
  if (!determined) {
    fit.failure = "the runs do not determine phi_j1, A and nu together (the log-likelihood is flat in a direction): "
                  "more phi with events, or censored runs observed longer near phi_j1, are needed";
    return fit;
  }
  const double phi_span = *all_phis.rbegin() - *all_phis.begin();
  if (fit.se_phi_j1 > phi_span) {
    fit.failure = "phi_j1 is undetermined: its error " + std::to_string(fit.se_phi_j1) +
                  " exceeds the span of the runs' phi; runs between the last censored and the first jammed phi, "
                  "observed longer, are needed";
    return fit;
  }
  fit.ok = true;
  return fit;
}

}  // namespace jammap::analysis
