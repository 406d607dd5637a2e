// The dynamic state of a slab: grains, the two rough plates, the box.
//
// Particle ids are global: grains [0, n_grains), bottom-plate spheres next, then
// top-plate spheres, then fixed grains. A fixed grain is a fixed sphere like the bottom
// plate's: its contacts go to the grain-bottom list, whose kernel takes the moving
// grain's mass as the reduced mass and reads no partner velocity. All positions live in one array so a pair kernel reads its
// partner's position the same way whatever the partner is; velocities, forces and
// torques exist for grains only (plate spheres move with their plate).
//
// Grains are stored in memory order, which the neighbour builder may change
// (spatial reordering, docs/architecture.md): `grain_id[k]` is the original id of
// the grain stored at k. Records (`to_record`) are written in original ids.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "state_record.h"
#include "vec3.h"

namespace jammap {

struct TopPlate {
  double mass = 0;
  PlateMotion motion;                 // unwrapped displacement (image + fraction) and velocity
  Vec3 drift_since_build;             // displacement since the last neighbour build
  std::array<double, 2> force{0, 0};  // total force on the plate (grains + applied), x, y
};

struct System {
  Triple box{16, 16, 8};
  bool periodic_z = false;  // periodic in z too (no plates): wrapped and imaged like x, y
  double grain_diameter = 1;
  double grain_mass = 1;
  double plate_diameter = 1;

  std::size_t n_grains = 0, n_bottom = 0, n_top = 0, n_fixed = 0;

  std::vector<Vec3> position;                                   // all particles (grains, bottom, top)
  std::vector<std::array<std::int32_t, 3>> image;               // grains: box periods wrapped away
  std::vector<Vec3> velocity, angular_velocity, force, torque;  // grains

  std::vector<std::uint32_t> grain_id;                          // grains: original id of the grain stored here

  // Sizes, only when the particles are not all D = 1 (empty: monodisperse, the fast
  // path, which reads grain_diameter and grain_mass instead). size[k] for every particle
  // k: a grain's diameter at full size, a plate sphere's plate_diameter, a fixed grain's
  // diameter; a grain's actual diameter is grain_diameter * size[k] (grain_diameter < 1
  // only while the preparation inflates). mass[k] = size[k]^3 for grains (the density
  // that gives the D = 1 grain m = 1), I = m d^2 / 10.
  std::vector<double> size;
  std::vector<double> mass;
  double largest_size = 1;          // of the grains
  double largest_partner_size = 1;  // of plate spheres and fixed grains

  std::vector<Vec3> top_reference;  // top-plate sphere positions at zero displacement
  TopPlate top;

  double grain_inertia() const { return 0.1 * grain_mass * grain_diameter * grain_diameter; }
  bool sized() const { return !size.empty(); }
  // Mass and moment of inertia of the grain stored at k, whatever the size handling.
  double mass_of(std::size_t k) const { return sized() ? mass[k] : grain_mass; }
  double inertia_of(std::size_t k) const {
    if (!sized()) return grain_inertia();
    const double d = grain_diameter * size[k];
    return 0.1 * mass[k] * d * d;
  }
  // Actual diameter of particle k (grain or not).
  double diameter_of(std::size_t k) const {
    if (k < n_grains) return sized() ? grain_diameter * size[k] : grain_diameter;
    return sized() ? size[k] : plate_diameter;
  }
  // The largest grain diameter now (grain_diameter itself when monodisperse).
  double largest_grain_diameter() const { return grain_diameter * largest_size; }
  // Gives the grains (and fixed grains) diameters at full size: size, mass and the
  // largest sizes from them; plate spheres get plate_diameter. Empty vectors (or all
  // D = 1) leave the system monodisperse.
  void set_sizes(const std::vector<double>& grain_sizes, const std::vector<double>& fixed_sizes);
  // largest_size and largest_partner_size from `size` (after size was restored as stored).
  void update_largest_sizes();
  std::size_t n_particles() const { return n_grains + n_bottom + n_top + n_fixed; }
  std::size_t bottom_begin() const { return n_grains; }
  std::size_t top_begin() const { return n_grains + n_bottom; }
  std::size_t fixed_begin() const { return n_grains + n_bottom + n_top; }
  bool has_plates() const { return n_bottom + n_top > 0; }

  // Top-plate sphere positions from the reference and the wrapped displacement.
  void place_top_plate();
  // Wrap grains into [0, l_x) x [0, l_y) (x [0, l_z) when periodic in z), counting
  // images, and re-place the top plate.
  void wrap_into_box();
  // Advance the top plate's displacement by v dt, keeping the fraction in [0, l).
  void move_top_plate(double dt);

  // Moves the grains into a new memory order: the grain at k becomes the one that
  // was at order[k]. Plate spheres keep their places.
  void permute_grains(const std::vector<std::uint32_t>& order);
  // The same system with the grains in original-id order (grain_id the identity).
  System in_original_order() const;

  static System from_record(const StateRecord& r);
  StateRecord to_record(std::int64_t step, double time) const;
  // A snapshot's record without its per-grain and plate arrays (box, periodic_z,
  // grain_diameter, step, time, top_mass, top): what a snapshot after the first needs
  // beside the four arrays of record_grain_array.
  StateRecord frame_header(std::int64_t step, double time) const;
  // Fills that one array of `record` (n_grains entries, original ids), exactly as
  // to_record does. position and image read both position and image.
  void record_grain_array(GrainArray array, StateRecord& record) const;
};

}  // namespace jammap
