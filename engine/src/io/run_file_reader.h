// The one reader of run and packing files (layout: run_file_layout.h), used by jamsim
// (starting from a file, replaying a checkpoint) and jamana alike. The file is opened
// once, by the constructor; every read names the file and what is missing or
// malformed in an InputError, on one line. Shapes are checked against the layout so
// that a file from another tool fails with a message rather than a wrong answer.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "input_error.h"
#include "observables.h"
#include "scene.h"
#include "state_record.h"

namespace jammap {

// The control parameters of one run, as stored in its effective scene.
struct RunParameters {
  double sigma = 0;                    // applied shear stress, m/(D τ²)
  double mu = 0;                       // Coulomb friction coefficient
  double phi = 0;                      // target volume fraction (system.phi): the grid coordinate
  std::optional<double> phi_achieved;  // from the preparation summary, if present
  std::uint64_t seed = 0;
  std::array<double, 3> box{16, 16, 8};  // l_x, l_y, l_z (gap between plates), D
  std::string protocol;                  // protocol.type
  // A rotate run whose settle waited for the arrest test (protocol.settle.until
  // "arrested"): when delta_sigma came in, from the run's summary.
  std::optional<double> settle_end;
};

// The /observables series needed to classify the plate's motion.
struct PlateSeries {
  std::vector<double> time;                           // τ
  std::vector<std::array<double, 2>> displacement;    // unwrapped top-plate displacement, D
  std::vector<std::array<double, 2>> applied_stress;  // σ_zx, σ_zy
};

// One snapshot's contact network.
struct ContactNetwork {
  StateRecord state;  // grains and plates at the snapshot (velocities not read)
  std::vector<ContactRecord> contacts;
  std::size_t snapshot = 0, snapshots = 0;
};

// One snapshot complete, for looking at it (jamana export): grains with velocities and
// their diameters as stored, the plates where they were, and the contacts.
struct Snapshot {
  ContactNetwork network;               // state: grains, plates, top-plate motion with velocity
  std::vector<double> grain_diameters;  // /particles/grains/diameter, one per grain
};

// Everything a run file holds over time, for replaying it into a new writer
// (resuming from a checkpoint). A file without snapshots has series rows only.
struct RunHistory {
  std::vector<SeriesRow> series;
  std::vector<StateRecord> snapshots;
  std::vector<std::vector<ContactRecord>> contacts;  // per snapshot
};

class RunFileReader {
 public:
  explicit RunFileReader(const std::string& path);
  ~RunFileReader();
  RunFileReader(const RunFileReader&) = delete;
  RunFileReader& operator=(const RunFileReader&) = delete;

  const std::string& path() const;

  // The effective scene stored in /parameters (JSON).
  nlohmann::json effective_scene() const;
  // That scene parsed and validated; InputError naming the file if it is not a valid scene.
  Scene scene() const;
  // σ, μ, φ, seed, box and protocol type from the effective scene; the achieved φ
  // from the preparation summary.
  RunParameters parameters() const;
  // Every series row (/observables).
  std::vector<SeriesRow> series() const;
  // The plate's displacement and the applied stress over time; at least one row.
  PlateSeries plate_series() const;
  // The last snapshot, with plates and their motion.
  StateRecord final_state() const;
  // Snapshot `index` (counted from 0; negative counts from the end, -1 = last) with
  // its contacts.
  ContactNetwork contact_network(long index) const;
  // Number of snapshots (0 for a file with series rows only).
  std::size_t snapshot_count() const;
  // Snapshot `index` (as contact_network) with everything it holds.
  Snapshot snapshot(long index) const;
  // Every snapshot with its contacts, and every series row.
  RunHistory history() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace jammap
