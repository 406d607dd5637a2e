// One entry point per jamana subcommand. Each returns the process exit code and
// throws InputError or UsageError for bad input (main turns those into exit 2).
#pragma once

#include <string>
#include <vector>

namespace jammap::analysis {

int repro_command(const std::vector<std::string>& args);
int classify_command(const std::vector<std::string>& args);
int contacts_command(const std::vector<std::string>& args);
int fit_command(const std::vector<std::string>& args);
int phase_command(const std::vector<std::string>& args);
int propose_command(const std::vector<std::string>& args);
int response_command(const std::vector<std::string>& args);
int cycle_command(const std::vector<std::string>& args);
int early_stop_command(const std::vector<std::string>& args);
int collision_command(const std::vector<std::string>& args);
int hessian_command(const std::vector<std::string>& args);

}  // namespace jammap::analysis
