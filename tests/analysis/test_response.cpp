// jamana response: the rotating perturbation on synthetic plate paths with known
// answers (circle, ellipse, lagging circle, spiral, drift), the run-file checks and
// one-line errors, and an end-to-end run of the real engine.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "response.h"
#include "synthetic_run.h"
#include "jamana_cli.h"

namespace fs = std::filesystem;
using namespace jammap::analysis;

namespace {

constexpr double kGap = 8.0;  // l_z of the synthetic scene, D

using Result = jammap::testing::JamanaResult;
Result jamana(const std::string& arguments) { return jammap::testing::run_jamana(arguments); }

using jammap::testing::expect_one_line;

RotateProtocol protocol(double delta_sigma = 1e-3, double t_hold = 5, double period = 20, double turns = 1) {
  return {0.01, delta_sigma, t_hold, period, turns};
}

// Samples a plate path given as a function of θ (θ = 0 during the hold, and the
// plate at `start` at t = 0, before δσ acts) every 0.01 τ up to t_max.
struct Sampled {
  std::vector<double> t;
  std::vector<std::array<double, 2>> r;
};
using PathOfTheta = std::function<std::array<double, 2>(double)>;

double theta_at(const RotateProtocol& p, double t) {
  return 2 * M_PI * std::clamp(t - p.t_hold, 0.0, p.turns * p.period) / p.period;
}

Sampled sample(const RotateProtocol& p, double t_max, const PathOfTheta& path, std::array<double, 2> start) {
  Sampled s;
  const auto rows = static_cast<long>(std::llround(t_max / 0.01));
  for (long k = 0; k <= rows; ++k) {
    const double t = 0.01 * static_cast<double>(k);
    s.t.push_back(t);
    s.r.push_back(k == 0 ? start : path(theta_at(p, t)));
  }
  return s;
}

constexpr std::array<double, 2> kCenter{0.3, -0.2};  // the plate under σ alone, D

PathOfTheta ellipse(double a, double b, double axis_angle, double lag = 0) {
  return [=](double th) {
    const double u = a * std::cos(th - lag), v = b * std::sin(th - lag);
    return std::array<double, 2>{kCenter[0] + std::cos(axis_angle) * u - std::sin(axis_angle) * v,
                                 kCenter[1] + std::sin(axis_angle) * u + std::cos(axis_angle) * v};
  };
}

TEST(Response, PerfectCircleIsClosedIsotropicWithExactModulus) {
  const RotateProtocol p = protocol();
  const double radius = 2e-4;
  const Sampled s = sample(p, 30, ellipse(radius, radius, 0), kCenter);
  for (const auto reference : {ResponseReference::center, ResponseReference::start}) {
    ResponseOptions o;
    o.reference = reference;
    const ResponseResult r = analyse_response(s.t, s.r, p, kGap, o);
    EXPECT_EQ(r.complete_turns, 1);
    EXPECT_TRUE(r.protocol_complete);
    EXPECT_NEAR(r.max_abs_xi, 0, 1e-9);  // round-off of hypot on a radius of 2e-4
    EXPECT_TRUE(r.closed);
    EXPECT_NEAR(r.max_gap, 0, 1e-9);
    EXPECT_NEAR(r.mean_radius, radius, 1e-15);
    EXPECT_NEAR(r.modulus / (1e-3 * kGap / radius), 1, 1e-9);  // G = δσ l_z / r
    EXPECT_NEAR(r.modulus_spread / r.modulus, 0, 1e-9);
    EXPECT_NEAR(r.phase_lag, 0, 1e-9);
    EXPECT_NEAR(r.semi_minor / r.semi_major, 1, 1e-9);
    EXPECT_NEAR(r.fit_center[0], kCenter[0], 1e-12);
    EXPECT_NEAR(r.fit_center[1], kCenter[1], 1e-12);
    EXPECT_NEAR(r.start_offset, 0, 1e-9);
    ASSERT_EQ(r.theta.size(), 257u);
    EXPECT_NEAR(r.dx[64], 0, 1e-12);  // θ = π/2
    EXPECT_NEAR(r.dy[64], radius, 1e-12);
  }
}

TEST(Response, EllipseGivesTheAnalyticAnisotropyAndAxes) {
  // |δr(θ)| = sqrt(a² cos²θ + b² sin²θ), whose mean over θ is 2 a E(e)/π (a quarter of
  // the perimeter over π/2), e² = 1 − b²/a². The extremes a and b lie on samples.
  const RotateProtocol p = protocol();
  const double a = 1.05e-4, b = 0.95e-4, axis = 0.3;
  const Sampled s = sample(p, 30, ellipse(a, b, axis), kCenter);
  const ResponseResult r = analyse_response(s.t, s.r, p, kGap, {});
  const double mean = 2 * a * std::comp_ellint_2(std::sqrt(1 - b * b / (a * a))) / M_PI;
  EXPECT_NEAR(r.mean_radius / mean, 1, 1e-9);  // trapezoid on a smooth periodic function: spectral
  EXPECT_NEAR(r.max_abs_xi, std::max(a - mean, mean - b) / mean, 1e-9);
  EXPECT_GT(r.max_abs_xi, 0.04);  // the test must be able to tell an ellipse from a circle
  EXPECT_TRUE(r.closed);
  EXPECT_NEAR(r.semi_major, a, 1e-12);
  EXPECT_NEAR(r.semi_minor, b, 1e-12);
  EXPECT_NEAR(r.major_axis_angle, axis, 1e-9);
  EXPECT_NEAR(r.modulus, 1e-3 * kGap / mean, 1e-6 * r.modulus);
}

TEST(Response, LaggingCircleGivesItsPhaseLag) {
  const RotateProtocol p = protocol();
  const Sampled s = sample(p, 30, ellipse(1e-4, 1e-4, 0, 0.1), kCenter);
  const ResponseResult r = analyse_response(s.t, s.r, p, kGap, {});
  EXPECT_NEAR(r.phase_lag, 0.1, 1e-9);
  EXPECT_NEAR(r.max_abs_xi, 0, 1e-9);
  EXPECT_TRUE(r.closed);
}

TEST(Response, SpiralIsOpenAndASlowOneIsClosed) {
  const RotateProtocol p = protocol(1e-3, 5, 20, 2);
  auto spiral = [](double growth_per_turn) {
    return [=](double th) {
      const double radius = 1e-4 * (1 + growth_per_turn * th / (2 * M_PI));
      return std::array<double, 2>{kCenter[0] + radius * std::cos(th), kCenter[1] + radius * std::sin(th)};
    };
  };
  const Sampled open = sample(p, 50, spiral(0.3), kCenter);
  const ResponseResult r = analyse_response(open.t, open.r, p, kGap, {});
  EXPECT_EQ(r.complete_turns, 2);
  EXPECT_FALSE(r.closed);
  ASSERT_EQ(r.gaps.size(), 2u);
  // The gap is reference-free: r(2π) − r(0) = 0.3·1e-4 along x, per turn.
  EXPECT_NEAR(r.gaps[0] * r.mean_radius, 0.3e-4, 1e-12);
  EXPECT_NEAR(r.gaps[1] * r.mean_radius, 0.3e-4, 1e-12);
  EXPECT_EQ(r.modulus_per_turn.size(), 2u);
  EXPECT_GT(r.modulus_per_turn[0], r.modulus_per_turn[1]);  // the path widens: softer each turn
  EXPECT_GT(r.modulus_turn_spread, 0);
  const Sampled slow = sample(p, 50, spiral(0.02), kCenter);
  EXPECT_TRUE(analyse_response(slow.t, slow.r, p, kGap, {}).closed);
}

TEST(Response, RestoredFlowAlongSigmaIsOpenWithItsDrift) {
  // A circle carried along x at v: the fit recovers the drift per turn exactly.
  const RotateProtocol p = protocol();
  const double v = 2e-6;  // D/τ: 4e-5 D per turn, 40 % of the radius
  Sampled s = sample(p, 30, ellipse(1e-4, 1e-4, 0), kCenter);
  for (std::size_t i = 0; i < s.t.size(); ++i) s.r[i][0] += v * std::max(0.0, s.t[i] - p.t_hold);
  const ResponseResult r = analyse_response(s.t, s.r, p, kGap, {});
  EXPECT_FALSE(r.closed);
  EXPECT_NEAR(r.drift_per_turn[0], v * p.period, 1e-12);
  EXPECT_NEAR(r.drift_per_turn[1], 0, 1e-12);
  EXPECT_NEAR(r.max_gap * r.mean_radius, v * p.period, 1e-12);
}

TEST(Response, SmoothingRemovesRingingButKeepsTheCircle) {
  // Ringing of half the radius at period 1.7 τ (undamped) on a circle turned over 40 τ:
  // the raw path is neither round nor closed; smoothed over 8 τ (4.7 ringing periods)
  // the ringing is attenuated to ≤ sinc² ≈ 0.5 %, and the circle is untouched.
  const RotateProtocol p = protocol(1e-3, 5, 40, 1);
  const double radius = 1e-4;
  Sampled s = sample(p, 50, ellipse(radius, radius, 0), kCenter);
  for (std::size_t i = 1; i < s.t.size(); ++i) s.r[i][0] += 0.5 * radius * std::sin(2 * M_PI * s.t[i] / 1.7);
  const ResponseResult raw = analyse_response(s.t, s.r, p, kGap, {});
  EXPECT_GT(raw.max_abs_xi, 0.3);
  EXPECT_GT(raw.residual_rms, 0.3);
  ResponseOptions o;
  o.smooth = 8;
  const ResponseResult smooth = analyse_response(s.t, s.r, p, kGap, o);
  EXPECT_LT(smooth.max_abs_xi, 0.01);
  EXPECT_LT(smooth.max_gap, 0.02);
  EXPECT_TRUE(smooth.closed);
  EXPECT_NEAR(smooth.modulus / (1e-3 * kGap / radius), 1, 0.005);
  EXPECT_NEAR(smooth.residual_rms * smooth.mean_radius, raw.residual_rms * raw.mean_radius, 1e-15);  // raw path
}

// The plate rings at 10× the response, as a draft packing does at φ = 0.655 (period
// ~0.4 τ, beating): a kernel cut off at the end of the path leaks that ringing into the
// end points, which the gap test compares. Rows at constant stress before t_hold and
// after the turns carry the kernel past both ends, and the gap is the circle's (zero).
TEST(Response, SmoothingUsesTheRowsAtConstantStressBeyondTheTurns) {
  RotateProtocol p = protocol(1e-3, 20, 40, 1);
  p.t_on = 5;  // δσ fully on; θ = 0 until t_hold = 20
  const double radius = 1e-4;
  auto ringing = [&](Sampled s) {
    for (std::size_t i = 1; i < s.t.size(); ++i) {
      s.r[i][0] += 10 * radius * std::sin(2 * M_PI * s.t[i] / 0.37);
      s.r[i][1] += 10 * radius * std::cos(2 * M_PI * s.t[i] / 0.41);
    }
    return s;
  };
  ResponseOptions o;
  o.smooth = 8;
  // Series to t_end + 10 τ: full support at both ends (15 τ of hold before).
  const Sampled full = ringing(sample(p, 70, ellipse(radius, radius, 0), kCenter));
  const ResponseResult r = analyse_response(full.t, full.r, p, kGap, o);
  EXPECT_NEAR(r.smooth_support[0], 1, 0.01);  // up to the last row inside the kernel
  EXPECT_NEAR(r.smooth_support[1], 1, 0.01);
  EXPECT_LT(r.max_gap, 0.01);
  EXPECT_LT(r.max_abs_xi, 0.01);
  EXPECT_NEAR(r.modulus / (1e-3 * kGap / radius), 1, 0.005);
  // The series ends with the turn and δσ came on at t_hold: the kernel is one-sided at
  // both ends and the ringing shows in the gap.
  RotateProtocol late = p;
  late.t_on = p.t_hold;
  const Sampled cut = ringing(sample(p, 60, ellipse(radius, radius, 0), kCenter));
  const ResponseResult one_sided = analyse_response(cut.t, cut.r, late, kGap, o);
  EXPECT_DOUBLE_EQ(one_sided.smooth_support[0], 0);
  EXPECT_DOUBLE_EQ(one_sided.smooth_support[1], 0);
  EXPECT_GT(one_sided.max_gap, 10 * r.max_gap);
}

// With no rows beyond the ends, the end points are estimated from one side only; a
// local linear fit keeps them unbiased where a one-sided average reports the mean over
// its window. A closed path with a slow distortion (its residual from the fitted
// ellipse rises steeply at θ = 0 and falls at θ = 2π) stays closed when smoothed over
// a twentieth of the period (the one-sided average made a gap of 0.35 of the radius).
TEST(Response, SmoothedEndPointsOfAClosedDistortedPathStayClosed) {
  RotateProtocol p = protocol(1e-3, 5, 40, 1);
  p.t_on = p.t_hold;
  const double radius = 1e-4;
  const Sampled s = sample(p, 45, [&](double th) {
    std::array<double, 2> q = ellipse(radius, radius, 0)(th);
    q[0] += 0.2 * radius * std::sin(2 * th);
    q[1] += 0.2 * radius * std::sin(3 * th);
    return q;
  }, kCenter);
  const ResponseResult raw = analyse_response(s.t, s.r, p, kGap, {});
  EXPECT_LT(raw.max_gap, 1e-9);
  ResponseOptions o;
  o.smooth = 2;
  const ResponseResult smooth = analyse_response(s.t, s.r, p, kGap, o);
  EXPECT_LT(smooth.max_gap, 0.01);
  EXPECT_NEAR(smooth.max_abs_xi, raw.max_abs_xi, 0.05);
}

TEST(Response, StartReferenceSeesARunThatDidNotStartUnderSigma) {
  // The plate at t = 0 is 5 radii away from the path's centre: the default reference
  // still gives the circle; `start` does not, and start_offset says why.
  const RotateProtocol p = protocol();
  const Sampled s = sample(p, 30, ellipse(1e-4, 1e-4, 0), {kCenter[0] - 5e-4, kCenter[1]});
  const ResponseResult centred = analyse_response(s.t, s.r, p, kGap, {});
  EXPECT_NEAR(centred.max_abs_xi, 0, 1e-9);
  EXPECT_NEAR(centred.start_offset, 5, 1e-9);
  ResponseOptions o;
  o.reference = ResponseReference::start;
  EXPECT_GT(analyse_response(s.t, s.r, p, kGap, o).max_abs_xi, 0.1);
}

class ResponseFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("jamana_response_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // A rotate run file whose plate follows a spiral growing by `growth` per turn.
  std::string write_rotate(const std::string& name, double delta_sigma, double growth, double t_max = 30,
                           double series_interval = 0.01) {
    jammap::testing::SyntheticRun spec;
    spec.sigma = 0.01;
    spec.t_max = t_max;
    spec.series_interval = series_interval;
    const RotateProtocol p = protocol(delta_sigma);
    spec.protocol = {{"type", "rotate"}, {"sigma", p.sigma},   {"delta_sigma", delta_sigma},
                     {"t_hold", p.t_hold}, {"period", p.period}, {"turns", p.turns}};
    const double radius = delta_sigma * kGap / 40.0;  // G = 40
    spec.position = [=](double t) {
      if (t == 0) return kCenter;
      const double th = theta_at(p, t);
      const double rr = radius * (1 + growth * th / (2 * M_PI));
      return std::array<double, 2>{kCenter[0] + rr * std::cos(th), kCenter[1] + rr * std::sin(th)};
    };
    spec.stress = [=](double t) {
      const double th = theta_at(p, t);
      return std::array<double, 2>{p.sigma + delta_sigma * std::cos(th), delta_sigma * std::sin(th)};
    };
    jammap::testing::write_synthetic_run(path(name), spec);
    return path(name);
  }
  fs::path dir_;
};

TEST_F(ResponseFiles, ReadsTheProtocolFromTheRunFile) {
  const std::string run = write_rotate("circle.h5", 1e-3, 0);
  const Result r = jamana("response " + run + " -o " + path("out.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(path("out.json"));
  const auto j = nlohmann::json::parse(in);
  EXPECT_TRUE(j["closed"].get<bool>());
  EXPECT_NEAR(j["modulus"].get<double>(), 40, 40 * 1e-9);
  EXPECT_DOUBLE_EQ(j["protocol"]["delta_sigma"].get<double>(), 1e-3);
  EXPECT_DOUBLE_EQ(j["protocol"]["period"].get<double>(), 20);
  EXPECT_EQ(j["parameters"]["protocol"], "rotate");
  EXPECT_EQ(j["options"]["reference"], "center");
  EXPECT_EQ(j["path"]["theta"].size(), 257u);
}

// A settle until arrested (jamsim protocol.settle) that ended `delay` tau after t_settle
// moved the turn by that much; the run's summary says when (settle_end), and jamana reads
// the path from there. Without the summary the same file is read at the scene's t_hold.
TEST_F(ResponseFiles, SettleEndMovesTheSchedule) {
  const double delay = 7, t_settle = 2;
  auto write = [&](const std::string& name, const nlohmann::json& summary) {
    jammap::testing::SyntheticRun spec;
    spec.sigma = 0.01;
    spec.t_max = 30 + delay;
    const RotateProtocol p = protocol(1e-3);  // t_hold 5, period 20, as the scene says
    RotateProtocol moved = p;
    moved.t_hold += delay;
    spec.protocol = {{"type", "rotate"}, {"sigma", p.sigma}, {"delta_sigma", 1e-3}, {"t_settle", t_settle},
                     {"t_hold", p.t_hold}, {"period", p.period}, {"turns", p.turns}};
    const double radius = 1e-3 * kGap / 40.0;
    spec.position = [=](double t) {
      if (t < t_settle + delay) return kCenter;
      const double th = theta_at(moved, t);
      return std::array<double, 2>{kCenter[0] + radius * std::cos(th), kCenter[1] + radius * std::sin(th)};
    };
    spec.stress = [=](double t) {
      const double th = theta_at(moved, t), d = t < t_settle + delay ? 0.0 : 1e-3;
      return std::array<double, 2>{p.sigma + d * std::cos(th), d * std::sin(th)};
    };
    spec.summary_extra = summary;
    jammap::testing::write_synthetic_run(path(name), spec);
    return path(name);
  };
  const Result moved = jamana("response " + write("moved.h5", {{"settle_end", t_settle + delay}}));
  ASSERT_EQ(moved.code, 0) << moved.err;
  const auto j = nlohmann::json::parse(moved.out);
  EXPECT_TRUE(j["closed"].get<bool>());
  EXPECT_NEAR(j["modulus"].get<double>(), 40, 40 * 1e-6);
  EXPECT_DOUBLE_EQ(j["protocol"]["t_hold"].get<double>(), 5 + delay);
  // the same plate path read at the scene's own t_hold is not the circle
  const Result fixed = jamana("response " + write("fixed.h5", nlohmann::json::object()));
  ASSERT_EQ(fixed.code, 0) << fixed.err;
  EXPECT_GT(std::abs(nlohmann::json::parse(fixed.out)["modulus"].get<double>() - 40), 1);
  // a settle that ended before t_settle is not a jamsim run file
  const Result bad = jamana("response " + write("bad.h5", {{"settle_end", 1.0}}));
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("settle_end"), std::string::npos) << bad.err;
}

TEST_F(ResponseFiles, SeveralRunsBracketTheThreshold) {
  const std::string a = write_rotate("a.h5", 1e-3, 0), b = write_rotate("b.h5", 4e-3, 0.5),
                    c = write_rotate("c.h5", 2e-3, 0.01);
  const Result r = jamana("response " + b + " " + a + " " + c);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["threshold"]["largest_closed_delta_sigma"].get<double>(), 2e-3);
  EXPECT_DOUBLE_EQ(j["threshold"]["smallest_open_delta_sigma"].get<double>(), 4e-3);
  EXPECT_TRUE(j["threshold"]["monotonic"].get<bool>());
  EXPECT_EQ(j["runs"].size(), 3u);
}

TEST_F(ResponseFiles, BadInputsAreOneLineErrors) {
  jammap::testing::SyntheticRun constant;
  jammap::testing::write_synthetic_run(path("constant.h5"), constant);
  expect_one_line(jamana("response " + path("constant.h5")), "constant.h5", "protocol.type is \"constant\"");
  // The run ends at 20 τ, before the turn ends at t_hold + period = 25 τ.
  expect_one_line(jamana("response " + write_rotate("short.h5", 1e-3, 0, 20)), "short.h5",
                  "before the first turn completes");
  // One row per τ: 20 rows per turn.
  expect_one_line(jamana("response " + write_rotate("coarse.h5", 1e-3, 0, 30, 1.0)), "coarse.h5",
                  "series rows per turn");
  const std::string ok = write_rotate("ok.h5", 1e-3, 0);
  EXPECT_EQ(jamana("response " + ok + " --reference middle").code, 2);
  EXPECT_EQ(jamana("response " + ok + " --gap-tolerance 0").code, 2);
  EXPECT_EQ(jamana("response").code, 2);
}

}  // namespace

