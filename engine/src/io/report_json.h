// The engine's plain reports as the JSON the run file stores: the preparation summary
// (/jammap attribute summary, physics content) and the stage profile
// (/jammap/timing, wall clock).
#pragma once

#include <nlohmann/json.hpp>

#include "prepare.h"
#include "stage_profile.h"

namespace jammap {

nlohmann::json preparation_summary_json(const PreparationSummary& summary);
nlohmann::json stage_profile_json(const StageProfile& profile);

}  // namespace jammap
