// The scene: every input of a run as plain structs with defaults.
//
// Physics code reads these structs and nothing else; parsing and validation of
// the JSON form live in scene_json.{h,cpp}. Units: D = m = 1, time tau with
// k_n = 2e5 m/tau^2 in the paper's parameter set (docs/physics.md §1).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace jammap {

// How the tangential force is capped at the Coulomb limit.
enum class CoulombCap {
  total,    // |F_t| <= mu |F_n|, F_n including the dashpot (LAMMPS, Silbert)
  elastic,  // |F_t| <= mu k_n delta (elastic part only)
};

// What happens to the tangential spring when the contact frame turns.
enum class SpringRotation {
  project,          // u_t -= (u_t . n) n  (LAMMPS)
  project_rescale,  // project, then restore the length |u_t| had before
};

// What a Coulomb-capped contact does when its dashpot alone exceeds the cap while its
// spring is still zero (only at the initial force evaluation, and only with gamma_t > 0).
enum class FirstContact {
  cap,   // cap the dashpot force at mu |F_n| and store the spring that produces it
  zero,  // no tangential force, the spring stays zero (LAMMPS gran/hooke/history)
};

// One explicitly placed grain (examples, tests). Positions in D, velocities in D/tau.
struct ParticleSpec {
  std::array<double, 3> position{0, 0, 0};
  std::array<double, 3> velocity{0, 0, 0};
  std::array<double, 3> angular_velocity{0, 0, 0};
  // A fixed grain has infinite mass and never moves (LAMMPS' fix freeze): its moving
  // partners' reduced mass is their own mass. Velocities must then be zero.
  bool fixed = false;
  // Diameter in D (> 0). The mass is d^3 (the density that gives the D = 1 grain m = 1),
  // the moment of inertia m d^2 / 10.
  double diameter = 1;
};

// The diameters of a prepared packing (docs/scene.md, "Grain sizes").
enum class SizeDistribution {
  monodisperse,  // every grain D = 1 (the paper; the engine's fast path)
  bidisperse,    // small grains D = 1 and large ones D = size_ratio
};

struct SystemSpec {
  // Box edges l_x, l_y (periodic) and l_z. With plates, l_z is the gap between the
  // plates' surfaces (the planes touching the plate spheres' inner faces).
  std::array<double, 3> box{16, 16, 8};
  // Target volume fraction of mobile grains in l_x l_y l_z. Ignored when
  // `particles` is given.
  double phi = 0.62;
  std::uint64_t seed = 1;
  // Periodic in z as well (no plates; explicit particles only): LAMMPS' `boundary p p p`.
  bool periodic_z = false;
  // Grain sizes of a prepared packing. Bidisperse: a number fraction `small_fraction`
  // of grains has D = 1 (the unit of length stays the small grain, as in LAMMPS
  // inputs), the others D = size_ratio. Explicit particles give their own diameters.
  SizeDistribution size_distribution = SizeDistribution::monodisperse;
  double small_fraction = 0.5;  // number fraction of small grains, [0, 1]
  double size_ratio = 1.4;      // large / small diameter, >= 1
  // Explicit grains instead of a prepared packing (no preparation is done then).
  std::vector<ParticleSpec> particles;
};

// The largest and the smallest grain diameter of a scene, D (1 and 1 when monodisperse).
inline double largest_diameter(const SystemSpec& s) {
  if (!s.particles.empty()) {
    double d = 0;
    for (const ParticleSpec& p : s.particles) d = std::max(d, p.diameter);
    return d;
  }
  return s.size_distribution == SizeDistribution::bidisperse && s.small_fraction < 1 ? s.size_ratio : 1.0;
}
inline double smallest_diameter(const SystemSpec& s) {
  if (!s.particles.empty()) {
    double d = s.particles.front().diameter;
    for (const ParticleSpec& p : s.particles) d = std::min(d, p.diameter);
    return d;
  }
  return s.size_distribution == SizeDistribution::bidisperse && s.small_fraction == 0 ? s.size_ratio : 1.0;
}

struct ContactSpec {
  double k_n = 2e5;  // normal stiffness, m/tau^2
  double kt_over_kn = 2.0 / 7.0;
  double gamma_n = 50;  // normal damping per unit reduced mass, 1/tau
  double gamma_t = 0;   // tangential damping per unit reduced mass, 1/tau
  double mu = 0.8;      // Coulomb friction coefficient; 0 = frictionless law
  CoulombCap cap = CoulombCap::total;
  SpringRotation rotation = SpringRotation::project;
  // LAMMPS' limit_damping: the normal force is never attractive, max(0, k_n delta - gamma_n m_eff vn).
  bool limit_damping = false;
  FirstContact first_contact = FirstContact::cap;
};

// How the plate spheres are placed (docs/scene.md, "plates"). Either way they move
// as one rigid body and meet the grains through the same contact code.
enum class PlateConstruction {
  layer,    // one layer: random sequential addition in the plane, jittered by `roughness`
  packing,  // a slab of `thickness` cut from a random dense packing the engine makes (paper)
};

