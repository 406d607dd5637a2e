// What the time series records at an observed step: plain numbers, no I/O. The run
// file writes every field as its own H5MD time-dependent element (its table of
// fields is io/run_file_layout.h); the engine computes them here, from the state and
// what the pair loop observed, outside the integrator.
#pragma once

#include <array>
#include <cstdint>

namespace jammap {

class Simulation;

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

// The series row of the simulation's current state; valid after a step with
// observe = true (or a measure()).
SeriesRow series_row(const Simulation& sim);

}  // namespace jammap
