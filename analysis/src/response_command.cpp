// jamana response RUN.h5 [RUN2.h5 ...] [--reference center|start] [--gap-tolerance 0.1]
//                 [--min-rows-per-turn 64] [--points-per-turn 256] [-o FILE] [--human]
// One run: its rotating-perturbation response. Several runs of the same state (σ, μ,
// φ, seed) at different δσ: each response, and the bracket on δσ_c.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "command_line.h"
#include "commands.h"
#include "input_error.h"
#include "response.h"
#include "parameters_json.h"
#include "run_file.h"

namespace jammap::analysis {
namespace {

double protocol_number(const std::string& path, const nlohmann::json& scene, const char* key) {
  try {
    return scene.at("protocol").at(key).get<double>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(path + ": /parameters scene has no usable protocol." + key + " (expected a jamsim run file)");
  }
}

struct AnalysedRun {
  std::string path;
  RunParameters parameters;
  ResponseResult result;
};

AnalysedRun analyse_file(const std::string& path, const ResponseOptions& options) {
  AnalysedRun a;
  a.path = path;
  const RunFileReader in(path);
  a.parameters = in.parameters();
  if (a.parameters.protocol != "rotate") {
    throw InputError(path + ": protocol.type is \"" + a.parameters.protocol +
                     "\", expected \"rotate\" (jamana response needs a rotating-perturbation run)");
  }
  const nlohmann::json scene = in.effective_scene();
  RotateProtocol p;
  p.sigma = a.parameters.sigma;
  p.delta_sigma = protocol_number(path, scene, "delta_sigma");
  p.t_hold = protocol_number(path, scene, "t_hold");
  p.period = protocol_number(path, scene, "period");
  p.turns = protocol_number(path, scene, "turns");
  // Run files from before the settle/ramp protocol have neither: δσ acted from t = 0.
  auto optional = [&](const char* key) {
    return scene.contains("protocol") && scene["protocol"].contains(key) ? protocol_number(path, scene, key) : 0.0;
  };
  p.t_on = optional("t_settle") + optional("t_ramp");
  // A settle until arrested (jamsim protocol.settle) moved the whole schedule after it
  // by settle_end - t_settle: the ramp, the hold and the turns.
  if (a.parameters.settle_end) {
    const double delay = *a.parameters.settle_end - optional("t_settle");
    if (!(delay >= 0) || !std::isfinite(delay))
      throw InputError(path + ": summary settle_end = " + std::to_string(*a.parameters.settle_end) +
                       " is before protocol.t_settle (expected a jamsim run file)");
    p.t_hold += delay;
    p.t_on += delay;
  }
  if (!(p.delta_sigma > 0) || !(p.period > 0) || !(p.turns > 0) || !(p.t_on >= 0) || !(p.t_hold >= p.t_on)) {
    throw InputError(path + ": protocol.delta_sigma, period, turns must be > 0 and t_hold >= t_settle + t_ramp >= 0 "
                     "for \"rotate\"");
  }
  const PlateSeries s = in.plate_series();
  try {
    a.result = analyse_response(s.time, s.displacement, p, a.parameters.box[2], options);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  return a;
}

std::string human_line(const AnalysedRun& a) {
  const ResponseResult& r = a.result;
  std::ostringstream out;
  out << a.path << ": " << (r.closed ? "closed" : "OPEN") << "  delta_sigma=" << r.protocol.delta_sigma
      << " G=" << r.modulus << " +- " << r.modulus_spread << "  max|xi|=" << r.max_abs_xi << "  gap=" << r.max_gap
      << "  lag=" << r.phase_lag << " rad  axis ratio=" << (r.semi_major > 0 ? r.semi_minor / r.semi_major : 0)
      << "  turns=" << r.complete_turns << (r.protocol_complete ? "" : " (run ended early)")
      << "  start offset=" << r.start_offset << "\n";
  return out.str();
}

}  // namespace

int response_command(const std::vector<std::string>& args) {
  const ResponseOptions defaults;
  const CommandLine cli(args,
                        {{"gap-tolerance", defaults.gap_tolerance},
                         {"min-rows-per-turn", defaults.min_rows_per_turn},
                         {"points-per-turn", static_cast<double>(defaults.points_per_turn)},
                         {"smooth", defaults.smooth}},
                        {{"reference", reference_name(defaults.reference)}});
  if (cli.positional().empty()) throw UsageError("response: expected one or more run files");
  ResponseOptions options;
  options.gap_tolerance = cli.number("gap-tolerance");
  options.min_rows_per_turn = cli.number("min-rows-per-turn");
  options.smooth = cli.number("smooth");
  if (!(options.smooth >= 0)) throw UsageError("--smooth: expected >= 0 (tau)");
  const double points = cli.number("points-per-turn");
  if (!(options.gap_tolerance > 0)) throw UsageError("--gap-tolerance: expected > 0");
  if (!(options.min_rows_per_turn >= 1)) throw UsageError("--min-rows-per-turn: expected >= 1");
  if (!(points >= 4) || points != std::floor(points) || points > 1e6) {
    throw UsageError("--points-per-turn: expected an integer in [4, 1e6]");
  }
  options.points_per_turn = static_cast<std::size_t>(points);
  const std::string& reference = cli.text("reference");
  if (reference == "center") {
    options.reference = ResponseReference::center;
  } else if (reference == "start") {
    options.reference = ResponseReference::start;
  } else {
    throw UsageError("--reference: expected center or start, got \"" + reference + "\"");
  }

  std::vector<AnalysedRun> runs;
  for (const std::string& path : cli.positional()) runs.push_back(analyse_file(path, options));
  auto entry = [&](const AnalysedRun& a) {
    nlohmann::json j = a.result.to_json();
    j["file"] = a.path;
    j["parameters"] = parameters_json(a.parameters);
    return j;
  };
  std::string human;
  for (const auto& a : runs) human += human_line(a);
  if (runs.size() == 1) {
    nlohmann::json out = entry(runs.front());
    out["options"] = options.to_json();
    emit(cli, out, human);
    return 0;
  }

  // Several runs: one state, several δσ. δσ_c lies above the largest δσ below which
  // every run is closed and at or below the smallest open δσ.
  const RunParameters& first = runs.front().parameters;
  for (const auto& a : runs) {
    const RunParameters& q = a.parameters;
    if (q.sigma != first.sigma || q.mu != first.mu || q.phi != first.phi || q.seed != first.seed) {
      throw InputError(a.path + ": sigma, mu, phi or seed differ from " + runs.front().path +
                       " (a delta_sigma_c bracket needs runs of one state)");
    }
  }
  std::sort(runs.begin(), runs.end(), [](const AnalysedRun& a, const AnalysedRun& b) {
    return a.result.protocol.delta_sigma < b.result.protocol.delta_sigma;
  });
  nlohmann::json list = nlohmann::json::array();
  for (const auto& a : runs) list.push_back(entry(a));
  nlohmann::json closed_below = nullptr, open_at = nullptr;
  bool monotonic = true;
  for (const auto& a : runs) {
    const double ds = a.result.protocol.delta_sigma;
    if (!a.result.closed && open_at.is_null()) open_at = ds;
    if (a.result.closed && open_at.is_null()) closed_below = ds;
    if (a.result.closed && !open_at.is_null()) monotonic = false;
  }
  nlohmann::json out = {{"runs", list},
                        {"threshold",
                         {{"largest_closed_delta_sigma", closed_below},
                          {"smallest_open_delta_sigma", open_at},
                          {"monotonic", monotonic}}},
                        {"parameters", parameters_json(first)},
                        {"options", options.to_json()}};
  human += "delta_sigma_c in (" + closed_below.dump() + ", " + open_at.dump() + "]" +
           (monotonic ? "" : "  (not monotonic: a closed run lies above an open one)") + "\n";
  emit(cli, out, human);
  return 0;
}

}  // namespace jammap::analysis
