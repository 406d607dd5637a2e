// jamana phase RUNS... | --list FILE [--z 1.96] [--tables PREFIX] [classify thresholds]
// Inputs are run files (classified here) or JSON outputs of `jamana classify`.
#include <fstream>
#include <sstream>

#include "classify_run.h"
#include "command_line.h"
#include "commands.h"
#include "input_error.h"
#include "phase.h"

namespace jammap::analysis {
namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::vector<std::string> read_list(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open (expected a list of run files, one per line)");
  std::vector<std::string> files;
  for (std::string line; std::getline(in, line);) {
    line.erase(0, line.find_first_not_of(" \t\r"));
    line.erase(line.find_last_not_of(" \t\r") + 1);
    if (!line.empty() && line[0] != '#') files.push_back(line);
  }
  if (files.empty()) throw InputError(path + ": empty list (expected one run file per line)");
  return files;
}

RunOutcome from_classification_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open (expected a jamana classify JSON output)");
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    RunOutcome r;
    const auto& p = j.at("parameters");
    r.sigma = p.at("sigma").get<double>(), r.mu = p.at("mu").get<double>(), r.phi = p.at("phi").get<double>();
    r.seed = p.at("seed").get<std::uint64_t>();
    const auto regime = regime_from_name(j.at("regime").get<std::string>());
    if (!regime) throw InputError(path + ": unknown regime " + j.at("regime").dump());
    r.regime = *regime;
    r.jammed = j.at("jammed").get<bool>();
    if (!j.at("t_jam").is_null()) r.t_jam = j.at("t_jam").get<double>();
    r.observed_until = j.at("observed_until").get<double>();
    r.source = path;
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not a jamana classify output (" + std::string(e.what()) + ")");
  }
}

}  // namespace

int phase_command(const std::vector<std::string>& args) {
  auto options = classify_option_defaults();
  options["z"] = 1.96;
  const CommandLine cli(args, options, {{"list", ""}, {"tables", ""}});
  std::vector<std::string> files = cli.positional();
  if (!cli.text("list").empty()) {
    const auto listed = read_list(cli.text("list"));
    files.insert(files.end(), listed.begin(), listed.end());
  }
  if (files.empty()) throw UsageError("phase: no runs given (expected run files or --list FILE)");
  const ClassifyThresholds th = classify_thresholds(cli);
  const double z = cli.number("z");
  if (!(z > 0)) throw UsageError("--z: expected > 0");
  std::vector<RunOutcome> runs;
  for (const std::string& file : files) {
    if (ends_with(file, ".json")) {
      runs.push_back(from_classification_json(file));
      continue;
    }
    RunParameters p;
    const Classification c = classify_run_file(file, th, p);
    runs.push_back({p.sigma, p.mu, p.phi, p.seed, c.regime, c.jammed, c.t_jam, c.observed_until, file});
  }
  const PhaseDiagram diagram = build_phase_diagram(runs, z);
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
