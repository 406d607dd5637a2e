// Rough plates: a disordered layer of spheres of diameter D that moves as one body.
#pragma once

#include <vector>

#include "random.h"
#include "scene.h"
#include "vec3.h"

namespace jammap {

// Sphere centres of one plate, by random sequential addition in the periodic
// l_x x l_y plane with minimum in-plane distance `spacing`, run to saturation, and
// jittered normal to the plate by +-roughness/2 around `z_centre`.
std::vector<Vec3> make_rough_plate(const PlateSpec& spec, double lx, double ly, double z_centre, Random& random);

}  // namespace jammap
