// jamana repro A.h5 B.h5 [--exclude GROUP] [-o FILE] [--human]
// Exit 0: same physics content; 1: they differ; 2: bad input.
#include <sstream>

#include "command_line.h"
#include "commands.h"
#include "repro.h"

namespace jammap::analysis {

int repro_command(const std::vector<std::string>& args) {
  const CommandLine cli(args, {}, {{"exclude", "/jammap/timing"}});
  if (cli.positional().size() != 2) {
    throw UsageError("repro: expected two run files A.h5 B.h5, got " + std::to_string(cli.positional().size()) +
                     " arguments");
  }
  const std::string& a = cli.positional()[0];
  const std::string& b = cli.positional()[1];
  const ReproResult result = compare_physics_content(a, b, {cli.text("exclude")});
  nlohmann::json out = to_json(result);
  out["files"] = {a, b};
  out["excluded"] = {cli.text("exclude")};
  std::ostringstream human;
  if (result.identical()) {
    human << "identical: " << a << " and " << b << " hold the same content (excluding " << cli.text("exclude") << ")\n";
  } else {
    const auto& d = *result.first_difference;
    human << "differ at " << d.path << (d.attribute.empty() ? "" : " attribute " + d.attribute) << " (" << d.kind
          << ")";
    if (!d.index.empty()) human << " index " << nlohmann::json(d.index).dump();
    human << ": " << d.a.dump() << " vs " << d.b.dump() << "\n";
  }
  emit(cli, out, human.str());
  return result.identical() ? 0 : 1;
}

}  // namespace jammap::analysis
