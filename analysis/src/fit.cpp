#include "fit.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace jammap::analysis {
namespace {

constexpr int kParameters = 3;
// Below this reciprocal condition number the Jacobian does not determine all
// three parameters (a direction in parameter space leaves χ² unchanged).
constexpr double kMinRcond = 1e-10;
// The law must beat "no signal at all" (value 0 everywhere) by this much in χ²:
// about a 5σ improvement, so that noise around zero is not fitted as a law.
constexpr double kMinSignalChi2 = 25;

// A point enters the log fit when it lies more than this many errors above zero: the
// others (the zeros above φ_j3, and values that noise could have made) have no logarithm
// worth fitting.
constexpr double kLogSignificance = 2;

bool residual_strain(FitLaw law) { return law != FitLaw::JamTime; }

// The distance from the critical point on the side where the law is finite.
double distance(FitLaw law, double phi, double critical) {
  return residual_strain(law) ? critical - phi : phi - critical;
}

double model(FitLaw law, const double* p, double phi) {
  const double d = distance(law, phi, p[1]);
  if (residual_strain(law)) return d > 0 ? p[0] * std::pow(d, p[2]) : 0.0;
  // ⟨t_jam⟩ is infinite at and beyond φ_j1: a huge but finite value keeps the
  // solver's trial steps there from producing NaN; such steps are rejected.
  return d > 0 ? p[0] * std::pow(d, -p[2]) : 1e300;
}

// One point's residual in units of its error. The log law works in ln a (p[0]), ln ε_r
// and the relative error; a trial φ_j3 at or below a point's φ is rejected by a huge
// residual, as ⟨t_jam⟩'s beyond φ_j1.
double residual(FitLaw law, const double* p, const FitPoint& pt) {
  if (law == FitLaw::ResidualStrainLog) {
    const double d = distance(law, pt.phi, p[1]);
    if (!(d > 0)) return 1e150;
    return (p[0] + p[2] * std::log(d) - std::log(pt.value)) / (pt.error / pt.value);
  }
  return (model(law, p, pt.phi) - pt.value) / pt.error;
}

struct Data {
  FitLaw law;
  const std::vector<FitPoint>* points;
};

int residuals(const gsl_vector* x, void* params, gsl_vector* f) {
  const auto* data = static_cast<const Data*>(params);
  const double p[kParameters] = {gsl_vector_get(x, 0), gsl_vector_get(x, 1), gsl_vector_get(x, 2)};
  for (std::size_t i = 0; i < data->points->size(); ++i) gsl_vector_set(f, i, residual(data->law, p, (*data->points)[i]));
  return GSL_SUCCESS;
}

double chi2_of(FitLaw law, const double* p, const std::vector<FitPoint>& points) {
  double chi2 = 0;
  for (const FitPoint& pt : points) {
    const double r = residual(law, p, pt);
    chi2 += r * r;
  }
  return std::isfinite(chi2) ? chi2 : std::numeric_limits<double>::infinity();
}

// Start: for trial critical points on a grid beyond the data, log y is linear in
// log distance; the trial with the smallest χ² seeds the nonlinear fit.
std::vector<double> initial_guess(FitLaw law, const std::vector<FitPoint>& points) {
  double lo = points.front().phi, hi = lo;
  for (const FitPoint& pt : points) {
    lo = std::min(lo, pt.phi);
    hi = std::max(hi, pt.phi);
  }
  const double range = std::max(hi - lo, 1e-6);
  const bool rs = residual_strain(law);
  double edge = rs ? lo : hi;  // last φ with a positive value
  for (const FitPoint& pt : points) {
    if (pt.value > 0) edge = rs ? std::max(edge, pt.phi) : std::min(edge, pt.phi);
  }
  std::vector<double> best{1, edge, 1};
  double best_chi2 = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= 200; ++k) {
    const double offset = range * std::pow(10.0, -3.0 + 3.5 * k / 200.0);
    const double critical = rs ? edge + offset : edge - offset;
    double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const FitPoint& pt : points) {
      const double d = distance(law, pt.phi, critical);
      if (pt.value <= 0 || d <= 0) continue;
      const double w = (pt.value / pt.error) * (pt.value / pt.error);  // error of log y = σ/y
      const double x = std::log(d), y = std::log(pt.value);
      sw += w, sx += w * x, sy += w * y, sxx += w * x * x, sxy += w * x * y;
    }
    const double det = sw * sxx - sx * sx;
    if (sw <= 0 || std::abs(det) < 1e-300) continue;
    const double slope = (sw * sxy - sx * sy) / det, intercept = (sy - slope * sx) / sw;
    const double exponent = rs ? slope : -slope;
    const double p[kParameters] = {law == FitLaw::ResidualStrainLog ? intercept : std::exp(intercept), critical, exponent};
    const double chi2 = chi2_of(law, p, points);
    if (chi2 < best_chi2) {
      best_chi2 = chi2;
      best = {p[0], p[1], p[2]};
    }
  }
  return best;
}