namespace {

// The real engine (draft fidelity, 8 x 8 x 8, φ = 0.66: jammed at preparation). A
// rotating δσ = 1e-3 on σ = 1e-2 traces a closed near-circle, and G agrees with the
// secant modulus of a small stress cycle (σ_m = 1e-3) on the same packing. ~14 s on
// one core. The plate rings after σ + δσ is switched on at t = 0 (period ~0.6 τ,
// amplitude ~1e-5 D, 8x the radius of the response, barely damped over the run), so
// the path is smoothed over 10 τ. The plate also creeps after that step: with a hold
// of 10 τ (period 40 τ) the gap is ~0.17 and the path reads open; 20 τ suffice here.
TEST(ResponseRealRun, DensePackingIsElasticAndAgreesWithTheCycle) {
  const fs::path dir = fs::temp_directory_path() / "jamana_response_real";
  fs::create_directories(dir);
  auto simulate = [&](const std::string& name, const nlohmann::json& protocol, double t_max) {
    const fs::path scene = dir / (name + ".json"), out = dir / (name + ".h5");
    std::ofstream(scene) << nlohmann::json{{"fidelity", "draft"},
                                           {"system", {{"phi", 0.66}, {"seed", 1}}},
                                           {"contact", {{"mu", 0.8}}},
                                           {"protocol", protocol},
                                           {"stop", {{"t_max", t_max}}}}
                                .dump();
    const std::string command =
        std::string(JAMSIM_EXE) + " run " + scene.string() + " -o " + out.string() + " 2>/dev/null";
    EXPECT_EQ(std::system(command.c_str()), 0);
    return out.string();
  };
  const std::string rotate = simulate(
      "rotate", {{"type", "rotate"}, {"sigma", 0.01}, {"delta_sigma", 1e-3}, {"t_hold", 20}, {"period", 50}}, 75);
  const Result r = jamana("response " + rotate + " --smooth 10");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["closed"].get<bool>()) << j["gaps"];
  EXPECT_LT(j["max_abs_xi"].get<double>(), 0.15);
  // Sane: well above 0 (jammed) and below k_n/D = 2e4 (no packing of springs k_n is
  // stiffer); the cycle below pins it much closer.
  const double G = j["modulus"].get<double>();
  EXPECT_GT(G, 1e3);
  EXPECT_LT(G, 2e4);

  const std::string cycle = simulate("cycle", {{"type", "cycle"}, {"sigma_max", 1e-3}, {"rate", 1e-4}}, 35);
  const Result c = jamana("cycle " + cycle);
  ASSERT_EQ(c.code, 0) << c.err;
  const auto k = nlohmann::json::parse(c.out);
  const double secant = k["secant_modulus"].get<double>();
  // Two measurements of one modulus: the springs are linear and σ/k_n ~ 1e-7, so the
  // prestress (σ = 1e-2 here, 0 there) changes K only through the stress terms, ~1e-7;
  // what separates them is the direction (the cycle pushes along x, the turn averages
  // over θ: an anisotropy of the size of |ξ|, a few %) and the slow creep. Measured
  // 1.004 (k_n = 2e4, seed 1); a factor-2 band would pass a G off by 50 %.
  EXPECT_GT(secant / G, 0.95) << secant << " vs " << G;
  EXPECT_LT(secant / G, 1.05) << secant << " vs " << G;
  EXPECT_LT(std::abs(k["residual_strain"].get<double>()), 0.2 * k["peak_strain"].get<double>());
  fs::remove_all(dir);
}

}  // namespace
