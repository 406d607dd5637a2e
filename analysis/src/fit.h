// Weighted nonlinear least squares (GSL gsl_multifit_nlinear) for the two laws
// the paper fits: the residual strain of a stress cycle, ε_r = a (φ_j3 − φ)^b
// (zero above φ_j3), and the divergence of the mean jamming time,
// ⟨t_jam⟩ = A (φ − φ_j1)^(−ν). A fit that the data cannot determine is reported
// as a failure with its reason, never as numbers.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace jammap::analysis {

enum class FitLaw { ResidualStrain, JamTime };

std::optional<FitLaw> fit_law_from_name(const std::string& name);  // "residual_strain", "jam_time"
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
  int iterations = 0;
  double rcond = 0;  // reciprocal condition number of the Jacobian
  nlohmann::json to_json() const;
};

FitResult fit_law(FitLaw law, const std::vector<FitPoint>& points);

}  // namespace jammap::analysis
