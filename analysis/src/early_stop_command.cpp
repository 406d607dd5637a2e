// jamana early-stop RUN.h5 [--rule displacement|velocity] [--jam-displacement D]
//   [--jam-velocity V] [--jam-duration T] [classify thresholds] [-o FILE] [--human]
//
// Judges an early-stop rule on a full run, offline: the run's series rows are fed to
// the engine's own ArrestWatch exactly as `jamsim run` feeds them (every row after
// t = 0, only once the protocol has finished), which gives the time at which the run
// would have stopped. An early-stopped run's series is bitwise the prefix of the full
// run's (tests/unit/test_early_stop.cpp), so classifying the full run with
// `--until` that time is classifying the early-stopped run. Output: the stop time,
// the simulated time saved, both classifications and whether they agree.
#include <sstream>

#include "classify.h"
#include "classify_run.h"
#include "command_line.h"
#include "commands.h"
#include "early_stop.h"
#include "input_error.h"
#include "protocol.h"
#include "run_file_reader.h"

namespace jammap::analysis {
namespace {

nlohmann::json summary(const Classification& c) {
  auto optional = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  return {{"regime", regime_name(c.regime)}, {"jammed", c.jammed},
          {"censored", c.censored},          {"t_jam", optional(c.t_jam)},
          {"slip_strain", optional(c.slip_strain)}, {"observed_until", c.observed_until}};
}

}  // namespace

int early_stop_command(const std::vector<std::string>& args) {
  const StopSpec engine_defaults;
  auto numbers = classify_option_defaults();
  numbers["jam-displacement"] = engine_defaults.jam_displacement;
  numbers["jam-velocity"] = engine_defaults.jam_velocity;
  numbers["jam-duration"] = engine_defaults.jam_duration;
  const CommandLine cli(args, numbers, {{"rule", "displacement"}});
  if (cli.positional().size() != 1) {
    throw UsageError("early-stop: expected one run file, got " + std::to_string(cli.positional().size()));
  }
  StopSpec stop;
  stop.early = true;
  if (cli.text("rule") == "displacement") {
    stop.rule = StopRule::displacement;
  } else if (cli.text("rule") == "velocity") {
    stop.rule = StopRule::velocity;
  } else {
    throw UsageError("--rule: expected displacement or velocity, got " + cli.text("rule"));
  }
  stop.jam_displacement = cli.number("jam-displacement");
  stop.jam_velocity = cli.number("jam-velocity");
  stop.jam_duration = cli.number("jam-duration");
  if (!(stop.jam_displacement > 0) || !(stop.jam_velocity > 0) || !(stop.jam_duration > 0)) {
    throw UsageError("--jam-displacement, --jam-velocity, --jam-duration: expected numbers > 0");
  }
  ClassifyThresholds th = classify_thresholds(cli);
  if (th.until != 0) throw UsageError("--until: not an option of early-stop (the rule decides where the run ends)");

  const std::string& path = cli.positional()[0];
  const RunFileReader in(path);
  const Scene scene = in.scene();
  const std::vector<SeriesRow> series = in.series();
  if (series.size() < 2) throw InputError(path + ": fewer than two series rows");
  const double protocol_end = protocol_duration(scene.protocol);
  ArrestWatch watch;
  std::optional<double> stop_time;
  for (std::size_t k = 1; k < series.size() && !stop_time; ++k) {  // row 0 is t = 0, before the loop
    const SeriesRow& row = series[k];
    if (row.time >= protocol_end && watch.update(stop, row.time, row.plate_position, row.plate_velocity))
      stop_time = row.time;
  }

  RunParameters parameters;
  th.until = 0;
  const Classification full = classify_run_file(path, th, parameters);
  nlohmann::json out{{"file", path},
                     {"parameters", parameters_json(parameters)},
                     {"rule", cli.text("rule")},
                     {"jam_displacement", stop.jam_displacement},
                     {"jam_velocity", stop.jam_velocity},
                     {"jam_duration", stop.jam_duration},
                     {"run_until", series.back().time},
                     {"full", summary(full)}};
  std::ostringstream human;
  human << path << ": ";
  if (stop_time) {
    th.until = *stop_time;
    const Classification stopped = classify_run_file(path, th, parameters);
    const bool same = stopped.regime == full.regime;
    out["stop_time"] = *stop_time;
    out["saved_time"] = series.back().time - *stop_time;
    out["stopped"] = summary(stopped);
    out["same_regime"] = stopped.regime == full.regime;
    // t_jam is where the arrest window begins looking back from the end; a longer run
    // can move it by a few series rows (slow creep inside the band).
    const bool both_jammed = full.t_jam && stopped.t_jam;
    out["delta_t_jam"] = both_jammed ? nlohmann::json(*stopped.t_jam - *full.t_jam) : nlohmann::json(nullptr);
    out["delta_slip_strain"] = full.slip_strain && stopped.slip_strain
                                   ? nlohmann::json(*stopped.slip_strain - *full.slip_strain)
                                   : nlohmann::json(nullptr);
    human << "would stop at t = " << *stop_time << " (saves " << series.back().time - *stop_time << " tau); "
          << regime_name(full.regime) << (same ? " either way" : " -> " + regime_name(stopped.regime));
    if (both_jammed) human << "; t_jam moves by " << *stopped.t_jam - *full.t_jam << " tau";
    human << "\n";
  } else {
    out["stop_time"] = nullptr;
    out["saved_time"] = 0.0;
    out["stopped"] = summary(full);
    out["same_regime"] = true;
    out["delta_t_jam"] = full.t_jam ? nlohmann::json(0.0) : nlohmann::json(nullptr);
    out["delta_slip_strain"] = full.slip_strain ? nlohmann::json(0.0) : nlohmann::json(nullptr);
    human << "never stops early; " << regime_name(full.regime) << "\n";
  }
  emit(cli, out, human.str());
  return 0;
}

}  // namespace jammap::analysis
