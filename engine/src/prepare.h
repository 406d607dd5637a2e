// Preparation of a packing (physics.md §3): friction off, small grains placed at
// random between the rough plates, inflated to D with dissipation, then relaxed.
#pragma once

#include <nlohmann/json.hpp>

#include "scene.h"
#include "state_record.h"

namespace jammap {

struct PreparedState {
  StateRecord state;
  nlohmann::json summary;  // how the preparation went: N, phi, bulk phi, relaxation outcome
};

// phi = N (pi/6) / (l_x l_y l_z), the scene's definition (docs/scene.md).
double volume_fraction(const StateRecord& s);
// Volume fraction of grain centres in the slab at least 2 D away from both plates:
// a measure of phi that does not depend on where the gap is measured from.
double bulk_volume_fraction(const StateRecord& s);

// Number of grains for the target phi: N = round(phi l_x l_y l_z / (pi/6)).
std::size_t grain_count(const SystemSpec& system);

// The state a run starts from when no file is given: the scene's explicit particles
// (no preparation), or a freshly prepared packing.
PreparedState initial_state(const Scene& scene, int threads = 1);
PreparedState prepare_packing(const Scene& scene, int threads = 1);

}  // namespace jammap
