#include "observables.h"

#include "simulation.h"

namespace jammap {

SeriesRow series_row(const Simulation& sim) {
  const System& s = sim.stored_system();
  const StepObservation& o = sim.last_observation();
  SeriesRow row;
  row.step = sim.step_count();
  row.time = sim.time();
  const double area = s.box[0] * s.box[1];
  for (int a = 0; a < 2; ++a) {
    row.plate_position[a] = s.top.motion.unwrapped(a, s.box);
    row.plate_velocity[a] = s.top.motion.velocity[a];
    row.applied_stress[a] = o.applied_stress[a];
  }
  row.top_wall_stress = {o.top_force.x / area, o.top_force.y / area};
  row.bottom_wall_stress = {o.bottom_force.x / area, o.bottom_force.y / area};
  row.kinetic_energy = sim.kinetic_energy();
  row.elastic_energy = o.elastic_energy;
  row.mean_contact_number = s.n_grains
                                ? static_cast<double>(2 * o.contacts_grain_grain + o.contacts_bottom + o.contacts_top) /
                                      static_cast<double>(s.n_grains)
                                : 0.0;
  // Virial plus the kinetic part sum_i m v_a v_b, over the box volume.
  const double volume = area * s.box[2];
  for (int a = 0; a < 9; ++a) row.stress[a] = o.virial[a];
  for (std::size_t i = 0; i < s.n_grains; ++i) {
    const Vec3& v = s.velocity[i];
    const double va[3] = {v.x, v.y, v.z};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) row.stress[3 * a + b] += s.mass_of(i) * va[a] * va[b];
  }
  for (double& x : row.stress) x /= volume;
  return row;
}

}  // namespace jammap
