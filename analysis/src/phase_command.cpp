// jamana phase RUNS... | --list FILE | --outcomes CSV [--z 1.96] [--tables PREFIX]
//   [--w-min 1e-4] [--w-max 0] [classify thresholds]
// Inputs are run files (classified here), JSON outputs of `jamana classify`, or an
// outcomes CSV (synthetic data; run_inputs.h).
#include <fstream>
#include <sstream>

#include "classify_run.h"
#include "command_line.h"
#include "commands.h"
#include "hdf5_handle.h"
#include "phase.h"
#include "run_inputs.h"

namespace jammap::analysis {
namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

int phase_command(const std::vector<std::string>& args) {
  auto options = classify_option_defaults();
  options["z"] = 1.96;
  options["w-min"] = 1e-4;
  options["w-max"] = 0;
  const CommandLine cli(args, options, {{"list", ""}, {"tables", ""}, {"outcomes", ""}});
  std::vector<std::string> files = cli.positional();
  if (!cli.text("list").empty()) {
    const auto listed = read_list(cli.text("list"));
    files.insert(files.end(), listed.begin(), listed.end());
  }
  if (files.empty() && cli.text("outcomes").empty())
    throw UsageError("phase: no runs given (expected run files, --list FILE or --outcomes CSV)");
  const ClassifyThresholds th = classify_thresholds(cli);
  const double z = cli.number("z");
  if (!(z > 0)) throw UsageError("--z: expected > 0");
  const double w_min = cli.number("w-min"), w_max = cli.number("w-max");
  if (!(w_min > 0)) throw UsageError("--w-min: expected > 0");
  if (w_max != 0 && !(w_max > w_min)) throw UsageError("--w-max: expected 0 (a quarter of the range) or > --w-min");
  std::vector<RunOutcome> runs;
  if (!cli.text("outcomes").empty()) runs = read_outcomes_csv(cli.text("outcomes"));
  for (const std::string& file : files) {
    if (ends_with(file, ".json")) {
      runs.push_back(from_classification_json(file));
      continue;
    }
    RunParameters p;
    const Classification c = classify_run_file(file, th, p);
    runs.push_back({p.sigma, p.mu, p.phi, p.seed, c.regime, c.jammed, c.t_jam, c.observed_until, file});
  }
  const PhaseDiagram diagram = build_phase_diagram(runs, z, w_min, w_max);
  nlohmann::json out = diagram.to_json();
  out["runs"] = runs.size();
  out["thresholds"] = th.to_json();
  const std::string& prefix = cli.text("tables");
  if (!prefix.empty()) {
    write_file_atomically(prefix + "_points.csv", diagram.points_csv());
    write_file_atomically(prefix + "_lines.csv", diagram.lines_csv());
    write_file_atomically(prefix + "_points.md", diagram.points_markdown());
    write_file_atomically(prefix + "_lines.md", diagram.lines_markdown());
    out["tables"] = {prefix + "_points.csv", prefix + "_lines.csv", prefix + "_points.md", prefix + "_lines.md"};
  }
  emit(cli, out, diagram.points_markdown() + "\n" + diagram.lines_markdown());
  return 0;
}

}  // namespace jammap::analysis
