#include "commands.h"

#include <malloc.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>

#include "checkpoint.h"
#include "contact_law.h"
#include "contact_numbers.h"
#include "interrupt.h"
#include "observables.h"
#include "output_error.h"
#include "overlap_check.h"
#include "prepare.h"
#include "progress.h"
#include "protocol.h"
#include "report_json.h"
#include "run_file.h"
#include "run_file_reader.h"
#include "scene_json.h"
#include "simulation.h"

namespace jammap {

namespace {

using WallClock = std::chrono::steady_clock;

double seconds_since(WallClock::time_point start) {
  return std::chrono::duration<double>(WallClock::now() - start).count();
}

std::string format_number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", x);
  return text;
}

std::int64_t steps_for(double interval, double dt) { return std::max<std::int64_t>(1, std::llround(interval / dt)); }

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

bool all_finite(const System& s) {
  bool ok = true;
  for (std::size_t i = 0; i < s.n_grains; ++i)
    ok &= finite(s.position[i]) & finite(s.velocity[i]) & finite(s.angular_velocity[i]) & finite(s.force[i]);
  for (double v : s.top.motion.velocity) ok &= std::isfinite(v);
  return ok;
}

// Finds the first non-finite quantity, so the error says where the run broke.
void check_finite(const System& s, std::int64_t step) {
  auto fail = [&](std::size_t i, const char* what) {
    throw NumericalError("step " + std::to_string(step) + ": particle " + std::to_string(i) + ": " + what +
                         " is not finite");
  };
  for (std::size_t i = 0; i < s.n_grains; ++i) {
    if (!finite(s.position[i])) fail(i, "position");
    if (!finite(s.velocity[i])) fail(i, "velocity");
    if (!finite(s.angular_velocity[i])) fail(i, "angular velocity");
    if (!finite(s.force[i])) fail(i, "force");
  }
  for (double v : s.top.motion.velocity)
    if (!std::isfinite(v)) fail(s.top_begin(), "top plate velocity");
}

// Runs `prepare(progress)` with the preparation's progress line on stderr (when it
// is a terminal). A signal ends the preparation between two steps: nothing of it is
// kept (it is not checkpointed; a rerun prepares again, identically).
template <class Prepare>
PreparedState with_progress_line(const Scene& scene, Prepare&& prepare) {
  ProgressLine line("prepare", scene.prepare.t_grow + scene.prepare.t_relax_max);
  PreparedState prepared = prepare([&](double t, std::int64_t steps) {
    line.update(t, steps);
    if (const int signal = pending_signal())
      throw Interrupted(signal, "interrupted by " + signal_name(signal) + " during the preparation at t = " +
                                    format_number(t) + " tau; nothing written (a rerun prepares again)");
  });
  line.finish(prepared.summary.grow_time + prepared.summary.relax_time);
  return prepared;
}

double scene_time_step(const Scene& scene) {
  return effective_time_step(scene.integration.dt, scene.integration.dt_over_tc, scene.contact.k_n,
                             scene.contact.gamma_n);
}

nlohmann::json timing_json(const StageProfile& profile, std::size_t n_particles, std::uint64_t neighbour_builds,
                           double wall, std::int64_t steps) {
  const double particles = static_cast<double>(n_particles);
  return {{"wall_seconds", wall},
          {"steps", steps},
          {"steps_per_second", static_cast<double>(steps) / wall},
          {"particle_steps_per_second", particles * static_cast<double>(steps) / wall},
          {"particles_counted", "grains + plate spheres"},
          {"stages", stage_profile_json(profile)},
          {"neighbour_builds", neighbour_builds}};
}

// The state the run starts from, with the scene's view of the plate mass applied.
StateRecord starting_state(const Scene& scene, const std::string& from, nlohmann::json& origin, int threads) {
  StateRecord state;
  if (from.empty()) {
    PreparedState prepared = with_progress_line(
        scene, [&](const PreparationProgress& progress) { return initial_state(scene, threads, progress); });
    origin = {{"source", "prepared in this run"}, {"preparation", preparation_summary_json(prepared.summary)}};
    state = std::move(prepared.state);
  } else {
    state = RunFileReader(from).final_state();
    origin = {{"source", from}, {"source_step", state.step}, {"source_time", state.time}};
    state.periodic_z = scene.system.periodic_z;
    if (state.periodic_z && !(state.bottom_plate.empty() && state.top_plate_reference.empty()))
      throw InputError(from + ": has plates, but the scene's box is periodic in z (system.periodic_z)");
    for (int a = 0; a < 3; ++a)
      if (state.box[a] != scene.system.box[a])
        throw InputError(from + ": box differs from the scene's system.box[" + std::to_string(a) + "] (" +
                           std::to_string(state.box[a]) + " vs " + std::to_string(scene.system.box[a]) + ")");
    if (state.grain_diameter != 1.0) throw InputError(from + ": grains are not at full diameter D = 1");
    for (std::size_t i = 0; i < state.position.size(); ++i)
      for (int a = 0; a < 3; ++a)
        if (!std::isfinite(state.position[i][a]) || !std::isfinite(state.velocity[i][a]) ||
            !std::isfinite(state.angular_velocity[i][a]))
          throw InputError(from + ": grain " + std::to_string(i) + " has a non-finite position or velocity");
    if (const auto pair = find_close_pair(state.position, state.box, kMinCentreDistance,
                                          state.diameter.empty() ? nullptr : &state.diameter))
      throw InputError(from + ": grains " + std::to_string(pair->first) + " and " + std::to_string(pair->second) +
                       (pair->distance == 0 ? " coincide" : " overlap by " + format_number(1 - pair->distance) + " D") +
                       " (at most " + format_number(1 - kMinCentreDistance) +
                       " D allowed); not a packing a run can start from");
  }
  if (scene.plates.top_mass > 0) state.top_mass = scene.plates.top_mass;
  // The run measures the plate from where it starts: its displacement so far (from
  // the preparation's free relaxation or an earlier run) moves into the reference.
  origin["top_plate_start"] = {state.top.unwrapped(0, state.box), state.top.unwrapped(1, state.box)};
  for (Triple& p : state.top_plate_reference) {
    p[0] += state.top.frac[0];
    p[1] += state.top.frac[1];
  }
  state.top.image = {0, 0};
  state.top.frac = {0, 0};
  origin["phi"] = volume_fraction(state);
  origin["phi_bulk"] = bulk_volume_fraction(state);
  state.step = 0;
  state.time = 0;
  return state;
}

}  // namespace

