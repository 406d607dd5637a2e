// Plates cut from a disordered packing, as the paper builds them ("disordered
// collections of particles that move as a rigid object"): the engine prepares a random
// dense packing of its own, periodic in x and y like the box, and cuts one slab of
// sphere centres for each plate. Only where the plate spheres are placed differs from
// the layer construction (plates.h); the step treats them alike.
#pragma once

#include <cstdint>
#include <vector>

#include "scene.h"
#include "vec3.h"

namespace jammap {

// The recipe of the packing the plates are cut from. It depends on the scene only
// through the seed, l_x, l_y and plates.thickness, so every fidelity preset of a scene
// gets the same plates.
// 0.63 was measured over-compressed (plate spheres overlapping by up to 7e-3 D, slab phi
// up to 0.67); at 0.62 between rough walls the bulk is 0.63-0.64, overlaps <= 3e-3 D.
inline constexpr double kPlatePackingPhi = 0.62;
inline constexpr double kPlatePackingMargin = 2;  // D between a slab and the packing's own walls (layering)
inline constexpr double kPlatePackingSeparation = 1;  // D between the two slabs
inline constexpr std::uint64_t kPlatePackingSeedPurpose = 0x706c61746573;  // "plates"

// The scene of that packing: box l_x x l_y x (2 margin + 2 thickness + separation)
// between rough layer plates (roughness 1), frictionless, draft contact stiffness,
// dt = t_c/25, seed derived from the scene's.
Scene plate_packing_scene(const Scene& scene);

struct PlatePair {
  std::vector<Vec3> bottom, top;  // sphere centres in the scene's frame
};

// The two slabs of plate_packing_scene's packing (prepared single-threaded, so the
// plates do not depend on --threads), moved so that the bottom plate's centres lie in
// [-D/2 - thickness, -D/2) and the top plate's in [l_z + D/2, l_z + D/2 + thickness):
// the planes z = 0 and z = l_z touch the inner faces of the outermost spheres. Throws
// std::invalid_argument naming plates.thickness when a slab has a vertical channel a
// grain could fall through.
PlatePair cut_plates_from_packing(const Scene& scene);

// The largest distance, in the plane, from a point of the periodic l_x x l_y plane to
// the nearest plate centre (sampled on a grid of step `step`). At >= D a grain centred
// there passes the plate without touching it.
double widest_vertical_channel(const std::vector<Vec3>& plate, double lx, double ly, double step = 0.02);

}  // namespace jammap
