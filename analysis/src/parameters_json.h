// The run parameters as every analysis output reports them ("parameters" in the JSON).
#pragma once

#include <nlohmann/json.hpp>

#include "run_file_reader.h"

namespace jammap::analysis {

nlohmann::json parameters_json(const RunParameters& p);

}  // namespace jammap::analysis
