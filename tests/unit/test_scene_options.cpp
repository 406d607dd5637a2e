// The scene options a DEM user carries over from LAMMPS (issue 18): fixed grains,
// limit_damping, the first-contact rule, frozen rotation, a box periodic in z. Each
// against an analytic value or an independent integration of the same equations; the
// LAMMPS comparison of the same options is tests/lammps/lammps_unit_test.py.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "checkpoint.h"
#include "scene_json.h"
#include "test_support.h"

namespace jammap {
namespace {

using nlohmann::json;

// A simulation of an explicit-particle scene, set up as `jamsim run` does.
Simulation simulation_of(const Scene& scene) {
  SimulationSettings s;
  s.law = make_contact_law(scene.contact);
  s.dt = scene.integration.dt;
  s.skin = scene.integration.skin;
  s.rotation_frozen = scene.integration.grain_rotation == GrainRotation::frozen;
  return Simulation(System::from_record(initial_state(scene).state), s);
}

// One dimension, the engine's scheme (velocity Verlet, dashpot on the half-step
// velocity): the relative coordinate of a head-on pair; `m_rel` is the relative
// acceleration per unit force (2 for two unit masses, 1 against a fixed body) and
// `limit` clamps the normal force at zero (limit_damping). Returns v_after / v_before.
// The engine's answer must equal it to round-off (1e-9: the 3-D positions near 5 D
// carry ~1e-15 each step, as in test_collision's HeadOnCollision).
double discrete_restitution(double gap0, double k_n, double gamma_n, double m_eff, double m_rel, bool limit,
                            double dt, double t_end) {
  double gap = gap0, u = -1, a = 0;
  for (double t = 0; t < t_end - dt / 2; t += dt) {
    const double u_half = u + 0.5 * dt * a;
    gap += u_half * dt;
    double force = gap < 0 ? k_n * (-gap) - gamma_n * m_eff * u_half : 0.0;
    if (limit && force < 0) force = 0;
    a = m_rel * force;
    u = u_half + 0.5 * dt * a;
  }
  return u;
}

json head_on_scene(bool second_fixed, bool limit_damping, double gap0) {
  // Grain 0 moves at +1 towards grain 1 (fixed, or moving at 0 so the relative speed is 1).
  return {{"system",
           {{"box", {10, 10, 10}},
            {"particles",
             {{{"position", {4.0, 5, 5}}, {"velocity", {1.0, 0, 0}}},
              {{"position", {5.0 + gap0, 5, 5}}, {"fixed", second_fixed}}}}}},
          {"contact", {{"mu", 0}, {"limit_damping", limit_damping}}},
          {"plates", false},
          {"protocol", {{"type", "none"}}},
          {"integration", {{"dt", 1e-4}}}};
}

// Velocity of the moving grain after a head-on collision, and where the other one ended.
struct HeadOn {
  double restitution;
  std::array<double, 3> other_position;
  std::size_t grains;
};

HeadOn head_on(bool second_fixed, bool limit_damping, double gap0) {
  Simulation sim = simulation_of(scene_from_json(head_on_scene(second_fixed, limit_damping, gap0)));
  while (sim.time() < 0.1) sim.step();
  const System& s = sim.system();
  const double v_rel = s.n_grains == 2 ? s.velocity[0].x - s.velocity[1].x : s.velocity[0].x;
  const StateRecord r = s.to_record(0, 0);
  const Triple other = second_fixed ? r.fixed_grains.at(0) : r.position.at(1);
  return {-v_rel, other, s.n_grains};
}

TEST(FixedGrain, CollisionUsesTheMovingGrainsMassAndTheFixedOneStays) {
  const double gap0 = 0.01 + 0.37e-4;
  const HeadOn r = head_on(true, false, gap0);
  EXPECT_EQ(r.grains, 1u);  // the fixed grain is not a mobile grain
  EXPECT_EQ(r.other_position, (std::array<double, 3>{5.0 + gap0, 5, 5}));  // never moved, bit for bit
  // Against a body of infinite mass: m_eff = m = 1, relative acceleration F/m. The
  // scheme's own answer to round-off, and the analytic e = exp(-gamma t_c/2) with
  // t_c = pi / sqrt(k/m - gamma^2/4) to the dt = 1e-4 discretisation (docs/physics.md §2).
  EXPECT_NEAR(r.restitution, discrete_restitution(gap0, 2e5, 50, 1.0, 1.0, false, 1e-4, 0.1), 1e-9);
  const double t_c = M_PI / std::sqrt(2e5 / 1.0 - 50.0 * 50.0 / 4);
  EXPECT_NEAR(r.restitution, std::exp(-25 * t_c), 0.003);
  // With the reduced mass of two mobile grains (m/2) the same scheme gives another
  // restitution, far outside the tolerance above.
  EXPECT_GT(std::abs(r.restitution - discrete_restitution(gap0, 2e5, 50, 0.5, 1.0, false, 1e-4, 0.1)), 1e-3);
}

TEST(LimitDamping, NormalForceIsNeverAttractive) {
  const LimitedSpringDashpot limited{2e5, 50};
  const NormalSpringDashpot plain{2e5, 50};
  // Separating fast with little overlap: the dashpot would pull.
  EXPECT_LT(plain.magnitude(1e-5, 1.0, 0.5), 0);
  EXPECT_EQ(limited.magnitude(1e-5, 1.0, 0.5), 0.0);
  EXPECT_EQ(limited.magnitude(1e-3, -1.0, 0.5), plain.magnitude(1e-3, -1.0, 0.5));
  EXPECT_TRUE(std::isnan(limited.magnitude(NAN, 0, 0.5)));  // a failure still propagates
}

TEST(LimitDamping, CollisionMatchesTheClampedScheme) {
  const double gap0 = 0.01 + 0.37e-4;
  const HeadOn with = head_on(false, true, gap0), without = head_on(false, false, gap0);
  EXPECT_NEAR(with.restitution, discrete_restitution(gap0, 2e5, 50, 0.5, 2.0, true, 1e-4, 0.1), 1e-9);
  EXPECT_NEAR(without.restitution, discrete_restitution(gap0, 2e5, 50, 0.5, 2.0, false, 1e-4, 0.1), 1e-9);
  // Without the pull at the end of the contact the grains leave faster.
  EXPECT_GT(with.restitution, without.restitution + 1e-4);
}

TEST(FirstContact, ZeroRuleGivesNoForceToAFreshContactAndCapsAnOldOne) {
  using Lammps = CoulombSpring<CoulombCap::total, SpringRotation::project, FirstContact::zero>;
  using Capping = CoulombSpring<CoulombCap::total, SpringRotation::project>;
  Lammps zero;
  Capping cap;
  zero.gamma_t = cap.gamma_t = 25;
  zero.mu = cap.mu = 0.5;
  const Vec3 vt{10, 0, 0};  // dashpot 25 * 0.5 * 10 = 125 > mu F_n = 50
  Vec3 u0{}, u1{};
  const Vec3 f_zero = zero.force(u0, vt, 0.5, 100, 100);
  const Vec3 f_cap = cap.force(u1, vt, 0.5, 100, 100);
  EXPECT_EQ(f_zero, Vec3{});
  EXPECT_EQ(u0, Vec3{});                    // the spring stays at zero
  EXPECT_NEAR(norm2(f_cap), 50.0 * 50.0, 1e-9);  // capped at mu F_n
  EXPECT_NE(u1, Vec3{});                    // and a spring stored for it
  // A contact with a spring is capped the same way by both rules, bit for bit.
  Vec3 a{1e-4, 2e-4, 0}, b = a;
  EXPECT_EQ(zero.force(a, vt, 0.5, 100, 100), cap.force(b, vt, 0.5, 100, 100));
  EXPECT_EQ(a, b);
}

TEST(FrozenRotation, GrainsNeverTurnButStillFeelFriction) {
  // An oblique frictional collision: free grains spin up, frozen ones do not.
  auto scene = [](const char* rotation) {
    return scene_from_json({{"system",
                             {{"box", {10, 10, 10}},
                              {"particles",
                               {{{"position", {4.0, 5, 5}}, {"velocity", {1.0, 0.5, 0}}},
                                {{"position", {5.01, 5.3, 5}}, {"velocity", {-1.0, -0.5, 0}}}}}}},
                            {"contact", {{"mu", 0.5}}},
                            {"plates", false},
                            {"protocol", {{"type", "none"}}},
                            {"integration", {{"dt", 1e-4}, {"grain_rotation", rotation}}}});
  };
  Simulation free = simulation_of(scene("free")), frozen = simulation_of(scene("frozen"));
  double max_torque = 0;
  for (int k = 0; k < 1000; ++k) {
    free.step();
    frozen.step();
    max_torque = std::max(max_torque, norm2(frozen.system().torque[0]));
    ASSERT_EQ(frozen.system().angular_velocity[0], Vec3{});
    ASSERT_EQ(frozen.system().angular_velocity[1], Vec3{});
  }
  EXPECT_GT(max_torque, 0);  // friction acted, and was not allowed to turn them
  EXPECT_GT(norm2(free.system().angular_velocity[0]), 1e-6);
  // Frozen grains keep all of the friction in translation: their paths differ.
  EXPECT_NE(free.system().velocity[0], frozen.system().velocity[0]);
  // Linear momentum is conserved either way.
  const Vec3 p = frozen.system().velocity[0] + frozen.system().velocity[1];
  EXPECT_NEAR(p.x, 0, 1e-12);
  EXPECT_NEAR(p.y, 0, 1e-12);
}

TEST(PeriodicZ, ACollisionAcrossTheZFaceIsTheCollisionInsideTheBox) {
  // The same head-on pair along z, once in the middle of the box and once straddling
  // the z = 0 face of a box periodic in z: the same restitution to round-off.
  auto run = [](double z0, double z1) {
    Scene s = scene_from_json({{"system",
                                {{"box", {4, 4, 4}},
                                 {"periodic_z", true},
                                 {"particles",
                                  {{{"position", {2.0, 2, z0}}, {"velocity", {0, 0, 0.5}}},
                                   {{"position", {2.0, 2, z1}}, {"velocity", {0, 0, -0.5}}}}}}},
                               {"contact", {{"mu", 0.5}}},
                               {"plates", false},
                               {"protocol", {{"type", "none"}}},
                               {"integration", {{"dt", 1e-4}}}});
    Simulation sim = simulation_of(s);
    while (sim.time() < 0.1) sim.step();
    return sim.system().velocity[1].z - sim.system().velocity[0].z;
  };
  const double gap = 0.01 + 0.37e-4;
  const double inside = run(1.0, 2.0 + gap);
  const double across = run(3.6, 0.6 + gap);  // 3.6 + 1 + gap = 4.6 + gap, i.e. 0.6 + gap
  EXPECT_GT(inside, 0.8);                     // they bounced
  EXPECT_NEAR(across, inside, 1e-12);
  // Without periodicity in z the pair across the face never meets.
}

// Bad input: one line naming the field.
std::string error_of(const json& j) {
  try {
    scene_from_json(j);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SceneOptions, BadInputNamesTheField) {
  const json one = {{{"position", {1.0, 1, 1}}}};
  EXPECT_EQ(error_of({{"system", {{"periodic_z", true}, {"particles", one}}}})
                .rfind("system.periodic_z: expected false with plates enabled", 0),
            0u);
  EXPECT_EQ(error_of({{"system", {{"periodic_z", true}}}, {"plates", false}})
                .rfind("system.periodic_z: expected false without system.particles", 0),
            0u);
  EXPECT_EQ(error_of({{"contact", {{"limit_damping", true}, {"cap", "elastic"}}}})
                .rfind("contact.limit_damping: expected false with contact.cap \"elastic\"", 0),
            0u);
  EXPECT_EQ(error_of({{"contact", {{"first_contact", "zero"}, {"rotation", "project_rescale"}}}})
                .rfind("contact.first_contact: expected \"cap\" with contact.rotation \"project_rescale\"", 0),
            0u);
  EXPECT_EQ(error_of({{"contact", {{"first_contact", "lammps"}}}}).rfind("contact.first_contact: expected one of", 0),
            0u);
  EXPECT_EQ(error_of({{"contact", {{"limit_damping", 1}}}}).rfind("contact.limit_damping: expected", 0), 0u);
  EXPECT_EQ(error_of({{"system", {{"particles", {{{"position", {1.0, 1, 1}}, {"velocity", {1, 0, 0}}, {"fixed", true}}}}}},
                      {"plates", false}})
                .rfind("system.particles[0].velocity: expected [0, 0, 0] for a fixed grain", 0),
            0u);
  // Inside the bottom plate (centre closer than D/2 to its surface).
  EXPECT_EQ(error_of({{"system", {{"particles", {{{"position", {1.0, 1, 0.3}}, {"fixed", true}}}}}}})
                .rfind("system.particles[0].position[2]: expected a number in [0.5, 7.5] (a fixed grain clear of the plates)", 0),
            0u);
  EXPECT_EQ(error_of({{"system", {{"particles", {{{"position", {1.0, 1, 1}}, {"angular_velocity", {0, 0, 1}}}}}}},
                      {"integration", {{"grain_rotation", "frozen"}}}})
                .rfind("system.particles[0].angular_velocity: expected [0, 0, 0] with integration.grain_rotation", 0),
            0u);
  EXPECT_EQ(error_of({{"integration", {{"grain_rotation", "stuck"}}}}).rfind("integration.grain_rotation: expected one of", 0),
            0u);
  // Every message is one line.
  EXPECT_EQ(error_of({{"system", {{"periodic_z", true}, {"particles", one}}}}).find('\n'), std::string::npos);
}

TEST(SceneOptions, EffectiveSceneRoundTripsTheNewFields) {
  const Scene s = scene_from_json({{"system", {{"box", {4, 4, 4}}, {"periodic_z", true}, {"particles",
                                    {{{"position", {1.0, 1, 1}}, {"fixed", true}}, {{"position", {2.5, 1, 1}}}}}}},
                                   {"plates", false},
                                   {"contact", {{"limit_damping", true}, {"first_contact", "zero"}, {"gamma_t", 25}}},
                                   {"integration", {{"grain_rotation", "frozen"}}}});
  const Scene back = scene_from_json(scene_to_json(s));
  EXPECT_TRUE(back.system.periodic_z);
  EXPECT_TRUE(back.system.particles[0].fixed);
  EXPECT_FALSE(back.system.particles[1].fixed);
  EXPECT_TRUE(back.contact.limit_damping);
  EXPECT_EQ(back.contact.first_contact, FirstContact::zero);
  EXPECT_EQ(back.integration.grain_rotation, GrainRotation::frozen);
  EXPECT_EQ(scene_to_json(back), scene_to_json(s));
}

}  // namespace
}  // namespace jammap

namespace jammap {
namespace {

// A resumed run of a box periodic in z with fixed grains is bitwise the uninterrupted
// one: the checkpoint keeps the z shifts of the pairs and the fixed grains.
TEST(SceneOptions, PeriodicBoxWithFixedGrainsResumesBitwise) {
  json particles = json::array();
  for (int i = 0; i < 27; ++i) {
    const double x = 0.2 + 1.05 * (i % 3), y = 0.3 + 1.05 * ((i / 3) % 3), z = 0.1 + 1.05 * (i / 9);
    json p = {{"position", {x, y, z}}};
    if (i % 7 == 0) p["fixed"] = true;
    else p["velocity"] = {0.3 * std::sin(i), 0.3 * std::cos(i), 0.5 * std::sin(2.0 * i)};
    particles.push_back(p);
  }
  const Scene scene = scene_from_json({{"system", {{"box", {3.15, 3.15, 3.15}}, {"periodic_z", true}, {"particles", particles}}},
                                       {"plates", false},
                                       {"contact", {{"mu", 0.5}, {"gamma_t", 25}, {"first_contact", "zero"}, {"limit_damping", true}}},
                                       {"protocol", {{"type", "none"}}},
                                       {"integration", {{"dt", 1e-4}}}});
  Simulation straight = simulation_of(scene);
  for (int k = 0; k < 3000; ++k) straight.step();
  Simulation first = simulation_of(scene);
  for (int k = 0; k < 1700; ++k) first.step();
  const std::string path = (std::filesystem::temp_directory_path() / "jammap_periodic_fixed.state.h5").string();
  write_checkpoint(path, Checkpoint{first.state(), RunProgress{}, {{"scene", 1}}, {{"source", "test"}}, {1, 2, 3}});
  Checkpoint back = read_checkpoint(path);
  std::filesystem::remove(path);
  EXPECT_TRUE(back.simulation.system.periodic_z);
  EXPECT_EQ(back.simulation.system.n_fixed, 4u);
  EXPECT_FALSE(back.simulation.lists.grain_grain.image_z.empty());
  SimulationSettings settings = first.settings();
  Simulation resumed(std::move(back.simulation), settings);
  for (int k = 0; k < 1300; ++k) resumed.step();
  const System &a = straight.system(), &b = resumed.system();
  ASSERT_EQ(a.n_grains, 23u);
  EXPECT_GT(straight.neighbour_builds(), 1u);  // the grains crossed the z faces and were rebuilt
  for (std::size_t i = 0; i < a.n_grains; ++i) {
    ASSERT_EQ(a.position[i], b.position[i]) << i;
    ASSERT_EQ(a.velocity[i], b.velocity[i]) << i;
    ASSERT_EQ(a.angular_velocity[i], b.angular_velocity[i]) << i;
  }
  EXPECT_EQ(a.to_record(0, 0).fixed_grains, b.to_record(0, 0).fixed_grains);
}

}  // namespace
}  // namespace jammap
