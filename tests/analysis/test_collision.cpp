// The contact and static levels of the accuracy study: `jamana collision` on synthetic
// pairs and on real engine collisions, and the force balance of `jamana contacts`.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "collision.h"
#include "contact_numbers.h"
#include "force_balance.h"
#include "input_error.h"
#include "jamana_cli.h"

namespace jammap::analysis {
namespace {

StateRecord pairs(const std::vector<Triple>& x, const std::vector<Triple>& v, const std::vector<Triple>& w = {}) {
  StateRecord s;
  s.position = x;
  s.velocity = v;
  s.angular_velocity = w.empty() ? std::vector<Triple>(x.size(), Triple{0, 0, 0}) : w;
  return s;
}

TEST(Collision, RestitutionAndEnergyOfSyntheticPairs) {
  const StateRecord before = pairs({{0, 0, 0}, {1.1, 0, 0}, {0, 5, 0}, {0, 5, 1.1}},
                                   {{0.5, 0, 0}, {-0.5, 0, 0}, {0, 0, 1}, {0, 0, -1}});
  // Pair 0 separates at 0.8 of its approach speed, pair 1 at 0.6 with a sideways part.
  const StateRecord after = pairs({{-1, 0, 0}, {2, 0, 0}, {0, 4, -1}, {0, 6, 2}},
                                  {{-0.4, 0, 0}, {0.4, 0, 0}, {0, -0.1, -0.6}, {0, 0.1, 0.6}});
  const CollisionResult r = analyse_collisions(before, after, 0, 0.1);
  ASSERT_EQ(r.pairs, 2u);
  EXPECT_NEAR(r.restitution[0], 0.8, 1e-15);
  EXPECT_NEAR(r.restitution[1], 0.6, 1e-15);
  EXPECT_NEAR(r.energy_ratio[0], 0.64, 1e-15);
  EXPECT_NEAR(r.energy_ratio[1], (0.01 + 0.36) / 1.0, 1e-15);
  EXPECT_NEAR(r.restitution_mean, 0.7, 1e-15);
  EXPECT_THROW(analyse_collisions(before, after, 3, 0.1), InputError);  // still in contact
  EXPECT_THROW(analyse_collisions(after, before, 0, 0.1), InputError);  // receding at the start
  EXPECT_THROW(analyse_collisions(pairs({{0, 0, 0}}, {{0, 0, 0}}), pairs({{0, 0, 0}}, {{0, 0, 0}}), 0, 0.1),
               InputError);  // odd count
}

TEST(ForceBalance, BalancedGrainIsZeroAndUnbalancedIsItsNetForce) {
  // Grain 0 pushed by grains 1 and 2 from opposite sides and by plate particle 5.
  std::vector<ContactRecord> c = {
      {{0, 1}, {-1, 0, 0}, {0, 0.1, 0}},
      {{2, 0}, {-1, 0, 0}, {0, 0.1, 0}},  // acts on 2; on 0 it is (+1, -0.1, 0)
  };
  ForceBalance b = force_balance(3, c);
  EXPECT_EQ(b.grains, 1u);  // grains 1 and 2 have one contact each
  EXPECT_NEAR(b.max_relative, 0, 1e-15);
  c.push_back({{0, 5}, {0, 0, 0.5}, {0, 0, 0}});
  b = force_balance(3, c);
  // Net 0.5 on grain 0, mean |F_n| = (1 + 1 + 0.5)/3.
  EXPECT_NEAR(b.max_relative, 0.5 / (2.5 / 3), 1e-14);
}

// Real engine collisions: 6 head-on pairs touching at spread phases of the step, at the
// paper contact and dt = t_c/50. The engine's validated scatter is ±3e-3 (docs/validation.md).
TEST(CollisionRealRun, PaperStepGivesTheAnalyticRestitution) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("jamana_collision_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const double k_n = 2e5, gamma_n = 50, t_c = collision_time(k_n, gamma_n), dt = t_c / 50;
  nlohmann::json particles = nlohmann::json::array();
  for (int p = 0; p < 6; ++p) {
    const double gap = 0.01 + (p / 6.0) * dt;  // relative speed 1: touches p/6 of a step later
    particles.push_back({{"position", {4.0, 1.5 + 3 * p, 5.0}}, {"velocity", {0.5, 0, 0}}});
    particles.push_back({{"position", {5.0 + gap, 1.5 + 3 * p, 5.0}}, {"velocity", {-0.5, 0, 0}}});
  }
  const fs::path scene = dir / "c.json", out = dir / "c.h5";
  std::ofstream(scene) << nlohmann::json{{"system", {{"box", {10, 18, 10}}, {"particles", particles}}},
                                         {"contact", {{"mu", 0}, {"k_n", k_n}, {"gamma_n", gamma_n}}},
                                         {"plates", {{"enabled", false}}},
                                         {"protocol", {{"type", "none"}}},
                                         {"integration", {{"dt_over_tc", 0.02}}},
                                         {"stop", {{"t_max", 0.02 + 2 * t_c}}}}
                              .dump();
  ASSERT_EQ(std::system((std::string(JAMSIM_EXE) + " run " + scene.string() + " -o " + out.string()).c_str()), 0);
  const jammap::testing::JamanaResult r = jammap::testing::run_jamana("collision " + out.string());
  fs::remove_all(dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["pairs"], 6);
  EXPECT_NEAR(j["restitution_exact"].get<double>(), std::exp(-25 * t_c), 1e-15);
  EXPECT_LT(j["restitution_max_error"].get<double>(), 3e-3);
  EXPECT_GT(j["restitution_max"].get<double>() - j["restitution_min"].get<double>(), 0)
      << "touch phases spread over a step must scatter e";
  EXPECT_NEAR(j["dt_over_tc"].get<double>(), 0.02, 1e-12);
}

}  // namespace
}  // namespace jammap::analysis
