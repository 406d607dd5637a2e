// Writing run and packing files: HDF5 laid out along H5MD 1.1, plus a /jammap group
// (the layout: run_file_layout.h; reading them: run_file_reader.h).
//
// Files are written as `<path>.tmp.<pid>` and renamed onto `<path>` by commit();
// a writer destroyed without commit() removes its temporary file, so a reader never
// sees a half-written output. Object timestamps are off: same content => same bytes.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "input_error.h"
#include "observables.h"
#include "state_record.h"

namespace jammap {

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
  // Flush, close and rename onto the final path. Throws InputError on failure.
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Version strings baked in at build time.
std::string jammap_version();
std::string jammap_git_revision();

}  // namespace jammap