void prepare_command(const Scene& scene, const std::string& output, int threads) {
  const auto start = WallClock::now();
  install_interrupt_handlers();
  RunFileWriter writer(output, "packing");
  PreparedState prepared = with_progress_line(
      scene, [&](const PreparationProgress& progress) { return prepare_packing(scene, threads, progress); });
  writer.write_parameters(scene_to_json(scene), scene.system.seed);
  writer.write_plates(prepared.state);
  writer.append_snapshot(prepared.state, {});
  writer.write_summary(preparation_summary_json(prepared.summary));
  writer.write_timing({{"wall_seconds", seconds_since(start)}});
  writer.commit();
  const PreparationSummary& p = prepared.summary;
  std::printf("jamsim prepare: wrote %s: %zu grains, phi = %s, t = %s tau (grow %s + relax %s), %s s wall; %s\n",
              output.c_str(), p.grains, format_number(p.phi).c_str(), format_number(p.grow_time + p.relax_time).c_str(),
              format_number(p.grow_time).c_str(), format_number(p.relax_time).c_str(),
              format_number(seconds_since(start)).c_str(),
              p.relaxed ? "relaxed (kinetic energy below prepare.ke_tol)"
                        : "stopped at prepare.t_relax_max before relaxing (kinetic energy above prepare.ke_tol)");
  std::fflush(stdout);
}

namespace {

// `<path>.tmp.<pid>` files left by a process that no longer exists (killed runs).
void remove_stale_temporaries(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  const std::string prefix = p.filename().string() + ".tmp.";
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid_text = name.substr(prefix.size());
    if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(pid_text));
    if (pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH) fs::remove(entry.path(), ec);
  }
}

// Returns the free pages inside the heap to the system. glibc maps a large block only
// when the heap cannot hold it (whatever M_MMAP_THRESHOLD says), so blocks freed there
// (what reading the input left, the neighbour builder's cell lists) stay resident,
// counted at the run's peaks, until the heap is trimmed: called before the first
// frame's contacts are listed and before the last steps (docs/architecture.md, "Speed,
// fourth round"). Not at every build: it walks the whole heap.
void release_free_heap() { malloc_trim(0); }

