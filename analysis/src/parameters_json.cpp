#include "parameters_json.h"

namespace jammap::analysis {

nlohmann::json parameters_json(const RunParameters& p) {
  // A cycle's stress is protocol.sigma_max and its ramp; the stored protocol.sigma is an
  // unused default there, so it is not reported as the run's stress.
  return {{"sigma", p.protocol == "cycle" ? nlohmann::json(nullptr) : nlohmann::json(p.sigma)},
          {"mu", p.mu},
          {"phi", p.phi},
          {"phi_achieved", p.phi_achieved ? nlohmann::json(*p.phi_achieved) : nlohmann::json(nullptr)},
          {"seed", p.seed},
          {"gap", p.box[2]},
          {"protocol", p.protocol}};
}

}  // namespace jammap::analysis
