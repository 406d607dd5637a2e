// Run and packing files: HDF5 laid out along H5MD 1.1, plus a /jammap group.
//
// Files are written as `<path>.tmp.<pid>` and renamed onto `<path>` by commit();
// a writer destroyed without commit() removes its temporary file, so a reader never
// sees a half-written output. Object timestamps are off: same content => same bytes.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "state_record.h"

namespace jammap {

// Bad or unreadable input file: one line naming the file and what was expected.
struct RunFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One row of the time series in /observables. Every field is written as its own
// H5MD time-dependent element (step, time, value).
struct SeriesRow {
  std::int64_t step = 0;
  double time = 0;
  std::array<double, 2> plate_position{0, 0};      // unwrapped top-plate displacement, D
  std::array<double, 2> plate_velocity{0, 0};      // D/tau
  std::array<double, 2> applied_stress{0, 0};      // sigma_zx, sigma_zy applied on the top plate
  std::array<double, 2> top_wall_stress{0, 0};     // grain force on the top plate / (l_x l_y)
  std::array<double, 2> bottom_wall_stress{0, 0};  // grain force on the bottom plate / (l_x l_y)
  double kinetic_energy = 0;                       // translational + rotational, grains only
  double elastic_energy = 0;                       // normal + tangential springs
  double mean_contact_number = 0;                  // contacts per grain (grain-grain counted twice, plates once)
  std::array<double, 9> stress{};                  // grain stress tensor (virial + kinetic), row-major
};

class RunFileWriter {
 public:
  // kind: "packing" or "run" (stored as /jammap attribute `kind`).
  RunFileWriter(const std::string& path, const std::string& kind);
  ~RunFileWriter();
  RunFileWriter(const RunFileWriter&) = delete;
  RunFileWriter& operator=(const RunFileWriter&) = delete;

  // /parameters: effective scene (JSON text attribute and dataset), seed, version, git sha.
  void write_parameters(const nlohmann::json& effective_scene, std::uint64_t seed);
  // Static plate geometry and masses (/particles/bottom_plate, /particles/top_plate).
  void write_plates(const StateRecord& state);
  void append_series(const SeriesRow& row);
  // A snapshot of the grains (/particles/grains, time-dependent) and contacts
  // (/connectivity/contacts, padded with -1) with their forces, plus plate motion.
  void append_snapshot(const StateRecord& state, const std::vector<ContactRecord>& contacts);
  // /jammap attribute `summary` (JSON text): physics outcome of preparation or run
  // (grain count, phi, relaxation, stop reason). Part of the reproducible content.
  void write_summary(const nlohmann::json& summary);
  // /jammap/timing: wall-clock profile and counters; excluded from reproducibility checks.
  void write_timing(const nlohmann::json& timing);
  // The bytes of the file written so far (flushed: a valid HDF5 file), for checkpoints.
  std::vector<std::uint8_t> flushed_image();
  // Flush, close and rename onto the final path. Throws RunFileError on failure.
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The last snapshot of a packing or run file, with plates. Throws RunFileError.
StateRecord read_final_state(const std::string& path);
// Everything a run file holds over time, for replaying it into a new writer
// (resuming from a checkpoint). A file without snapshots has series rows only.
struct RunHistory {
  std::vector<SeriesRow> series;
  std::vector<StateRecord> snapshots;
  std::vector<std::vector<ContactRecord>> contacts;  // per snapshot
};
RunHistory read_history(const std::string& path);

// The effective scene stored in a file's /parameters.
nlohmann::json read_effective_scene(const std::string& path);

// Version strings baked in at build time.
std::string jammap_version();
std::string jammap_git_revision();

}  // namespace jammap
