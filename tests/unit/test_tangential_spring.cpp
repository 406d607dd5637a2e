// The tangential spring on its own: Cundall-Strack path dependence (docs/physics.md §2)
// and the frame-rotation options.
#include <gtest/gtest.h>

#include "contact_law.h"

namespace jammap {
namespace {

using Spring = CoulombSpring<CoulombCap::total, SpringRotation::project>;

// Drives one contact with normal z and |F_n| = 1e-4 through tangential displacement
// steps along x, returning the final spring.
Vec3 drive(const Spring& s, Vec3 u, double displacement, int steps, Vec3& ft) {
  const Vec3 n{0, 0, 1};
  for (int k = 0; k < steps; ++k) {
    u = s.advance_spring(u, n, {displacement / steps, 0, 0});
    ft = s.force(u, {}, 0.5, 1e-4, 1e-4);
  }
  return u;
}

TEST(CundallStrack, StuckPath) {
  Spring s;
  s.k_t = 1.0 / 3.0;
  s.mu = 0.5;
  Vec3 ft;
  const Vec3 u = drive(s, {}, 1e-4, 100, ft);
  EXPECT_NEAR(u.x, 1e-4, 1e-3 * 1e-4);
  EXPECT_NEAR(ft.x, -3.3333e-5, 1e-3 * 3.3333e-5);
}

TEST(CundallStrack, SlidingThenBackIsPathDependent) {
  Spring s;
  s.k_t = 1.0 / 3.0;
  s.mu = 0.5;
  Vec3 ft;
  Vec3 u = drive(s, {}, 3e-4, 300, ft);
  EXPECT_NEAR(ft.x, -5e-5, 1e-12);  // at the cap mu F_n
  u = drive(s, u, -2e-4, 200, ft);
  // Same position as the stuck path, opposite spring: u_t = -0.5e-4, F_t = +1.67e-5.
  EXPECT_NEAR(u.x, -0.5e-4, 1e-3 * 0.5e-4);
  EXPECT_NEAR(ft.x, 1.6667e-5, 1e-3 * 1.6667e-5);
}

TEST(SpringRotation, ProjectDropsNormalPartRescaleKeepsLength) {
  const Vec3 u{1e-4, 0, 0};
  const Vec3 n{std::sqrt(0.5), 0, std::sqrt(0.5)};  // frame turned by 45 degrees
  const Spring project;
  const CoulombSpring<CoulombCap::total, SpringRotation::project_rescale> rescale;
  const Vec3 a = project.advance_spring(u, n, {});
  const Vec3 b = rescale.advance_spring(u, n, {});
  EXPECT_NEAR(dot(a, n), 0, 1e-20);
  EXPECT_NEAR(norm(a), 1e-4 * std::sqrt(0.5), 1e-18);
  EXPECT_NEAR(dot(b, n), 0, 1e-20);
  EXPECT_NEAR(norm(b), 1e-4, 1e-18);
}

TEST(CoulombCap, ElasticCapIgnoresDashpot) {
  CoulombSpring<CoulombCap::elastic, SpringRotation::project> s;
  s.k_t = 1;
  s.mu = 0.5;
  Vec3 u{1, 0, 0};
  // Total normal force 3 (spring 1 + dashpot 2): only the elastic part counts.
  const Vec3 ft = s.force(u, {}, 0.5, 3.0, 1.0);
  EXPECT_DOUBLE_EQ(ft.x, -0.5);
  EXPECT_DOUBLE_EQ(u.x, 0.5);
  Spring total;
  total.k_t = 1;
  total.mu = 0.5;
  Vec3 v{1, 0, 0};
  EXPECT_DOUBLE_EQ(total.force(v, {}, 0.5, 3.0, 1.0).x, -1.0);  // cap 1.5 not reached
}

TEST(ContactLawChoice, MuZeroIsFrictionless) {
  ContactSpec c;
  c.mu = 0;
  EXPECT_TRUE(std::holds_alternative<FrictionlessLaw>(make_contact_law(c)));
  c.mu = 0.8;
  c.cap = CoulombCap::elastic;
  c.rotation = SpringRotation::project_rescale;
  using Expected = ContactLaw<CoulombSpring<CoulombCap::elastic, SpringRotation::project_rescale>>;
  EXPECT_TRUE(std::holds_alternative<Expected>(make_contact_law(c)));
  static_assert(sizeof(FrictionlessLaw) == sizeof(NormalSpringDashpot), "no tangential state when frictionless");
}

}  // namespace
}  // namespace jammap
