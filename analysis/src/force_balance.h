// How static a snapshot is: the net contact force on each grain, relative to the mean
// normal contact force. A state at rest under its load has zero net force on every
// grain; what remains is ringing and slow motion (the static level of docs/accuracy.md).
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "state_record.h"

namespace jammap::analysis {

struct ForceBalance {
  std::size_t grains = 0;  // grains with at least two contacts (the others carry no load)
  double mean_relative = 0, max_relative = 0;  // |sum of contact forces| / <|F_n|>
  nlohmann::json to_json() const;
};

// Grain ids are 0..n_grains-1; plate particles follow (contacts with them act on the grain).
ForceBalance force_balance(std::size_t n_grains, const std::vector<ContactRecord>& contacts);

}  // namespace jammap::analysis
