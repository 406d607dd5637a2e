#include "command_line.h"
#include "commands.h"
namespace jammap::analysis {
int classify_command(const std::vector<std::string>&) { throw UsageError("not yet"); }
int contacts_command(const std::vector<std::string>&) { throw UsageError("not yet"); }
int fit_command(const std::vector<std::string>&) { throw UsageError("not yet"); }
int phase_command(const std::vector<std::string>&) { throw UsageError("not yet"); }
}
