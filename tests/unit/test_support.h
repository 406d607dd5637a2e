// Small systems built by hand for the engine's unit tests.
#pragma once

#include <vector>

#include "contact_law.h"
#include "prepare.h"
#include "protocol.h"
#include "scene.h"
#include "simulation.h"
#include "system.h"

namespace jammap::testing {

// Grains (no plates) in a periodic box; positions/velocities as given; diameters (masses
// d^3) when given, else all D = 1.
inline System free_grains(const Triple& box, const std::vector<Vec3>& pos, const std::vector<Vec3>& vel,
                          const std::vector<Vec3>& omega = {}, const std::vector<double>& diameters = {}) {
  StateRecord r;
  r.box = box;
  for (std::size_t i = 0; i < pos.size(); ++i) {
    r.position.push_back({pos[i].x, pos[i].y, pos[i].z});
    r.image.push_back({0, 0, 0});
    r.velocity.push_back({vel[i].x, vel[i].y, vel[i].z});
    const Vec3 w = i < omega.size() ? omega[i] : Vec3{};
    r.angular_velocity.push_back({w.x, w.y, w.z});
  }
  if (!diameters.empty()) r.diameter = diameters;
  return System::from_record(r);
}

inline ContactSpec paper_contact(double mu) {
  ContactSpec c;
  c.mu = mu;
  return c;
}

inline SimulationSettings settings_for(const ContactSpec& c, double dt, double skin = 0.2) {
  SimulationSettings s;
  s.law = make_contact_law(c);
  s.dt = dt;
  s.skin = skin;
  return s;
}

// A small slab between rough plates whose preparation takes about a second.
inline Scene small_slab(double phi, std::uint64_t seed, Triple box = {6, 6, 5}, double ke_tol = 1e-12) {
  Scene s;
  s.system.box = box;
  s.system.phi = phi;
  s.system.seed = seed;
  s.prepare.t_grow = 2;
  s.prepare.t_relax_max = 5;
  s.prepare.ke_tol = ke_tol;
  return s;
}

// A packing prepared in a hurry (1 tau of growth, at most 1 tau of relaxation).
inline StateRecord quick_packing(Triple box, double phi) {
  Scene scene;
  scene.system.box = box;
  scene.system.phi = phi;
  scene.prepare.t_grow = 1;
  scene.prepare.t_relax_max = 1;
  return prepare_packing(scene).state;
}

// Settings for a constant shear stress sigma on the top plate.
inline SimulationSettings shear_settings(const ContactSpec& c, double sigma, double dt = 1e-4, double drag = 0) {
  SimulationSettings s = settings_for(c, dt);
  s.applied_stress = make_stress_protocol(ConstantStress{sigma});
  s.drag = drag;
  return s;
}

}  // namespace jammap::testing
