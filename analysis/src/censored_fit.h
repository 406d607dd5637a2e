// ⟨t_jam⟩(φ) = A (φ − φ_j1)^(−ν) above φ_j1, fitted to single runs with right censoring:
// each run's time to jam is exponential with that mean; a jammed run contributes its
// density at t_jam, a run that had not jammed by its end its survival to observed_until.
// Censored runs are neither dropped nor set to t_max. Below φ_j1 the mean is infinite:
// a run there never jams (the likelihood forbids an event below φ_j1).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace jammap::analysis {

struct JamTimeRun {
  double phi = 0;
  double time = 0;     // t_jam if jammed, else observed_until
  bool jammed = false;
};

struct JamTimeFit {
  bool ok = false;
  std::string failure;  // which data are missing, when !ok
  double A = 0, phi_j1 = 0, nu = 0;
  double se_A = 0, se_phi_j1 = 0, se_nu = 0;
  double log_likelihood = 0;
  std::size_t runs = 0, events = 0, censored = 0, event_phis = 0;
  nlohmann::json to_json() const;
};

JamTimeFit fit_jam_time_censored(const std::vector<JamTimeRun>& runs);

}  // namespace jammap::analysis
