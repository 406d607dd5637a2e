// Binary collisions: the contact level of the accuracy study (docs/accuracy.md). A
// collision scene holds P independent pairs (grains 2p and 2p+1) that approach head on
// or obliquely and separate again before the end of the run; their first touch falls
// at different phases of the time step, so the spread over pairs is the step's
// scatter and the mean its bias.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "state_record.h"

namespace jammap::analysis {

struct CollisionResult {
  std::size_t pairs = 0;
  std::vector<double> restitution;   // per pair: -(relative normal velocity after) / (before)
  std::vector<double> energy_ratio;  // per pair: kinetic energy after / before (translation + rotation)
  double restitution_mean = 0, restitution_min = 0, restitution_max = 0;
  double energy_ratio_mean = 0, energy_ratio_min = 0, energy_ratio_max = 0;
  nlohmann::json to_json() const;
};

// `before`, `after`: first and last snapshot of the run. The normal of each pair is
// the line between its centres in `before`. Throws InputError (no file name) if the
// grain count is odd, a pair does not approach, or contacts are still open at the end.
CollisionResult analyse_collisions(const StateRecord& before, const StateRecord& after, std::size_t open_contacts,
                                   double inertia);

}  // namespace jammap::analysis
