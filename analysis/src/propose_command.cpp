// jamana propose --plan PLAN.json [--list FILE | RUNS...] [--outcomes CSV] [-o OUT.json]
// The next round of a precision-driven mapping (proposal.h): every line's estimate and
// whether it is at its target, the next runs to make, the Undecided runs to extend.
// RUNS are classify JSONs or run files (classified with the classify flags, as in phase).
#include <fstream>
#include <sstream>

#include "classify_run.h"
#include "command_line.h"
#include "commands.h"
#include "input_error.h"
#include "proposal.h"
#include "run_inputs.h"

namespace jammap::analysis {

int propose_command(const std::vector<std::string>& args) {
  const CommandLine cli(args, classify_option_defaults(), {{"plan", ""}, {"list", ""}, {"outcomes", ""}});
  const std::string& plan_path = cli.text("plan");
  if (plan_path.empty()) throw UsageError("propose: --plan FILE is required (expected a plan JSON)");
  std::ifstream in = open_text_input(plan_path, "a plan JSON");
  nlohmann::json plan_json;
  try {
    plan_json = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(plan_path + ": not JSON (" + std::string(e.what()) + ")");
  }
  const Plan plan = parse_plan(plan_json, plan_path);

  std::vector<std::string> files = cli.positional();
  if (!cli.text("list").empty()) {
    const auto listed = read_list(cli.text("list"));
    files.insert(files.end(), listed.begin(), listed.end());
  }
  // No runs at all is a valid state: the first round, which proposes the coarse start.
  std::vector<RunOutcome> runs;
  if (!cli.text("outcomes").empty()) runs = read_outcomes_csv(cli.text("outcomes"));
  const ClassifyThresholds th = classify_thresholds(cli);
  for (const std::string& file : files) {
    if (file.size() >= 5 && file.compare(file.size() - 5, 5, ".json") == 0) {
      runs.push_back(from_classification_json(file));
      continue;
    }
    RunParameters p;
    const Classification c = classify_run_file(file, th, p);
    runs.push_back({p.sigma, p.mu, p.phi, p.seed, c.regime, c.jammed, c.t_jam, c.observed_until, file});
  }
  const ProposalResult result = propose(runs, plan);
  nlohmann::json out = result.to_json();
  out["runs"] = runs.size();
  std::ostringstream human;
  for (const LineStatus& l : result.lines)
    human << "sigma " << l.sigma << " mu " << l.mu << " phi_j" << l.line << " = " << l.posterior.mean << " +- "
          << l.posterior.sd << (l.at_target ? " (at target)" : "") << "\n";
  human << result.proposals.size() << " new runs, " << result.extend.size() << " extensions; "
        << (result.done ? "done: " : "") << result.reason << "\n";
  emit(cli, out, human.str());
  return 0;
}

}  // namespace jammap::analysis
