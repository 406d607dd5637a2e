// jamana classify RUN.h5 [--block-time τ] [--arrest-displacement D] ... [-o FILE] [--human]
#include <cmath>
#include <sstream>

#include "classify.h"
#include "classify_run.h"
#include "command_line.h"
#include "commands.h"
#include "input_error.h"
#include "parameters_json.h"

namespace jammap::analysis {
namespace {

// The plate displacement along the mean applied stress: the direction in which
// flow is driven. Without any applied stress, x.
std::vector<double> driven_displacement(const PlateSeries& s) {
  double sx = 0, sy = 0;
  for (const auto& stress : s.applied_stress) {
    sx += stress[0];
    sy += stress[1];
  }
  const double norm = std::hypot(sx, sy);
  const double ex = norm > 0 ? sx / norm : 1.0, ey = norm > 0 ? sy / norm : 0.0;
  std::vector<double> along(s.displacement.size());
  for (std::size_t i = 0; i < along.size(); ++i) along[i] = ex * s.displacement[i][0] + ey * s.displacement[i][1];
  return along;
}

}  // namespace

std::map<std::string, double> classify_option_defaults() {
  const ClassifyThresholds defaults;
  std::map<std::string, double> out;
  for (const auto& f : kClassifyThresholdFields) out[std::string(f.flag)] = defaults.*f.member;
  return out;
}

ClassifyThresholds classify_thresholds(const CommandLine& cli) {
  ClassifyThresholds th;
  for (const auto& f : kClassifyThresholdFields) {
    const double value = cli.number(std::string(f.flag));
    if (f.minimum_allowed ? !(value >= f.minimum) : !(value > f.minimum)) {
      std::ostringstream why;
      why << "--" << f.flag << ": expected " << (f.minimum_allowed ? ">= " : "> ") << f.minimum << ", got " << value;
      throw UsageError(why.str());
    }
    th.*f.member = value;
  }
  return th;
}

std::string classify_thresholds_help() {
  const ClassifyThresholds defaults;
  std::ostringstream out;
  out << "classify thresholds (also taken by phase and early-stop; docs/analysis.md):\n";
  for (const auto& f : kClassifyThresholdFields) {
    out << "  --" << f.flag << " X   default " << defaults.*f.member << ", " << (f.minimum_allowed ? ">= " : "> ")
        << f.minimum << ", unit " << f.unit << "\n";
  }
  return out.str();
}

Classification classify_run_file(const std::string& path, const ClassifyThresholds& th, RunParameters& parameters) {
  const RunFileReader in(path);
  parameters = in.parameters();
  PlateSeries s = in.plate_series();
  if (th.until > 0) {
    std::size_t n = 0;
    while (n < s.time.size() && s.time[n] <= th.until) ++n;
    if (n < 2) throw InputError(path + ": --until " + std::to_string(th.until) + " leaves fewer than two series rows");
    s.time.resize(n);
    s.displacement.resize(n);
    s.applied_stress.resize(n);
  }
  return classify_regime(s.time, driven_displacement(s), parameters.box[2], th);
}

int classify_command(const std::vector<std::string>& args) {
  const CommandLine cli(args, classify_option_defaults());
  if (cli.positional().size() != 1) {
    throw UsageError("classify: expected one run file, got " + std::to_string(cli.positional().size()));
  }
  const ClassifyThresholds th = classify_thresholds(cli);
  const std::string& path = cli.positional()[0];
  RunParameters p;
  const Classification c = classify_run_file(path, th, p);

  nlohmann::json out = c.to_json();
  out["file"] = path;
  out["parameters"] = parameters_json(p);
  out["thresholds"] = th.to_json();
  std::ostringstream human;
  human << path << ": " << regime_name(c.regime) << (c.censored ? " (censored)" : "") << "  [sigma=" << p.sigma
        << " mu=" << p.mu << " phi=" << p.phi << " seed=" << p.seed << "]\n  " << c.reason << "\n";
  emit(cli, out, human.str());
  return 0;
}

}  // namespace jammap::analysis
