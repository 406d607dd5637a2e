// A complete, I/O-neutral picture of the system at one instant: what a packing
// file, a run file's final snapshot and (later) a checkpoint hold, and what the
// engine can start from. Plain arrays so that the HDF5 layer needs no engine types.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace jammap {

using Triple = std::array<double, 3>;

// The top plate moves rigidly in x and y. Its displacement from the reference
// position is kept as whole periods plus a fraction in [0, l) so that positions
// stay near the origin however far the plate travels (docs/physics.md §4).
struct PlateMotion {
  std::array<std::int64_t, 2> image{0, 0};  // whole box periods travelled in x, y
  std::array<double, 2> frac{0, 0};         // remaining displacement, in [0, l_x), [0, l_y)
  std::array<double, 2> velocity{0, 0};     // D/tau

  // Unwrapped displacement (loses precision only in the returned double).
  double unwrapped(int axis, const Triple& box) const {
    return static_cast<double>(image[axis]) * box[axis] + frac[axis];
  }
};

struct StateRecord {
  Triple box{16, 16, 8};
  bool periodic_z = false;    // the box is periodic in z too (then it has no plates)
  double grain_diameter = 1;  // D; < 1 only during preparation
  std::int64_t step = 0;
  double time = 0;

  // Mobile grains, positions wrapped into [0, l_x) x [0, l_y) (and [0, l_z) when
  // periodic in z); image counts the wraps.
  std::vector<Triple> position;
  std::vector<std::array<std::int32_t, 3>> image;
  std::vector<Triple> velocity;
  std::vector<Triple> angular_velocity;
  // Per-grain diameters at full size (D), when the grains are not all D = 1; empty for
  // a monodisperse system (the fast path). Masses follow as d^3 (docs/scene.md).
  // During preparation the actual diameter is grain_diameter * diameter[i].
  std::vector<double> diameter;

  // Plates (empty when the scene has none). Bottom: fixed positions. Top: positions
  // at zero displacement; the actual position is reference + motion.
  std::vector<Triple> bottom_plate;
  std::vector<Triple> top_plate_reference;
  double top_mass = 0;
  PlateMotion top;

  // Fixed grains (infinite mass, never move; LAMMPS' fix freeze), diameter D (or their
  // fixed_diameter). Their
  // ids follow the top plate's: grains, bottom plate, top plate, fixed grains.
  std::vector<Triple> fixed_grains;
  // Their diameters when `diameter` is given (one per fixed grain); empty otherwise (D = 1).
  std::vector<double> fixed_diameter;
};

// The per-grain arrays of a snapshot's state, in the order a run file stores them. A
// state can be given one array at a time (System::record_grain_array), so that the
// whole record never exists beside the grains' own arrays (the last frame's peak
// memory, docs/architecture.md "Speed, fourth round").
enum class GrainArray { position, image, velocity, angular_velocity };
inline constexpr GrainArray kGrainArrays[] = {GrainArray::position, GrainArray::image, GrainArray::velocity,
                                              GrainArray::angular_velocity};

// One contact at a snapshot. Ids: grains 0..N-1, then bottom-plate particles,
// then top-plate particles, then fixed grains. Forces act on particle `i`.
struct ContactRecord {
  std::array<std::int64_t, 2> pair{0, 0};
  Triple normal_force{0, 0, 0};
  Triple tangential_force{0, 0, 0};
};

}  // namespace jammap
