// Small run files built by hand with the engine's writer, so that analysis tests
// know the answer: a plate trajectory, a scene, and optionally one snapshot.
#pragma once

#include <hdf5.h>

#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run_file.h"

namespace jammap::testing {

struct SyntheticRun {
  double sigma = 0.5, mu = 0.8, phi = 0.62;
  std::uint64_t seed = 1;
  double t_max = 10;
  double series_interval = 0.01;
  // Plate displacement along x (D) as a function of time (τ); velocity by finite
  // difference is not needed: the writer stores both, and we pass both.
  std::function<double(double)> displacement = [](double) { return 0.0; };
  std::function<double(double)> velocity = [](double) { return 0.0; };
  std::string timing_note = "wall clock";
  // Also write timing_note inside the file, as /jammap/timing attribute `profile`, as
  // jamsim did before the timing sidecar (RUN.timing.json): jamana repro skips it.
  bool legacy_timing = false;
  // Optional: the scene's protocol section (default: constant at sigma), the plate
  // path in x and y (overrides `displacement`) and the applied stress (default (σ, 0)).
  nlohmann::json protocol = nullptr;
  std::function<std::array<double, 2>(double)> position;
  std::function<std::array<double, 2>(double)> stress;
  // Optional: more keys of the run's /jammap summary (jamsim's settle_end, for instance).
  nlohmann::json summary_extra = nlohmann::json::object();
};

inline nlohmann::json synthetic_scene(const SyntheticRun& run) {
  return {{"system", {{"box", {16.0, 16.0, 8.0}}, {"phi", run.phi}, {"seed", run.seed}}},
          {"contact", {{"mu", run.mu}}},
          {"protocol", run.protocol.is_null() ? nlohmann::json{{"type", "constant"}, {"sigma", run.sigma}} : run.protocol},
          {"stop", {{"t_max", run.t_max}}},
          {"output", {{"series_interval", run.series_interval}}}};
}

inline StateRecord tiny_state(double time) {
  StateRecord s;
  s.box = {16, 16, 8};
  s.time = time;
  for (int i = 0; i < 3; ++i) {
    s.position.push_back({1.0 + i, 2.0, 3.0 + 0.5 * i});
    s.image.push_back({0, 0, 0});
    s.velocity.push_back({0.1 * i, 0, 0});
    s.angular_velocity.push_back({0, 0, 0.01 * i});
  }
  s.bottom_plate = {{0, 0, -0.5}};
  s.top_plate_reference = {{0, 0, 8.5}};
  s.top_mass = 256;
  return s;
}

// Writes the run file; `edit` may change one series row before it is appended.
inline void write_synthetic_run(const std::string& path, const SyntheticRun& run,
                                const std::function<void(SeriesRow&)>& edit = {}) {
  RunFileWriter writer(path, "run");
  writer.write_parameters(synthetic_scene(run), run.seed);
  const StateRecord state = tiny_state(run.t_max);
  writer.write_plates(state);
  const auto rows = static_cast<long>(std::llround(run.t_max / run.series_interval));
  for (long k = 0; k <= rows; ++k) {
    SeriesRow row;
    row.step = k * 100;
    row.time = static_cast<double>(k) * run.series_interval;
    row.plate_position = run.position ? run.position(row.time) : std::array<double, 2>{run.displacement(row.time), 0};
    row.plate_velocity = {run.velocity(row.time), 0};
    row.applied_stress = run.stress ? run.stress(row.time) : std::array<double, 2>{run.sigma, 0};
    if (edit) edit(row);
    writer.append_series(row);
  }
  writer.append_snapshot(state, {});
  nlohmann::json summary = {{"phi", run.phi}, {"stop_reason", "t_max"}, {"time", run.t_max}};
  summary.update(run.summary_extra);
  writer.write_summary(summary);
  writer.write_timing({{"note", run.timing_note}});
  writer.commit();
  if (run.legacy_timing) {
    const std::string text = nlohmann::json{{"note", run.timing_note}}.dump();
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t group = H5Gcreate2(file, "/jammap/timing", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, text.size() + 1);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attribute = H5Acreate2(group, "profile", type, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(attribute, type, text.c_str());
    for (const hid_t id : {attribute}) H5Aclose(id);
    H5Sclose(space);
    H5Tclose(type);
    H5Gclose(group);
    H5Fclose(file);
  }
}

}  // namespace jammap::testing
