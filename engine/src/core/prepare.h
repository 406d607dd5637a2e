// Preparation of a packing (docs/physics.md §3): friction off, small grains placed at
// random between the rough plates, inflated to D with dissipation, then relaxed.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "scene.h"
#include "state_record.h"

namespace jammap {

// How the preparation went: N, phi, bulk phi, relaxation outcome. Stored in the
// packing file as JSON (io/report_json.h). Without preparation (the scene's explicit
// particles) only `grains` is meaningful.
struct PreparationSummary {
  bool prepared = false;
  std::size_t grains = 0;
  double phi = 0, phi_bulk = 0;
  std::string gap_definition;  // where l_z is measured from, for the scene's plate construction
  double initial_diameter = 0;  // D at the start of the inflation
  double grow_time = 0, relax_time = 0;
  bool relaxed = false;  // kinetic energy per grain below prepare.ke_tol within t_relax_max
  std::array<double, 2> top_plate_offset{0, 0};  // where the free relaxation left the top plate
  double kinetic_energy_per_grain = 0;
  double max_overlap_estimate = 0;  // largest |F_n| / k_n
  double mean_contact_number = 0;
  std::size_t bottom_plate_spheres = 0, top_plate_spheres = 0;
  double top_mass = 0;
  std::uint64_t neighbour_builds = 0;
  int threads = 1;
};

struct PreparedState {
  StateRecord state;
  PreparationSummary summary;
};

// Called after every preparation step with the simulated time and the step count
// (the CLI's progress line).
using PreparationProgress = std::function<void(double time, std::int64_t steps)>;

// phi = sum_i (pi/6) d_i^3 / (l_x l_y l_z), the scene's definition (docs/scene.md):
// N (pi/6) / (l_x l_y l_z) when monodisperse.
double volume_fraction(const StateRecord& s);
// Volume fraction of grain centres in the slab at least 2 D away from both plates:
// a measure of phi that does not depend on where the gap is measured from.
double bulk_volume_fraction(const StateRecord& s);

// Number of grains for the target phi: N = round(phi l_x l_y l_z / (pi/6)), and for a
// bidisperse packing N = round(phi l_x l_y l_z / ((pi/6) (f + (1 - f) r^3))).
std::size_t grain_count(const SystemSpec& system);
// The full-size diameters of a prepared packing's N grains: empty when monodisperse;
// bidisperse: the first round(f N) grains D = 1, the others D = size_ratio.
std::vector<double> grain_diameters(const SystemSpec& system, std::size_t n);

// The state a run starts from when no file is given: the scene's explicit particles
// (no preparation), or a freshly prepared packing.
PreparedState initial_state(const Scene& scene, int threads = 1, const PreparationProgress& progress = {});
PreparedState prepare_packing(const Scene& scene, int threads = 1, const PreparationProgress& progress = {});

}  // namespace jammap
