// Writing run and packing files: HDF5 laid out along H5MD 1.1, plus a /jammap group
// (the layout: run_file_layout.h; reading them: run_file_reader.h).
//
// A file is built in memory and written by commit() (from the in-memory file's own
// buffer, no copy) as `<path>.tmp.<pid>`, synced and renamed onto `<path>`; a writer destroyed without commit() leaves nothing on disk,
// so a reader never sees a half-written output. Object timestamps are off and the
// wall clock goes to a sidecar: same scene, build and thread count => same bytes.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "input_error.h"
#include "output_error.h"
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
  // The same snapshot in two calls, so that the state's record can be released before
  // the contacts are listed: the state, then (before anything else is written) its
  // contacts. The file is the same as append_snapshot's.
  void append_snapshot_state(const StateRecord& state);
  void append_snapshot_contacts(const std::vector<ContactRecord>& contacts);
  // The same state as append_snapshot_state(record), given array by array: `frame` is
  // the record without its per-grain arrays (System::frame_header), and fill(array,
  // frame) puts that one array (n_grains entries) into it. Each is written and released
  // before the next is asked for, in kGrainArrays order, so the whole record never
  // exists beside its source, and the caller may release its own source of an array
  // once it has filled it (the last frame, docs/architecture.md "Speed, fourth round").
  // Only after a first snapshot, which fixes what is time-independent. The file is the
  // same as with the whole record.
  using GrainArrayFill = std::function<void(GrainArray, StateRecord&)>;
  void append_snapshot_state(StateRecord frame, std::size_t n_grains, const GrainArrayFill& fill);
  // /jammap attribute `summary` (JSON text): physics outcome of preparation or run
  // (grain count, phi, relaxation, stop reason). Part of the reproducible content.
  void write_summary(const nlohmann::json& summary);
  // Wall-clock profile and counters, written by commit() beside the file as
  // timing_path_for(path) (JSON), not into it; the last call wins.
  void write_timing(const nlohmann::json& timing);
  // The bytes of the file written so far (flushed: a valid HDF5 file), for checkpoints.
  std::vector<std::uint8_t> flushed_image();
  // Write the file (temporary, fsync, rename onto the final path), then its timing.
  // Throws OutputError if the disk refuses the bytes (nothing is left behind).
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The timing sidecar of output `run.h5`: `run.timing.json`.
std::string timing_path_for(const std::string& output);

// Version strings baked in at build time.
std::string jammap_version();
std::string jammap_git_revision();

}  // namespace jammap
