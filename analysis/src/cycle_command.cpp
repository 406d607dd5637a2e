// jamana cycle RUN.h5 [--settle-time 10] [--settle-fraction 0.05] [--points 400] [-o FILE] [--human]
#include <cmath>
#include <sstream>

#include "command_line.h"
#include "commands.h"
#include "cycle.h"
#include "input_error.h"
#include "parameters_json.h"
#include "run_file.h"

namespace jammap::analysis {

int cycle_command(const std::vector<std::string>& args) {
  const CycleOptions defaults;
  const CommandLine cli(args, {{"settle-time", defaults.settle_time},
                               {"settle-fraction", defaults.settle_fraction},
                               {"points", static_cast<double>(defaults.points)}});
  if (cli.positional().size() != 1) {
    throw UsageError("cycle: expected one run file, got " + std::to_string(cli.positional().size()));
  }
  CycleOptions options;
  options.settle_time = cli.number("settle-time");
  options.settle_fraction = cli.number("settle-fraction");
  const double points = cli.number("points");
  if (!(options.settle_time > 0)) throw UsageError("--settle-time: expected > 0");
  if (!(options.settle_fraction > 0)) throw UsageError("--settle-fraction: expected > 0");
  if (!(points >= 2) || points != std::floor(points) || points > 1e7) {
    throw UsageError("--points: expected an integer in [2, 1e7]");
  }
  options.points = static_cast<std::size_t>(points);

  const std::string& path = cli.positional()[0];
  const RunFileReader in(path);
  const RunParameters parameters = in.parameters();
  if (parameters.protocol != "cycle") {
    throw InputError(path + ": protocol.type is \"" + parameters.protocol +
                     "\", expected \"cycle\" (jamana cycle needs a stress-cycle run)");
  }
  const nlohmann::json scene = in.effective_scene();
  CycleProtocol p;
  for (const auto& [key, value] : {std::pair{"sigma_max", &p.sigma_max}, std::pair{"rate", &p.rate}}) {
    try {
      *value = scene.at("protocol").at(key).get<double>();
    } catch (const nlohmann::json::exception&) {
      throw InputError(path + ": /parameters scene has no usable protocol." + key + " (expected a jamsim run file)");
    }
    if (!(*value > 0)) throw InputError(path + ": protocol." + key + " must be > 0 for \"cycle\"");
  }
  const PlateSeries s = in.plate_series();
  CycleResult r;
  try {
    r = analyse_cycle(s.time, s.displacement, s.applied_stress, p, parameters.box[2], options);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  nlohmann::json out = r.to_json();
  out["file"] = path;
  out["parameters"] = parameters_json(parameters);
  out["options"] = options.to_json();
  std::ostringstream human;
  human << path << ": sigma_m=" << p.sigma_max << " rate=" << p.rate << "  peak strain=" << r.peak_strain
        << "  residual strain=" << r.residual_strain << " +- " << r.residual_strain_spread
        << (r.settled ? "" : "  NOT SETTLED: " + r.settle_reason) << "  loop area=" << r.loop_area << "\n";
  emit(cli, out, human.str());
  return 0;
}

}  // namespace jammap::analysis