// Re-creates the output written before the checkpoint, call for call in the order the
// run made them (series row before snapshot at the same step), so that the resumed
// file is the one an uninterrupted run writes.
void replay(const std::vector<std::uint8_t>& image, const StateRecord& plates, const std::string& output,
            const Scene& scene, RunFileWriter& writer) {
  const std::string scratch = output + ".replay.tmp." + std::to_string(::getpid());
  {
    std::ofstream out(scratch, std::ios::binary);
    out.write(reinterpret_cast<const char*>(image.data()), static_cast<std::streamsize>(image.size()));
    if (!out) {
      const std::string reason = std::strerror(errno);
      out.close();
      std::filesystem::remove(scratch);
      throw OutputError(scratch + ": cannot write the checkpointed run file: " + reason);
    }
  }
  RunHistory history;
  try {
    history = RunFileReader(scratch).history();
  } catch (...) {
    std::filesystem::remove(scratch);
    throw;
  }
  std::filesystem::remove(scratch);
  writer.write_parameters(scene_to_json(scene), scene.system.seed);
  writer.write_plates(plates);
  std::size_t row = 0, snap = 0;
  while (row < history.series.size() || snap < history.snapshots.size()) {
    const bool series_next = snap == history.snapshots.size() ||
                             (row < history.series.size() && history.series[row].step <= history.snapshots[snap].step);
    if (series_next)
      writer.append_series(history.series[row++]);
    else {
      writer.append_snapshot(history.snapshots[snap], history.contacts[snap]);
      ++snap;
    }
  }
}

// What acts only after a gated settle has ended: the protocol's delta_sigma and its
// schedule (t_ramp, t_hold, period, turns; each moved by the settle's delay), and the
// run's end. Before settle_end the stress is sigma alone and the loop reads none of them
// (docs/architecture.md, "One settle, many delta_sigma"), so the runs that share one
// settled state may differ in these and nothing else.
constexpr const char* kAfterSettleProtocol[] = {"delta_sigma", "t_ramp", "t_hold", "period", "turns"};
const char* const kAfterSettleList = "protocol.delta_sigma, t_ramp, t_hold, period, turns and stop.t_max";

// The scene without what acts only after the settle: what a settled state and the runs
// continuing it must agree on.
nlohmann::json before_settle_end(nlohmann::json scene) {
  if (scene.contains("protocol"))
    for (const char* key : kAfterSettleProtocol) scene["protocol"].erase(key);
  if (scene.contains("stop")) scene["stop"].erase("t_max");
  return scene;
}

// Checks that the checkpoint `c` (read from `path`) is one this run may continue: its own
// (--resume: the same scene) or a settled state (--settled: the same scene but for what
// acts after the settle, its settle over); either way made with the same thread count.
void check_continuable(const Checkpoint& c, const std::string& path, const nlohmann::json& scene, int threads,
                       bool settled) {
  if (settled && !std::isfinite(c.progress.settle_end))
    throw InputError(path + ": not a settled state (its settle has not ended; jamsim settle writes one)");
  if (settled ? before_settle_end(c.scene) != before_settle_end(scene) : c.scene != scene)
    throw std::invalid_argument(path + (settled ? std::string(": settled state of a different scene (the runs that share a "
                                                              "settle may differ only in ") + kAfterSettleList + ")"
                                                : std::string(": checkpoint of a different scene; remove it to start afresh")));
  const int made_with = c.origin.value("threads", 1);
  if (made_with != threads)
    throw std::invalid_argument(path + (settled ? ": settled with --threads " : ": checkpoint made with --threads ") +
                                std::to_string(made_with) + (settled ? "; continue" : "; resume") +
                                " with the same count (results depend on it at round-off)");
}

