// The applied stress of each protocol against its definition (docs/scene.md).
#include <gtest/gtest.h>

#include <cmath>

#include "protocol.h"

namespace jammap {
namespace {

TEST(Protocol, ConstantAndNone) {
  const ProtocolSpec p = ConstantStress{0.5};
  EXPECT_EQ(applied_stress(p, 0), (std::array<double, 2>{0.5, 0}));
  EXPECT_EQ(applied_stress(p, 1e4), (std::array<double, 2>{0.5, 0}));
  EXPECT_EQ(make_stress_protocol(p)(3), (std::array<double, 2>{0.5, 0}));
  EXPECT_FALSE(make_stress_protocol(NoStress{}));  // no stage at all
}

TEST(Protocol, RampRisesLinearlyThenHolds) {
  StressRamp ramp;
  ramp.sigma = 0.5;
  ramp.rate = 0.1;
  const ProtocolSpec p = ramp;
  EXPECT_DOUBLE_EQ(applied_stress(p, 2)[0], 0.2);
  EXPECT_DOUBLE_EQ(applied_stress(p, 5)[0], 0.5);
  EXPECT_DOUBLE_EQ(applied_stress(p, 50)[0], 0.5);
  EXPECT_DOUBLE_EQ(protocol_duration(p), 5);
}

TEST(Protocol, CycleGoesUpToThePeakAndBackToZero) {
  StressCycle cycle;
  cycle.sigma_max = 5e-3;
  cycle.rate = 1e-4;
  const ProtocolSpec p = cycle;
  EXPECT_DOUBLE_EQ(applied_stress(p, 25)[0], 2.5e-3);
  EXPECT_DOUBLE_EQ(applied_stress(p, 50)[0], 5e-3);
  EXPECT_NEAR(applied_stress(p, 75)[0], 2.5e-3, 1e-18);
  EXPECT_DOUBLE_EQ(applied_stress(p, 100)[0], 0);
  EXPECT_DOUBLE_EQ(applied_stress(p, 1000)[0], 0);
  EXPECT_DOUBLE_EQ(protocol_duration(p), 100);
}

TEST(Protocol, RotateTurnsThePerturbationAtConstantMagnitude) {
  RotatingStress rotate;
  rotate.sigma = 1e-2;
  rotate.delta_sigma = 1e-4;
  rotate.t_hold = 10;
  rotate.period = 100;
  rotate.turns = 1;
  const ProtocolSpec p = rotate;
  EXPECT_DOUBLE_EQ(applied_stress(p, 5)[0], 1e-2 + 1e-4);  // held at theta = 0
  EXPECT_DOUBLE_EQ(applied_stress(p, 5)[1], 0);
  const auto quarter = applied_stress(p, 35);  // theta = pi/2
  EXPECT_NEAR(quarter[0], 1e-2, 1e-18);
  EXPECT_NEAR(quarter[1], 1e-4, 1e-18);
  for (double t = 10; t <= 110; t += 7.3) {
    const auto s = applied_stress(p, t);
    EXPECT_NEAR(std::hypot(s[0] - 1e-2, s[1]), 1e-4, 1e-16) << t;
  }
  const auto after = applied_stress(p, 500);  // stays at theta = 2 pi
  EXPECT_NEAR(after[0], 1e-2 + 1e-4, 1e-18);
  EXPECT_NEAR(after[1], 0, 1e-18);
  EXPECT_DOUBLE_EQ(protocol_duration(p), 110);
}

TEST(Protocol, RotateSettlesUnderSigmaThenRampsThePerturbationInSmoothly) {
  RotatingStress rotate;
  rotate.sigma = 1e-2;
  rotate.delta_sigma = 1e-4;
  rotate.t_settle = 20;
  rotate.t_ramp = 10;
  rotate.t_hold = 40;
  rotate.period = 100;
  const ProtocolSpec p = rotate;
  EXPECT_DOUBLE_EQ(applied_stress(p, 19.9)[0], 1e-2);  // sigma alone
  EXPECT_NEAR(applied_stress(p, 25)[0], 1e-2 + 0.5e-4, 1e-18);  // half way up the ramp
  // Zero slope at the start: quadratic, 2.5e-6 of delta_sigma after 1e-3 of the ramp (a linear
  // ramp would be at 1e-3).
  EXPECT_LT(applied_stress(p, 20.01)[0] - 1e-2, 1e-5 * 1e-4);
  EXPECT_DOUBLE_EQ(applied_stress(p, 35)[0], 1e-2 + 1e-4);  // on, theta = 0
  EXPECT_DOUBLE_EQ(applied_stress(p, 35)[1], 0);
  const auto quarter = applied_stress(p, 65);  // theta = pi/2
  EXPECT_NEAR(quarter[1], 1e-4, 1e-18);
  EXPECT_DOUBLE_EQ(protocol_duration(p), 140);
}

// protocol.settle until arrested: the settle's end moves the ramp and the turns by the
// same delay; before it (and while it is undecided, +inf) sigma acts alone.
TEST(Protocol, RotateScheduleMovesWithTheSettlesEnd) {
  RotatingStress rotate;
  rotate.sigma = 1e-2;
  rotate.delta_sigma = 1e-4;
  rotate.t_settle = 20;
  rotate.t_ramp = 10;
  rotate.t_hold = 40;
  rotate.period = 100;
  const ProtocolSpec p = rotate;
  for (double t : {0.0, 19.0, 25.0, 65.0, 1e4})
    EXPECT_EQ(rotate_stress(rotate, t, INFINITY), (std::array<double, 2>{1e-2, 0})) << t;
  // Ended at t_settle: the fixed schedule, bit for bit.
  for (double t = 0; t < 200; t += 0.37) EXPECT_EQ(rotate_stress(rotate, t, 20), applied_stress(p, t)) << t;
  // Ended 33.5 tau later: every time after the settle is 33.5 tau later.
  EXPECT_EQ(rotate_stress(rotate, 53.4, 53.5), (std::array<double, 2>{1e-2, 0}));
  for (double t = 20; t < 200; t += 0.37) {
    const auto late = rotate_stress(rotate, t + 33.5, 53.5), fixed = applied_stress(p, t);
    EXPECT_NEAR(late[0], fixed[0], 1e-17) << t;
    EXPECT_NEAR(late[1], fixed[1], 1e-17) << t;
  }
  rotate.settle.until = SettleUntil::arrested;
  EXPECT_TRUE(settles_until_arrested(rotate));
  EXPECT_FALSE(settles_until_arrested(ProtocolSpec(RotatingStress{})));
  double end = INFINITY;
  const auto gated = make_stress_protocol(rotate, &end);
  EXPECT_EQ(gated(65), (std::array<double, 2>{1e-2, 0}));
  end = 30;  // the run loop records the end: read at the next evaluation
  EXPECT_NEAR(gated(35)[0], 1e-2 + 0.5e-4, 1e-18);
  EXPECT_THROW(make_stress_protocol(rotate), std::invalid_argument);  // a gated settle needs its end
}

}  // namespace
}  // namespace jammap
