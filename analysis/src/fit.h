// Weighted nonlinear least squares (GSL gsl_multifit_nlinear) for the two laws
// the paper fits: the residual strain of a stress cycle, ε_r = a (φ_j3 − φ)^b
// (zero above φ_j3), and the divergence of the mean jamming time,
// ⟨t_jam⟩ = A (φ − φ_j1)^(−ν). A fit that the data cannot determine is reported
// as a failure with its reason, never as numbers.
// The residual strain is fitted two ways, since the paper does not say how it fitted
// its "straight line": in ε_r itself (ResidualStrain: every point, the zeros above φ_j3
// included, weighted by 1/error²), and in log ε_r against log(φ_j3 − φ)
// (ResidualStrainLog: the points more than two errors above zero only, each weighted by
// its relative error, (value/error)²; the straight line of a log-log plot).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace jammap::analysis {

enum class FitLaw { ResidualStrain, ResidualStrainLog, JamTime };

// "residual_strain", "residual_strain_log", "jam_time"
std::optional<FitLaw> fit_law_from_name(const std::string& name);
std::string fit_law_name(FitLaw law);

struct FitPoint {
  double phi = 0, value = 0, error = 0;  // error: one standard deviation of value, > 0
};

struct FitResult {
  bool ok = false;
  std::string failure;                 // why not, when !ok
  std::vector<std::string> names;      // parameter names, e.g. a, phi_j3, b
  std::vector<double> values, errors;  // best fit and standard errors from (JᵀWJ)⁻¹
  double chi2 = 0;
  int dof = 0;
  int points_used = 0;  // the points fitted (the log law leaves out those within 2 errors of zero)
  int iterations = 0;
  double rcond = 0;  // reciprocal condition number of the Jacobian
  nlohmann::json to_json() const;
};

FitResult fit_law(FitLaw law, const std::vector<FitPoint>& points);

}  // namespace jammap::analysis