// The run loop of `jamsim run` and `jamsim settle`. settle_only: stop where the
// settle ends and write the state there to `output` (a checkpoint file, no run file);
// settled: continue such a state instead of starting from `from`.
void run_loop(const Scene& scene, const std::string& from, const std::string& output, bool resume, int threads,
              const std::string& settled, bool settle_only) {
  const auto start = WallClock::now();
  install_interrupt_handlers();
  const std::string checkpoint_path = checkpoint_path_for(output);
  remove_stale_temporaries(output);
  remove_stale_temporaries(checkpoint_path);
  const bool have_checkpoint = !settle_only && resume && std::filesystem::exists(checkpoint_path);
  if (resume && !have_checkpoint && std::filesystem::exists(output)) {
    std::printf("jamsim run: %s is complete; nothing to resume\n", output.c_str());
    return;
  }

  // A rotate settle `until: arrested` ends when the loop below says so: the stress
  // function reads progress.settle_end (+inf until then), which a checkpoint restores.
  RunProgress progress;
  const RotatingStress* rotate = std::get_if<RotatingStress>(&scene.protocol);
  const bool gated_settle = settles_until_arrested(scene.protocol);
  progress.settle_end = gated_settle ? INFINITY : rotate ? rotate->t_settle : 0.0;
  if ((settle_only || !settled.empty()) && !gated_settle)
    throw std::invalid_argument(std::string(settle_only ? "jamsim settle" : "--settled") +
                                ": the scene's protocol has no settle that waits for the arrest test (expected protocol "
                                "rotate with settle.until \"arrested\")");
  // With stop.t_max > t_settle the loop's end lies beyond settle.max while the settle lasts,
  // whatever the schedule after it: so the settle's steps are those of every run continuing it.
  if (settle_only && !(scene.stop.t_max > rotate->t_settle))
    throw InputError("stop.t_max: jamsim settle needs a number > protocol.t_settle = " + format_number(rotate->t_settle) +
                     " (a run that ends with its settle leaves nothing to continue), got " +
                     format_number(scene.stop.t_max));

  SimulationSettings settings;
  settings.law = make_contact_law(scene.contact);
  settings.dt = scene_time_step(scene);
  settings.skin = scene.integration.skin;
  settings.applied_stress = make_stress_protocol(scene.protocol, &progress.settle_end);
  settings.top_plate_free = true;
  settings.rotation_frozen = scene.integration.grain_rotation == GrainRotation::frozen;
  settings.threads = threads;

  RunFileWriter writer(output, "run");
  const nlohmann::json effective_scene = scene_to_json(scene);
  nlohmann::json origin;
  std::optional<Simulation> simulation;
  std::optional<std::int64_t> settled_at;  // the step a --settled run continued from
  if (have_checkpoint || !settled.empty()) {
    // Its own checkpoint (--resume), or the shared settled state (--settled): the settle
    // is deterministic and delta_sigma enters only after it, so continuing the shared
    // state is bit for bit the run that settled on its own.
    const std::string& path = have_checkpoint ? checkpoint_path : settled;
    Checkpoint checkpoint = read_checkpoint(path);
    check_continuable(checkpoint, path, effective_scene, threads, !have_checkpoint);
    // The plates are static: the checkpointed system has them as the run began.
    const StateRecord plates = checkpoint.simulation.system.to_record(0, 0.0);
    replay(checkpoint.run_file_image, plates, output, scene, writer);
    origin = std::move(checkpoint.origin);
    if (have_checkpoint)
      origin["resumed_at_step"] = checkpoint.simulation.step;
    else
      settled_at = checkpoint.simulation.step;
    progress = checkpoint.progress;
    if (!gated_settle) progress.settle_end = rotate ? rotate->t_settle : 0.0;  // older checkpoints have none
    simulation.emplace(std::move(checkpoint.simulation), settings);
  } else {
    {
      // The starting record is needed only until the plates are written: released
      // before the first measurement, it does not add to the run's peak memory.
      const StateRecord initial = starting_state(scene, from, origin, threads);
      origin["threads"] = threads;
      simulation.emplace(System::from_record(initial), settings);
      writer.write_parameters(effective_scene, scene.system.seed);
      writer.write_plates(initial);
    }
    writer.append_series(series_row(*simulation));
    // The first frame in two parts, so that its state record (a copy of the grain
    // arrays) is released before the contacts are listed beside the whole simulation
    // (the run's peak memory was here, docs/architecture.md "Speed, fourth round").
    // Measuring changes no state the record holds.
    writer.append_snapshot_state(simulation->stored_system().to_record(0, 0.0));
    std::vector<ContactRecord> initial_contacts;
    // The constructor observed this very state: exactly its contact count, no slack.
    const StepObservation& seen = simulation->last_observation();
    initial_contacts.reserve(seen.contacts_grain_grain + seen.contacts_bottom + seen.contacts_top);
    release_free_heap();  // the first frame's contacts are one of the run's two peaks
    simulation->measure(&initial_contacts);
    writer.append_snapshot_contacts(initial_contacts);
  }
  Simulation& sim = *simulation;

  const double dt = settings.dt;
  // Everything after a gated settle moves later by its extra time, the run's end too
  // (so the rows after the turns keep their length); until the settle ends, the run
  // may last as long as the latest end allows.
  auto settle_delay = [&] {
    if (!gated_settle) return 0.0;
    return std::isfinite(progress.settle_end) ? progress.settle_end - rotate->t_settle
                                              : std::max(rotate->settle.max, rotate->t_settle) - rotate->t_settle;
  };
  const std::int64_t series_every = steps_for(scene.output.series_interval, dt);
  // While a gated settle lasts, the run may not end before it: the settle ends at the first
  // row at or after settle.max, up to a series interval later, and a run end there (a short
  // stop.t_max) would make that step the last one. So the loop's end is then beyond that
  // row (one more interval for the round-off of the time), whatever stop.t_max is, and
  // every scene settles alike.
  const std::int64_t settle_rows_end = [&]() -> std::int64_t {
    if (!gated_settle) return 0;
    const auto latest = static_cast<std::int64_t>(std::ceil(std::max(rotate->settle.max, rotate->t_settle) / dt));
    return (latest + series_every - 1) / series_every * series_every + series_every + 1;
  }();
  auto planned_end_step = [&] {
    const std::int64_t end = std::llround((scene.stop.t_max + settle_delay()) / dt);
    return gated_settle && !std::isfinite(progress.settle_end) ? std::max(end, settle_rows_end) : end;
  };
  std::int64_t n_steps = planned_end_step();
  StopSpec settle_test;  // the arrest test of stop.rule "displacement" with the settle's band
  if (gated_settle) {
    settle_test.rule = StopRule::displacement;
    settle_test.jam_displacement = rotate->settle.displacement;
    settle_test.jam_duration = rotate->settle.duration;
  }
  const std::int64_t snapshot_every =
      scene.output.snapshot_interval > 0 ? steps_for(scene.output.snapshot_interval, dt) : 0;
  const std::int64_t checkpoint_every =
      scene.output.checkpoint_interval > 0 && !settle_only ? steps_for(scene.output.checkpoint_interval, dt) : 0;

  // Testing hook: JAMMAP_FAULT_NAN_AT_STEP=k poisons grain 0's velocity at step k, so
  // that the failure path (exit 3, checkpoint kept) can be tested end to end.
  const char* fault = std::getenv("JAMMAP_FAULT_NAN_AT_STEP");
  const std::int64_t fault_step = fault ? std::atoll(fault) : -1;

  const auto run_start = WallClock::now();
  const std::int64_t first_step = sim.step_count() + 1;
  ProgressLine progress_line("run", scene.stop.t_max);
  std::vector<ContactRecord> contacts;
  bool final_snapshot = false;  // the end state with `contacts`, written once the simulation is released
  std::string stop_reason = "t_max";
  // The steps up to the next one that does anything else (a series row, a snapshot, a
  // checkpoint, the fault hook, the end) are one call, so that with several threads
  // they share a parallel region (docs/architecture.md, "Threads, fourth round"); at
  // most max_steps_per_call of them, so that a signal still ends the run promptly.
  constexpr std::int64_t max_steps_per_call = 100;
  auto next_multiple = [](std::int64_t k, std::int64_t every) {
    return every > 0 ? (k + every - 1) / every * every : std::numeric_limits<std::int64_t>::max();
  };
  for (std::int64_t k = first_step; k <= n_steps; ++k) {
    const std::int64_t first = k;
    k = std::min({n_steps, first + max_steps_per_call - 1, next_multiple(first, series_every),
                  next_multiple(first, snapshot_every), next_multiple(first, checkpoint_every)});
    if (fault_step > first && fault_step <= k) k = fault_step - 1;  // the hook acts before its step
    const bool last = k == n_steps;
    const bool series = k % series_every == 0 || last;
    const bool snapshot = (snapshot_every > 0 && k % snapshot_every == 0) || last;
    contacts.clear();
    if (first == fault_step && sim.stored_system().n_grains > 0)
      sim.mutable_system().velocity[sim.memory_index(0)].x = NAN;
    // The run's last steps: the engine may release what only later steps would read
    // before the last one lists its contacts (the run's peak memory).
    if (last) {
      sim.end_with_next_steps();
      release_free_heap();
    }
    sim.steps(k - first + 1, series, snapshot ? &contacts : nullptr);
    progress_line.update(sim.time(), k - first_step + 1);
    if (series || snapshot) {
      {
        StageProfile::Scope timer(sim.profile(), Stage::observe);
        // Scan in memory order; name the first culprit in original ids.
        if (!all_finite(sim.stored_system())) check_finite(sim.system(), k);
      }
      StageProfile::Scope timer(sim.profile(), Stage::write);
      const SeriesRow row = series_row(sim);
      writer.append_series(row);
      if (gated_settle && !std::isfinite(progress.settle_end)) {
        // Fed from the first row on (a plate arrested before t_settle counts), decided
        // at t_settle or later: the stress of the next step already has delta_sigma's ramp.
        const bool quiet = progress.settle.update(settle_test, sim.time(), row.plate_position, row.plate_velocity);
        const double latest = std::max(rotate->settle.max, rotate->t_settle);
        if ((quiet && sim.time() >= rotate->t_settle) || sim.time() >= latest) {
          progress.settle_end = sim.time();
          progress.settle_arrested = quiet;
          n_steps = planned_end_step();
        }
      }
      // The window only opens once the protocol has finished: arrest under a stress
      // that is still changing does not count.
      const bool protocol_done = sim.time() >= protocol_duration(scene.protocol) + settle_delay() &&
                                 std::isfinite(progress.settle_end);
      const bool jammed = scene.stop.early && protocol_done &&
                          progress.arrest.update(scene.stop, sim.time(), row.plate_position, row.plate_velocity);
      if (jammed && !snapshot) {
        contacts.clear();
        sim.end_with_next_steps();  // the run's last step (it stops early below)
        sim.step(true, &contacts);
      }
      // The last snapshot is written after the simulation is released (below), so that
      // the engine's memory and the file's last frame never add up at the peak.
      if ((snapshot || jammed) && !(last || jammed)) {
        // Array by array from the grains' own: no whole record beside the engine and
        // the contacts (docs/architecture.md, "Speed, fourth round").
        const System& s = sim.stored_system();
        writer.append_snapshot_state(s.frame_header(sim.step_count(), sim.time()), s.n_grains,
                                     [&](GrainArray array, StateRecord& r) { s.record_grain_array(array, r); });
        writer.append_snapshot_contacts(contacts);
      } else if (snapshot || jammed)
        final_snapshot = true;
      if (jammed) {
        stop_reason = scene.stop.rule == StopRule::velocity
                          ? "early: plate below stop.jam_velocity for stop.jam_duration"
                          : "early: plate within stop.jam_displacement for stop.jam_duration";
        break;
      }
    }
    if (settle_only && std::isfinite(progress.settle_end)) {
      // Where a periodic checkpoint would be: between two whole steps, after this
      // step's row (the one that ended the settle) and snapshot.
      progress_line.finish(sim.time());
      write_checkpoint(output, {sim.state(), progress, effective_scene, origin, writer.flushed_image()});
      std::printf("jamsim settle: wrote %s: the settle ended at t = %s tau (%s), step %lld, %s s wall\n",
                  output.c_str(), format_number(progress.settle_end).c_str(),
                  progress.settle_arrested ? "arrested" : "at settle.max, not arrested",
                  static_cast<long long>(sim.step_count()), format_number(seconds_since(start)).c_str());
      std::fflush(stdout);
      return;
    }
    if (checkpoint_every > 0 && k % checkpoint_every == 0 && !last) {
      StageProfile::Scope timer(sim.profile(), Stage::write);
      write_checkpoint(checkpoint_path, {sim.state(), progress, effective_scene, origin, writer.flushed_image()});
    }
    // A signal ends the run between two whole steps, where a checkpoint is consistent
    // (the same place as the periodic ones): --resume continues from it bit for bit.
    if (const int signal = pending_signal(); signal != 0 && !last) {
      progress_line.finish(sim.time());
      std::string what = "interrupted by " + signal_name(signal) + " at t = " + format_number(sim.time()) +
                         " tau (step " + std::to_string(k) + " of " + std::to_string(n_steps) + "); ";
      if (checkpoint_every > 0) {
        write_checkpoint(checkpoint_path, {sim.state(), progress, effective_scene, origin, writer.flushed_image()});
        what += "checkpoint " + checkpoint_path + " written: rerun with --resume to continue";
      } else if (settle_only) {
        what += "jamsim settle keeps no checkpoint: " + output + " not written, a rerun settles afresh";
      } else {
        what += "no checkpoint (output.checkpoint_interval is 0): " + output + " not written, a rerun starts afresh";
      }
      throw Interrupted(signal, what);
    }
  }
  progress_line.finish(sim.time());
  // The simulation (lists, springs, scratch) is released before the last snapshot is
  // written and before the commit copies the in-memory file into an image, so that
  // neither adds to the engine's memory at the run's peak (docs/architecture.md,
  // "Speed, third round"). What the summary and the timing need is kept.
  const double end_time = sim.time();
  const std::int64_t end_step = sim.step_count();
  const std::size_t end_grains = sim.stored_system().n_grains, end_particles = sim.stored_system().n_particles();
  const std::uint64_t end_builds = sim.neighbour_builds();
  StageProfile profile = sim.profile();
  std::optional<System> end_system;  // the grains' arrays only: not the forces, lists or scratch
  if (final_snapshot) {
    end_system.emplace(simulation->release_system());
    std::vector<Vec3>().swap(end_system->force);
    std::vector<Vec3>().swap(end_system->torque);
  }
  simulation.reset();
  if (end_system) {
    StageProfile::Scope timer(profile, Stage::write);
    // The state array by array from the grains' own (no whole record beside them), each
    // source released once its array is made (the positions with the images, which
    // wrap them), then the contacts (docs/architecture.md, "Speed, fourth round").
    System& s = *end_system;
    writer.append_snapshot_state(s.frame_header(end_step, end_time), s.n_grains, [&](GrainArray array, StateRecord& r) {
      s.record_grain_array(array, r);
      if (array == GrainArray::image) {
        std::vector<Vec3>().swap(s.position);
        std::vector<std::array<std::int32_t, 3>>().swap(s.image);
      } else if (array == GrainArray::velocity) {
        std::vector<Vec3>().swap(s.velocity);
      } else if (array == GrainArray::angular_velocity) {
        std::vector<Vec3>().swap(s.angular_velocity);
      }
    });
    end_system.reset();
    writer.append_snapshot_contacts(contacts);
    std::vector<ContactRecord>().swap(contacts);
  }
  nlohmann::json summary = origin;
  summary.erase("resumed_at_step");  // the physics summary is the same whether or not the run was resumed
  summary["grains"] = end_grains;
  summary["steps"] = end_step;
  summary["time"] = end_time;
  summary["dt"] = dt;
  summary["stop_reason"] = stop_reason;
  if (gated_settle) {
    // When delta_sigma came in (jamana response moves the schedule by settle_end - t_settle).
    summary["settle_end"] = progress.settle_end;
    summary["settle_arrested"] = progress.settle_arrested;
  }
  writer.write_summary(summary);
  nlohmann::json timing = timing_json(profile, end_particles, end_builds, seconds_since(run_start), end_step - first_step + 1);
  timing["total_wall_seconds"] = seconds_since(start);
  if (origin.contains("resumed_at_step")) timing["resumed_at_step"] = origin["resumed_at_step"];
  if (settled_at) {
    timing["settled_state"] = settled;
    timing["settled_at_step"] = *settled_at;
  }
  writer.write_timing(timing);
  std::vector<ContactRecord>().swap(contacts);
  writer.commit();
  std::filesystem::remove(checkpoint_path);  // the complete output supersedes it
  std::string resumed;
  if (origin.contains("resumed_at_step"))
    resumed = " (resumed at step " + std::to_string(origin["resumed_at_step"].get<std::int64_t>()) + ")";
  else if (settled_at)
    resumed = " (continued from " + settled + " at step " + std::to_string(*settled_at) + ")";
  std::printf("jamsim run: wrote %s: t = %s tau, %lld steps%s, %s s wall; stopped: %s\n", output.c_str(),
              format_number(end_time).c_str(), static_cast<long long>(end_step), resumed.c_str(),
              format_number(seconds_since(start)).c_str(),
              stop_reason == "t_max" ? "t_max reached" : stop_reason.c_str());
  std::fflush(stdout);
}

}  // namespace

void run_command(const Scene& scene, const std::string& from, const std::string& output, bool resume, int threads,
                 const std::string& settled) {
  run_loop(scene, from, output, resume, threads, settled, false);
}

void settle_command(const Scene& scene, const std::string& from, const std::string& output, int threads) {
  run_loop(scene, from, output, false, threads, "", true);
}

}  // namespace jammap