double null_chi2(const std::vector<FitPoint>& points) {
  double chi2 = 0;
  for (const FitPoint& pt : points) chi2 += (pt.value / pt.error) * (pt.value / pt.error);
  return chi2;
}

std::vector<std::string> parameter_names(FitLaw law) {
  if (residual_strain(law)) return {"a", "phi_j3", "b"};
  return {"A", "phi_j1", "nu"};
}

}  // namespace

std::optional<FitLaw> fit_law_from_name(const std::string& name) {
  if (name == "residual_strain") return FitLaw::ResidualStrain;
  if (name == "residual_strain_log") return FitLaw::ResidualStrainLog;
  if (name == "jam_time") return FitLaw::JamTime;
  return std::nullopt;
}

std::string fit_law_name(FitLaw law) {
  switch (law) {
    case FitLaw::ResidualStrain: return "residual_strain";
    case FitLaw::ResidualStrainLog: return "residual_strain_log";
    case FitLaw::JamTime: break;
  }
  return "jam_time";
}

nlohmann::json FitResult::to_json() const {
  nlohmann::json out{{"ok", ok}};
  if (!ok) {
    out["failure"] = failure;
    return out;
  }
  nlohmann::json parameters = nlohmann::json::object();
  for (std::size_t i = 0; i < names.size(); ++i) parameters[names[i]] = {{"value", values[i]}, {"error", errors[i]}};
  out["parameters"] = parameters;
  out["chi2"] = chi2;
  out["dof"] = dof;
  out["points_used"] = points_used;
  out["chi2_per_dof"] = dof > 0 ? chi2 / dof : 0.0;
  out["iterations"] = iterations;
  out["rcond"] = rcond;
  return out;
}

