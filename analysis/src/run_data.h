// What the analysis reads from a jamsim run file: the plate trajectory, the
// control parameters (σ, μ, φ, seed) and one snapshot's contact network. Every
// missing or malformed piece is an InputError naming the file and the object.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "state_record.h"

namespace jammap::analysis {

// The control parameters of one run, as stored in its effective scene.
struct RunParameters {
  double sigma = 0;                    // applied shear stress, m/(D τ²)
  double mu = 0;                       // Coulomb friction coefficient
  double phi = 0;                      // target volume fraction (system.phi): the grid coordinate
  std::optional<double> phi_achieved;  // from the preparation summary, if present
  std::uint64_t seed = 0;
  std::array<double, 3> box{16, 16, 8};  // l_x, l_y, l_z (gap between plates), D
  std::string protocol;                  // protocol.type
};

// /observables time series needed to classify the plate's motion.
struct PlateSeries {
  std::vector<double> time;                           // τ
  std::vector<std::array<double, 2>> displacement;    // unwrapped top-plate displacement, D
  std::vector<std::array<double, 2>> applied_stress;  // σ_zx, σ_zy
};

struct ContactNetwork {
  StateRecord state;  // grains and plates at the snapshot (velocities not read)
  std::vector<ContactRecord> contacts;
  std::size_t snapshot = 0, snapshots = 0;
};

RunParameters read_run_parameters(const std::string& path);
// The effective scene stored in /parameters (JSON), for analyses that need more of it.
nlohmann::json read_scene(const std::string& path);
PlateSeries read_plate_series(const std::string& path);
// Snapshot `index` (counted from 0; negative counts from the end, -1 = last).
// The run parameters as stored in every analysis output.
nlohmann::json parameters_json(const RunParameters& p);

ContactNetwork read_contact_network(const std::string& path, long index);

}  // namespace jammap::analysis