struct PlateSpec {
  bool enabled = true;
  PlateConstruction construction = PlateConstruction::layer;
  // layer: plate spheres (diameter D) are placed by random sequential addition in the
  // plate plane with this minimum centre distance, in D. Smaller = denser plate.
  double spacing = 0.85;
  // layer: centres are jittered normal to the plate uniformly in [-roughness/2, roughness/2].
  double roughness = 0.2;
  // packing: thickness of the slab of sphere centres cut from the packing, in D.
  double thickness = 1;
  // Mass of the top plate; <= 0 means the sum of its particles' masses (paper).
  double top_mass = 0;
};

struct PrepareSpec {
  double phi_initial = 0.1;  // volume fraction at which small grains are placed
  double t_grow = 10;        // time to inflate the grains to D, tau
  double drag = 5;           // viscous drag during preparation, 1/tau
  double ke_tol = 1e-12;     // relaxed when kinetic energy per grain < ke_tol, m D^2/tau^2
  double t_relax_max = 50;   // give up relaxing after this time, tau (recorded)
};

// The applied-stress protocols, one struct each with only the numbers it uses
// (sigma(t) in protocol.h; JSON names, defaults and ranges in io/scene_json.cpp).
struct NoStress {};  // "none": no plate stress, no plate stage work at all
struct ConstantStress {  // "constant": (sigma, 0)
  double sigma = 0.5;    // shear stress sigma_zx, m/(D tau^2)
};
struct StressRamp {  // "ramp": (min(sigma, rate t), 0)
  double sigma = 0.5;
  double rate = 0;  // d sigma / dt, m/(D tau^3)
};
struct StressCycle {  // "cycle": 0 -> sigma_max at `rate`, back to 0 at the same rate
  double sigma_max = 0;
  double rate = 0;
};
// How long a rotate run stays under sigma alone (protocol.settle, docs/scene.md):
// `time` exactly t_settle; `arrested` at least t_settle and then until the plate has
// stayed within `displacement` (x and y each) for `duration` (the arrest test of
// stop.rule "displacement", early_stop.h), at most until `max`. The rest of the
// schedule (ramp, hold, turns, the run's end) moves later by the extra settling time.
// 8 bytes: the protocol structs hold no padding (tests compare them byte for byte).
enum class SettleUntil : std::int64_t { time, arrested };
struct SettleSpec {
  SettleUntil until = SettleUntil::time;
  double max = 0;              // tau: latest end of the settle (0: t_settle); used by `arrested`
  double displacement = 1e-2;  // D: the band the plate must stay in
  double duration = 10;        // tau: for this long
};
struct RotatingStress {  // "rotate": sigma x + delta_sigma (cos theta, sin theta)
  double sigma = 0.5;
  double delta_sigma = 0;  // perturbation amplitude
  double t_settle = 0;     // time under sigma alone before delta_sigma, tau
  double t_ramp = 0;       // delta_sigma rises smoothly over this time (0 = a step), tau
  double t_hold = 0;       // time (from t = 0) at which theta starts turning, tau
  double period = 0;       // time for one turn of theta, tau
  double turns = 1;        // number of turns
  SettleSpec settle;       // how the settle under sigma alone ends
};
using ProtocolSpec = std::variant<NoStress, ConstantStress, StressRamp, StressCycle, RotatingStress>;

// Whether grains turn: `frozen` holds every angular velocity at zero (torques are
// computed but not integrated), as LAMMPS' fix nve does for spheres at rest.
enum class GrainRotation { free, frozen };

struct IntegrationSpec {
  // Time step, tau. If dt_over_tc > 0 it wins: dt = dt_over_tc * t_c.
  double dt = 1e-4;
  double dt_over_tc = 0;
  double skin = 0.2;  // Verlet skin, D
  GrainRotation grain_rotation = GrainRotation::free;
};

// How the early stop decides that the plate is arrested (early_stop.h).
enum class StopRule { displacement, velocity };

struct StopSpec {
  double t_max = 1;  // simulated time, tau
  // Stop early once the plate is arrested (after the protocol has finished):
  // `displacement`: x and y stay within jam_displacement for jam_duration;
  // `velocity`: the in-plane speed stays below jam_velocity for jam_duration.
  bool early = false;
  StopRule rule = StopRule::displacement;
  double jam_displacement = 1e-2;  // D: jamana classify's arrest-displacement
  double jam_velocity = 1e-5;      // D/tau
  double jam_duration = 10;        // tau: jamana classify's arrest-hold
};

struct OutputSpec {
  double series_interval = 0.01;   // tau between time-series rows
  double snapshot_interval = 0;    // tau between snapshots; 0 = only the final state
  double checkpoint_interval = 0;  // tau between checkpoints; 0 = none
};

struct Scene {
  std::string fidelity;  // "", "draft", "standard" or "paper" (already applied)
  SystemSpec system;
  ContactSpec contact;
  PlateSpec plates;
  PrepareSpec prepare;
  ProtocolSpec protocol = ConstantStress{};
  // Protocol numbers the scene gave that its protocol does not use (a protocol ignores
  // the numbers it does not list): no physics reads them; the effective scene echoes
  // them, as it lists every protocol number.
  std::map<std::string, double> unused_protocol_numbers;
  IntegrationSpec integration;
  StopSpec stop;
  OutputSpec output;
};

}  // namespace jammap
