#include "commands.h"

#include <chrono>
#include <cmath>
#include <string>

#include "contact_law.h"
#include "contact_numbers.h"
#include "prepare.h"
#include "progress.h"
#include "protocol.h"
#include "run_file.h"
#include "scene_json.h"
#include "simulation.h"

namespace jammap {

namespace {

using WallClock = std::chrono::steady_clock;

double seconds_since(WallClock::time_point start) {
  return std::chrono::duration<double>(WallClock::now() - start).count();
}

std::int64_t steps_for(double interval, double dt) {
  return std::max<std::int64_t>(1, std::llround(interval / dt));
}

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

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

double scene_time_step(const Scene& scene) {
  return effective_time_step(scene.integration.dt, scene.integration.dt_over_tc, scene.contact.k_n,
                             scene.contact.gamma_n);
}

nlohmann::json timing_json(Simulation& sim, double wall, std::int64_t steps) {
  const double particles = static_cast<double>(sim.system().n_particles());
  return {{"wall_seconds", wall},
          {"steps", steps},
          {"steps_per_second", static_cast<double>(steps) / wall},
          {"particle_steps_per_second", particles * static_cast<double>(steps) / wall},
          {"particles_counted", "grains + plate spheres"},
          {"stages", sim.profile().to_json()},
          {"neighbour_builds", sim.neighbour_builds()}};
}

// The state the run starts from, with the scene's view of the plate mass applied.
StateRecord starting_state(const Scene& scene, const std::string& from, nlohmann::json& origin) {
  StateRecord state;
  if (from.empty()) {
    PreparedState prepared = initial_state(scene);
    origin = {{"source", "prepared in this run"}, {"preparation", prepared.summary}};
    state = std::move(prepared.state);
  } else {
    state = read_final_state(from);
    origin = {{"source", from}, {"source_step", state.step}, {"source_time", state.time}};
    for (int a = 0; a < 3; ++a)
      if (state.box[a] != scene.system.box[a])
        throw RunFileError(from + ": box differs from the scene's system.box[" + std::to_string(a) + "] (" +
                           std::to_string(state.box[a]) + " vs " + std::to_string(scene.system.box[a]) + ")");
    if (state.grain_diameter != 1.0) throw RunFileError(from + ": grains are not at full diameter D = 1");
  }
  if (scene.plates.top_mass > 0) state.top_mass = scene.plates.top_mass;
  state.step = 0;
  state.time = 0;
  return state;
}

}  // namespace

void prepare_command(const Scene& scene, const std::string& output) {
  const auto start = WallClock::now();
  RunFileWriter writer(output, "packing");
  PreparedState prepared = prepare_packing(scene);
  writer.write_parameters(scene_to_json(scene), scene.system.seed);
  writer.write_plates(prepared.state);
  writer.append_snapshot(prepared.state, {});
  writer.write_summary(prepared.summary);
  writer.write_timing({{"wall_seconds", seconds_since(start)}});
  writer.commit();
}

void run_command(const Scene& scene, const std::string& from, const std::string& output) {
  const auto start = WallClock::now();
  RunFileWriter writer(output, "run");
  nlohmann::json origin;
  const StateRecord initial = starting_state(scene, from, origin);

  SimulationSettings settings;
  settings.law = make_contact_law(scene.contact);
  settings.dt = scene_time_step(scene);
  settings.skin = scene.integration.skin;
  settings.applied_stress = make_stress_protocol(scene.protocol);
  settings.top_plate_free = true;
  Simulation sim(System::from_record(initial), settings);

  writer.write_parameters(scene_to_json(scene), scene.system.seed);
  writer.write_plates(initial);
  writer.append_series(sim.series_row());

  const double dt = settings.dt;
  const std::int64_t n_steps = std::llround(scene.stop.t_max / dt);
  const std::int64_t series_every = steps_for(scene.output.series_interval, dt);
  const std::int64_t snapshot_every =
      scene.output.snapshot_interval > 0 ? steps_for(scene.output.snapshot_interval, dt) : 0;

  const auto run_start = WallClock::now();
  ProgressLine progress("run", scene.stop.t_max);
  std::vector<ContactRecord> contacts;
  std::string stop_reason = "t_max";
  double last_moving_time = 0;
  for (std::int64_t k = 1; k <= n_steps; ++k) {
    const bool last = k == n_steps;
    const bool series = k % series_every == 0 || last;
    const bool snapshot = (snapshot_every > 0 && k % snapshot_every == 0) || last;
    contacts.clear();
    sim.step(series, snapshot ? &contacts : nullptr);
    progress.update(sim.time(), k);
    if (!series && !snapshot) continue;
    {
      StageProfile::Scope timer(sim.profile(), Stage::observe);
      check_finite(sim.system(), k);
    }
    StageProfile::Scope timer(sim.profile(), Stage::write);
    const SeriesRow row = sim.series_row();
    writer.append_series(row);
    const auto& v = row.plate_velocity;
    if (std::hypot(v[0], v[1]) > scene.stop.jam_velocity) last_moving_time = sim.time();
    const bool jammed = scene.stop.early && sim.time() - last_moving_time >= scene.stop.jam_duration &&
                        sim.time() >= protocol_duration(scene.protocol);
    if (jammed && !snapshot) {
      contacts.clear();
      sim.step(true, &contacts);
    }
    if (snapshot || jammed) writer.append_snapshot(sim.system().to_record(sim.step_count(), sim.time()), contacts);
    if (jammed) {
      stop_reason = "early: plate below stop.jam_velocity for stop.jam_duration";
      break;
    }
  }
  nlohmann::json summary = origin;
  summary["grains"] = sim.system().n_grains;
  summary["steps"] = sim.step_count();
  summary["time"] = sim.time();
  summary["dt"] = dt;
  summary["stop_reason"] = stop_reason;
  writer.write_summary(summary);
  nlohmann::json timing = timing_json(sim, seconds_since(run_start), sim.step_count());
  timing["total_wall_seconds"] = seconds_since(start);
  writer.write_timing(timing);
  writer.commit();
}

}  // namespace jammap
