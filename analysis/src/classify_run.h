// Classification of a run file with thresholds from the command line, shared by
// `classify` and `phase`.
#pragma once

#include <map>
#include <string>

#include "classify.h"
#include "command_line.h"
#include "parameters_json.h"

namespace jammap::analysis {

std::map<std::string, double> classify_option_defaults();
ClassifyThresholds classify_thresholds(const CommandLine& cli);  // "--flag: expected ..., got ..."
std::string classify_thresholds_help();                          // the flags, defaults and ranges
Classification classify_run_file(const std::string& path, const ClassifyThresholds& th, RunParameters& parameters);

}  // namespace jammap::analysis
