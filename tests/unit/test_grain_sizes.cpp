// Grains of different sizes (docs/scene.md, "Grain sizes"): each pair's radii and
// reduced mass in the contact law, against the analytic two-body numbers of
// docs/physics.md §2 with m_eff = m_i m_j / (m_i + m_j), and the lever arms R_i, R_j.
#include <gtest/gtest.h>

#include <cmath>

#include "contact_numbers.h"
#include "scene_json.h"
#include "test_support.h"

namespace jammap {
namespace {

using testing::paper_contact;
using testing::settings_for;

// Grains of the given diameters (masses d^3) in a periodic box without plates.
System sized_grains(const Triple& box, const std::vector<Vec3>& pos, const std::vector<Vec3>& vel,
                    const std::vector<double>& diameters, const std::vector<Vec3>& omega = {}) {
  return testing::free_grains(box, pos, vel, omega, diameters);
}

// The collision integrated by hand in one dimension under the engine's scheme (velocity
// Verlet, the dashpot on the half-step velocity), as test_collision.cpp does for equal
// grains: `m_rel` = 1/m_i + 1/m_j is the relative acceleration per unit force.
double discrete_map_restitution(double gap0, double u0, double k_n, double gamma_n, double m_eff, double m_rel,
                                double dt, double t_end) {
  double gap = gap0, u = -u0, a = 0;
  for (double t = 0; t < t_end - dt / 2; t += dt) {
    const double u_half = u + 0.5 * dt * a;
    gap += u_half * dt;
    const double force = gap < 0 ? k_n * (-gap) - gamma_n * m_eff * u_half : 0.0;
    a = m_rel * force;
    u = u_half + 0.5 * dt * a;
  }
  return u / u0;
}

struct Collision {
  double restitution = 0, contact_time = 0, momentum_before = 0, momentum_after = 0;
};

// A small grain (D = 1, m = 1) and a large one (D = ratio, m = ratio^3) head-on along x
// at relative speed 1; the contact distance is (1 + ratio)/2.
Collision bidisperse_head_on(double ratio, double dt, double phase = 0.37) {
  const double sigma = 0.5 * (1 + ratio), gap0 = 0.01 + phase * dt;
  System sys = sized_grains({10, 10, 10}, {{3.0, 5, 5}, {3.0 + sigma + gap0, 5, 5}}, {{0.6, 0, 0}, {-0.4, 0, 0}},
                            {1.0, ratio});
  const double m1 = 1, m2 = ratio * ratio * ratio;
  Simulation sim(std::move(sys), settings_for(paper_contact(0.0), dt));
  auto gap = [&] { return (sim.system().position[1].x - sim.system().position[0].x) - sigma; };
  auto momentum = [&] { return m1 * sim.system().velocity[0].x + m2 * sim.system().velocity[1].x; };
  Collision c;
  c.momentum_before = momentum();
  double previous = gap(), t_start = -1, t_end = -1;
  while (sim.time() < 0.2) {
    sim.step();
    const double g = gap();
    if (t_start < 0 && g < 0) t_start = sim.time() - dt * g / (g - previous);
    if (t_start >= 0 && t_end < 0 && g >= 0) t_end = sim.time() - dt * g / (g - previous);
    previous = g;
  }
  c.restitution = sim.system().velocity[1].x - sim.system().velocity[0].x;
  c.contact_time = t_end - t_start;
  c.momentum_after = momentum();
  return c;
}

TEST(GrainSizes, BidisperseHeadOnMatchesReducedMassAnalytics) {
  const double ratio = 1.4, k_n = 2e5, gamma_n = 50;
  const double m2 = ratio * ratio * ratio, m_eff = m2 / (1 + m2);
  // t_c = pi / sqrt(k_n / m_eff - gamma_n^2 / 4) (docs/physics.md §2 with the pair's m_eff);
  // contact_numbers' collision_time takes the mass of equal grains, m = 2 m_eff.
  const double t_c = M_PI / std::sqrt(k_n / m_eff - 0.25 * gamma_n * gamma_n);
  ASSERT_NEAR(t_c, collision_time(k_n, gamma_n, 2 * m_eff), 1e-15);
  ASSERT_GT(t_c, 1.2 * collision_time(k_n, gamma_n));  // longer than two small grains': a mass that matters

  const Collision fine = bidisperse_head_on(ratio, 1e-5);
  EXPECT_NEAR(fine.restitution, std::exp(-0.5 * gamma_n * t_c), 3e-4);
  EXPECT_NEAR(fine.contact_time, t_c, 1e-3 * t_c);
  EXPECT_NEAR(fine.momentum_after, fine.momentum_before, 1e-12);

  // At the paper's step the scheme's own answer holds to round-off: m_eff = 1/2 (the
  // monodisperse one) instead of the pair's moves e by ~1e-2 and fails here.
  const double dt = 1e-4;
  const Collision coarse = bidisperse_head_on(ratio, dt);
  const double exact = discrete_map_restitution(0.01 + 0.37 * dt, 1.0, k_n, gamma_n, m_eff, 1 + 1 / m2, dt, 0.2);
  EXPECT_NEAR(coarse.restitution, exact, 1e-9);
  const double wrong = discrete_map_restitution(0.01 + 0.37 * dt, 1.0, k_n, gamma_n, 0.5, 1 + 1 / m2, dt, 0.2);
  ASSERT_GT(std::abs(wrong - exact), 1e-3);
}

// A small grain i (D = 1) touching a large one j (D = 2) along x, each spinning in turn
// about z: the contact point's velocity is -(R_i w_i + R_j w_j) x n, the tangential
// dashpot force -gamma_t m_eff v_t, and the torques -R_i n x F_t on i, -R_j n x F_t on j.
TEST(GrainSizes, LeverArmsAreEachGrainsRadius) {
  const double r_i = 0.5, r_j = 1.0, overlap = 1e-3, w = 2.0, gamma_t = 10;
  const double m_i = 1, m_j = 8, m_eff = m_i * m_j / (m_i + m_j);
  ContactSpec c = paper_contact(0.8);
  c.gamma_t = gamma_t;
  for (int spinning = 0; spinning < 2; ++spinning) {
    // i at +x of j: n (from j to i) = +x.
    const Vec3 xj{4, 5, 5}, xi{4 + r_i + r_j - overlap, 5, 5};
    std::vector<Vec3> omega{{0, 0, spinning == 0 ? w : 0.0}, {0, 0, spinning == 1 ? w : 0.0}};
    Simulation sim(sized_grains({10, 10, 10}, {xi, xj}, {{0, 0, 0}, {0, 0, 0}}, {2 * r_i, 2 * r_j}, omega),
                   settings_for(c, 1e-5));
    const System& s = sim.system();
    const double arm = spinning == 0 ? r_i : r_j;
    // (0, 0, arm w) x (1, 0, 0) = (0, arm w, 0): v_t = -(0, arm w, 0), F_t = gamma_t m_eff arm w y.
    const double ft = gamma_t * m_eff * arm * w;
    const double fn = c.k_n * overlap;
    ASSERT_LT(ft, c.mu * fn);  // below the Coulomb cap
    EXPECT_NEAR(s.force[0].x, fn, 1e-9 * fn);
    EXPECT_NEAR(s.force[0].y, ft, 1e-12 * ft);
    EXPECT_NEAR(s.force[1].y, -ft, 1e-12 * ft);
    // n x F_t = x x (ft y) = ft z: torque on i -R_i ft z, on j -R_j ft z.
    EXPECT_NEAR(s.torque[0].z, -r_i * ft, 1e-12 * ft);
    EXPECT_NEAR(s.torque[1].z, -r_j * ft, 1e-12 * ft);
    EXPECT_EQ(s.torque[0].x, 0.0);
    EXPECT_EQ(s.torque[0].y, 0.0);
  }
}

// An oblique frictional collision of a small and a large grain with spin. The lever arm
// is R (LAMMPS'), not the distance to the contact point, so the total angular momentum
// changes at the rate r_ij x F - (R_i + R_j) n x F_t = -delta n x F_t: the test sums that
// from the contacts and compares. Lever arms of 1/2 (the monodisperse ones) would add
// (R_i + R_j - 1) n x F_t, about 200 times as much here, and the moments of inertia
// from the wrong diameter would break it likewise.
TEST(GrainSizes, ObliqueFrictionalCollisionAngularMomentum) {
  const double d_i = 1, d_j = 1.4, dt = 1e-5;
  const double m_i = 1, m_j = d_j * d_j * d_j;
  const double I_i = 0.1 * m_i * d_i * d_i, I_j = 0.1 * m_j * d_j * d_j;
  ContactSpec c = paper_contact(0.5);
  c.gamma_t = 20;
  Simulation sim(sized_grains({10, 10, 10}, {{3, 5, 5}, {4.22, 5.5, 5.1}}, {{1, 0, 0}, {-0.2, 0, 0}}, {d_i, d_j},
                              {{0, 3, -5}, {1, 0, 2}}),
                 settings_for(c, dt));
  auto angular_momentum = [&] {
    const System& s = sim.system();
    Vec3 l;
    const double m[2] = {m_i, m_j}, inertia[2] = {I_i, I_j};
    for (int k = 0; k < 2; ++k) l += m[k] * cross(s.position[k], s.velocity[k]) + inertia[k] * s.angular_velocity[k];
    return l;
  };
  const Vec3 before = angular_momentum();
  Vec3 predicted;  // sum over steps of dt (-delta n x F_t)
  int touching_steps = 0;
  std::vector<ContactRecord> records;
  while (sim.time() < 0.3) {  // they touch at t ~ 0.11 for ~ t_c
    records.clear();
    sim.step(true, &records);
    for (const ContactRecord& r : records) {
      const System& s = sim.system();
      const Vec3 rij = s.position[0] - s.position[1];
      const double dist = std::sqrt(norm2(rij));
      const Vec3 n = (1.0 / dist) * rij, ft{r.tangential_force[0], r.tangential_force[1], r.tangential_force[2]};
      predicted += (-dt * (0.5 * (d_i + d_j) - dist)) * cross(n, ft);
      ++touching_steps;
    }
  }
  ASSERT_GT(touching_steps, 100);  // they did collide
  const Vec3 change = angular_momentum() - before;
  EXPECT_GT(std::sqrt(norm2(sim.system().angular_velocity[0] - Vec3{0, 3, -5})), 0.1);  // friction acted
  ASSERT_GT(std::sqrt(norm2(predicted)), 1e-6);
  EXPECT_LT(std::sqrt(norm2(change - predicted)), 1e-3 * std::sqrt(norm2(predicted)))
      << "change " << change.x << " " << change.y << " " << change.z << ", predicted " << predicted.x << " "
      << predicted.y << " " << predicted.z;
}

// A bidisperse packing: N from phi with each grain's volume, round(f N) small grains,
// phi counted with each grain's volume, and no overlap beyond a small fraction of D.
TEST(GrainSizes, BidispersePreparationReachesTargetPhi) {
  Scene scene = testing::small_slab(0.58, 3);
  scene.system.size_distribution = SizeDistribution::bidisperse;
  scene.system.small_fraction = 0.5;
  scene.system.size_ratio = 1.4;
  const std::size_t n = grain_count(scene.system);
  const double v = scene.system.box[0] * scene.system.box[1] * scene.system.box[2];
  EXPECT_EQ(n, static_cast<std::size_t>(std::llround(0.58 * v / ((M_PI / 6) * (0.5 + 0.5 * 1.4 * 1.4 * 1.4)))));
  const PreparedState p = prepare_packing(scene);
  ASSERT_EQ(p.state.diameter.size(), n);
  std::size_t small = 0;
  double volume = 0;
  for (double d : p.state.diameter) {
    ASSERT_TRUE(d == 1.0 || d == 1.4);
    small += d == 1.0;
    volume += (M_PI / 6) * d * d * d;
  }
  EXPECT_EQ(small, static_cast<std::size_t>(std::llround(0.5 * static_cast<double>(n))));
  EXPECT_NEAR(p.summary.phi, volume / v, 1e-15);
  EXPECT_NEAR(p.summary.phi, 0.58, 0.5 * (M_PI / 6) * 1.4 * 1.4 * 1.4 / v);  // within half a large grain
  EXPECT_LT(p.summary.max_overlap_estimate, 0.05);
  // Every pair apart by at least its contact distance less that overlap.
  const System s = System::from_record(p.state);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      Vec3 r = s.position[i] - s.position[j];
      r.x -= s.box[0] * std::round(r.x / s.box[0]);
      r.y -= s.box[1] * std::round(r.y / s.box[1]);
      ASSERT_GT(std::sqrt(norm2(r)), 0.5 * (p.state.diameter[i] + p.state.diameter[j]) - 0.06);
    }
}

// Monodisperse scenes stay on the fast path: no per-grain sizes anywhere.
TEST(GrainSizes, MonodisperseHasNoSizes) {
  const PreparedState p = prepare_packing(testing::small_slab(0.55, 2));
  EXPECT_TRUE(p.state.diameter.empty());
  EXPECT_FALSE(System::from_record(p.state).sized());
  // All-D = 1 explicit diameters are monodisperse too.
  StateRecord r = p.state;
  r.diameter.assign(r.position.size(), 1.0);
  EXPECT_FALSE(System::from_record(r).sized());
}

std::string error_of(const nlohmann::json& scene) {
  try {
    scene_from_json(scene);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(GrainSizes, BadSizesNameTheirField) {
  using nlohmann::json;
  const json two = json::array({{{"position", {2, 3, 3}}}, {{"position", {4, 3, 3}}, {"diameter", 0}}});
  const json bad_diameter = {{"system", {{"box", {8, 8, 8}}, {"particles", two}}}, {"plates", {{"enabled", false}}},
                            {"protocol", {{"type", "none"}}}};
  EXPECT_EQ(error_of(bad_diameter).rfind("system.particles[1].diameter: expected a number > 0, got 0", 0), 0u)
      << error_of(bad_diameter);
  json negative = bad_diameter;
  negative["system"]["particles"][1]["diameter"] = -1.5;
  EXPECT_EQ(error_of(negative).rfind("system.particles[1].diameter: expected a number > 0", 0), 0u);
  const json ratio = {{"system", {{"size_distribution", "bidisperse"}, {"size_ratio", 0.9}}}};
  EXPECT_EQ(error_of(ratio).rfind("system.size_ratio: expected a number in [1, 10], got 0.9", 0), 0u) << error_of(ratio);
  const json fraction = {{"system", {{"size_distribution", "bidisperse"}, {"small_fraction", 1.2}}}};
  EXPECT_EQ(error_of(fraction).rfind("system.small_fraction: expected a number in [0, 1], got 1.2", 0), 0u)
      << error_of(fraction);
  json below = fraction;
  below["system"]["small_fraction"] = -0.1;
  EXPECT_EQ(error_of(below).rfind("system.small_fraction: expected a number in [0, 1]", 0), 0u);
  const json name = {{"system", {{"size_distribution", "polydisperse"}}}};
  EXPECT_EQ(error_of(name).rfind("system.size_distribution: expected one of \"monodisperse\", \"bidisperse\"", 0), 0u)
      << error_of(name);
  // Explicit grains carry their diameters; a distribution beside them is refused.
  json both = bad_diameter;
  both["system"]["particles"][1]["diameter"] = 1.4;
  both["system"]["size_distribution"] = "bidisperse";
  EXPECT_EQ(error_of(both).rfind("system.size_distribution: expected \"monodisperse\" with system.particles", 0), 0u)
      << error_of(both);
  // Large grains overlapping by more than half their mean diameter.
  json deep = bad_diameter;
  deep["system"]["particles"][0]["diameter"] = 2;
  deep["system"]["particles"][1]["diameter"] = 2;
  deep["system"]["particles"][1]["position"] = {2.9, 3, 3};
  EXPECT_EQ(error_of(deep).rfind("system.particles[1].position: expected a centre at least", 0), 0u) << error_of(deep);
  // A large fixed grain must clear the plates by its own radius.
  const json fixed_big = {{"system", {{"box", {8, 8, 8}},
                                      {"particles", json::array({{{"position", {2, 3, 0.8}}, {"fixed", true},
                                                                  {"diameter", 2}}})}}},
                          {"protocol", {{"type", "none"}}}};
  EXPECT_EQ(error_of(fixed_big).rfind("system.particles[0].position[2]: expected a number in [1, 7] (a fixed grain clear of the plates)", 0), 0u)
      << error_of(fixed_big);
  // A valid sized scene round-trips through the effective scene.
  json good = bad_diameter;
  good["system"]["particles"][1]["diameter"] = 1.4;
  const Scene s = scene_from_json(good);
  EXPECT_EQ(s.system.particles[1].diameter, 1.4);
  EXPECT_EQ(scene_from_json(scene_to_json(s)).system.particles[1].diameter, 1.4);
  const Scene b = scene_from_json({{"system", {{"size_distribution", "bidisperse"}, {"size_ratio", 1.4}}}});
  EXPECT_EQ(scene_to_json(b)["system"]["size_ratio"], 1.4);
  EXPECT_FALSE(scene_to_json(scene_from_json(json::object()))["system"].contains("size_distribution"));
}

}  // namespace
}  // namespace jammap