FitResult fit_law(FitLaw law, const std::vector<FitPoint>& all) {
  FitResult result;
  result.names = parameter_names(law);
  // The log law fits only the points clearly above zero; the others have no logarithm.
  std::vector<FitPoint> significant;
  if (law == FitLaw::ResidualStrainLog)
    for (const FitPoint& pt : all)
      if (pt.value > kLogSignificance * pt.error) significant.push_back(pt);
  const std::vector<FitPoint>& points = law == FitLaw::ResidualStrainLog ? significant : all;
  result.points_used = static_cast<int>(points.size());
  if (law == FitLaw::ResidualStrainLog && points.size() <= kParameters) {
    result.failure = "need more points than the 3 parameters more than " + std::to_string(static_cast<int>(kLogSignificance)) +
                     " errors above zero for the log fit, got " + std::to_string(points.size()) + " of " +
                     std::to_string(all.size());
    return result;
  }
  const auto n = points.size();
  if (n <= kParameters) {
    result.failure = "need more points than the 3 parameters, got " + std::to_string(n);
    return result;
  }
  for (const FitPoint& pt : points) {
    if (!(pt.error > 0) || !std::isfinite(pt.value) || !std::isfinite(pt.phi)) {
      result.failure = "every point needs a finite value and an error > 0";
      return result;
    }
  }
  std::size_t positive = 0;
  for (const FitPoint& pt : points) positive += pt.value > 0 ? 1 : 0;
  if (positive < kParameters) {
    // Say which data are missing, in the law's own terms.
    result.failure = std::string(residual_strain(law)
                                     ? "fewer than 3 phi below phi_j3 with a positive residual strain"
                                     : "fewer than 3 phi above phi_j1 with a finite <t_jam>") +
                     ": have " + std::to_string(positive) + " of " + std::to_string(n) +
                     " points (a power law and its end point need 3)";
    return result;
  }
  const std::vector<double> start = initial_guess(law, points);

  Data data{law, &points};
  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = residuals;
  fdf.df = nullptr;  // forward-difference Jacobian
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = kParameters;
  fdf.params = &data;
  gsl_multifit_nlinear_parameters settings = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &settings, n, kParameters);
  gsl_vector_const_view x0 = gsl_vector_const_view_array(start.data(), kParameters);
  gsl_set_error_handler_off();  // failures are reported, not aborted on
  int info = 0;
  int status = gsl_multifit_nlinear_init(&x0.vector, &fdf, w);
  if (status == GSL_SUCCESS) status = gsl_multifit_nlinear_driver(500, 1e-10, 1e-10, 1e-12, nullptr, nullptr, &info, w);
  gsl_matrix* covariance = gsl_matrix_alloc(kParameters, kParameters);
  if (status == GSL_SUCCESS) {
    gsl_multifit_nlinear_rcond(&result.rcond, w);
    gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, covariance);
    const gsl_vector* x = gsl_multifit_nlinear_position(w);
    for (int i = 0; i < kParameters; ++i) {
      result.values.push_back(gsl_vector_get(x, i));
      result.errors.push_back(std::sqrt(gsl_matrix_get(covariance, i, i)));
    }
    double norm = 0;
    gsl_blas_ddot(gsl_multifit_nlinear_residual(w), gsl_multifit_nlinear_residual(w), &norm);
    result.chi2 = norm;
    result.iterations = static_cast<int>(gsl_multifit_nlinear_niter(w));
  }
  gsl_matrix_free(covariance);
  gsl_multifit_nlinear_free(w);
  result.dof = static_cast<int>(n) - kParameters;

  if (status != GSL_SUCCESS) {
    result.failure = std::string("the solver did not converge: ") + gsl_strerror(status);
  } else if (!(result.rcond >= kMinRcond)) {
    std::string where;
    for (const FitPoint& pt : points)
      if (pt.value > 0) where += (where.empty() ? "" : ", ") + std::to_string(pt.phi);
    result.failure = "the data do not determine all three parameters (Jacobian rcond " + std::to_string(result.rcond) +
                     "): the positive values at phi = " + where +
                     (residual_strain(law) ? " do not fix both the exponent and phi_j3; points closer to "
                                                      "phi_j3 (and one beyond it, at zero) are needed"
                                                    : " do not fix both nu and phi_j1; points closer to phi_j1 are "
                                                      "needed");
  } else if (std::any_of(result.errors.begin(), result.errors.end(), [](double e) { return !std::isfinite(e); }) ||
             std::any_of(result.values.begin(), result.values.end(), [](double v) { return !std::isfinite(v); })) {
    result.failure = "non-finite parameters or standard errors";
  } else if (law != FitLaw::ResidualStrainLog && null_chi2(points) - result.chi2 < kMinSignalChi2) {
    // (the log law's points are each more than two errors above zero already)
    result.failure =
        "no significant signal: the law improves chi2 over zero by less than " + std::to_string(kMinSignalChi2);
  } else if ((law != FitLaw::ResidualStrainLog && result.values[0] <= 0) || result.values[2] <= 0) {
    result.failure = "the best fit has a non-positive amplitude or exponent: no power law in these data";
  } else {
    double lo = points.front().phi, hi = lo;
    for (const FitPoint& pt : points) lo = std::min(lo, pt.phi), hi = std::max(hi, pt.phi);
    // A critical point known less well than the span of the data is not a result.
    if (result.errors[1] > hi - lo) {
      result.failure = "the critical volume fraction is undetermined (error " + std::to_string(result.errors[1]) +
                       " exceeds the span of the data)";
    } else {
      result.ok = true;
    }
    // The log law does not see the points it left out: the law must not contradict them
    // (a φ_j3 beyond the zeros would predict a slip where the runs measured none). The law
    // is taken at the low end of φ_j3's 2σ range, so that a φ_j3 just past a zero within
    // its own error is not a contradiction.
    if (result.ok && law == FitLaw::ResidualStrainLog) {
      const double p[kParameters] = {std::exp(result.values[0]), result.values[1] - kLogSignificance * result.errors[1],
                                     result.values[2]};
      for (const FitPoint& pt : all) {
        if (pt.value > kLogSignificance * pt.error) continue;  // fitted
        const double predicted = model(FitLaw::ResidualStrain, p, pt.phi);
        if (std::abs(predicted - pt.value) > kLogSignificance * pt.error) {
          result.ok = false;
          result.failure = "the log fit contradicts the points it leaves out: at phi = " + std::to_string(pt.phi) +
                           " it predicts " + std::to_string(predicted) + " where the data read " +
                           std::to_string(pt.value) + " +- " + std::to_string(pt.error);
          break;
        }
      }
    }
  }
  if (!result.ok) {
    result.values.clear();
    result.errors.clear();
  } else if (law == FitLaw::ResidualStrainLog) {
    // fitted in ln a: report a and its error (to first order)
    result.values[0] = std::exp(result.values[0]);
    result.errors[0] *= result.values[0];
  }
  return result;
}

}  // namespace jammap::analysis
