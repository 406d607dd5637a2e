// jamana cycle: strain curves with a known elastic part and plastic offset, the
// settling criterion, and the one-line errors.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cycle.h"
#include "synthetic_run.h"
#include "jamana_cli.h"

namespace fs = std::filesystem;
using namespace jammap::analysis;

namespace {

constexpr double kGap = 8.0;  // l_z of the synthetic scene, D
constexpr double kModulus = 50.0;
constexpr CycleProtocol kCycle{5e-3, 1e-4};  // t_peak = 50 τ, t_end = 100 τ

double cycle_stress(double t) {
  const double t_peak = kCycle.sigma_max / kCycle.rate;
  return t <= t_peak ? kCycle.rate * t : std::max(0.0, kCycle.sigma_max - kCycle.rate * (t - t_peak));
}

// ε(t) = σ(t)/G + ε_r min(1, t/t_peak): elastic plus a plastic part that grows on
// loading only, so ε_r is the residual strain and ε(t_peak) = σ_m/G + ε_r.
struct Curve {
  std::vector<double> t;
  std::vector<std::array<double, 2>> r, s;
};
Curve elastic_plastic(double residual, double t_max, const std::function<double(double)>& extra = {}) {
  Curve c;
  const double t_peak = kCycle.sigma_max / kCycle.rate;
  const auto rows = static_cast<long>(std::llround(t_max / 0.01));
  for (long k = 0; k <= rows; ++k) {
    const double t = 0.01 * static_cast<double>(k);
    const double strain = cycle_stress(t) / kModulus + residual * std::min(1.0, t / t_peak);
    c.t.push_back(t);
    c.r.push_back({0.7 + strain * kGap + (extra ? extra(t) : 0.0), 0.1});
    c.s.push_back({cycle_stress(t), 0});
  }
  return c;
}

TEST(Cycle, KnownOffsetIsTheResidualStrain) {
  const double residual = 3e-4;
  const Curve c = elastic_plastic(residual, 130);
  const CycleResult r = analyse_cycle(c.t, c.r, c.s, kCycle, kGap, {});
  EXPECT_NEAR(r.residual_strain, residual, 1e-12);
  EXPECT_TRUE(r.settled) << r.settle_reason;
  EXPECT_NEAR(r.peak_strain, kCycle.sigma_max / kModulus + residual, 1e-12);
  EXPECT_NEAR(*r.secant_modulus, kCycle.sigma_max / r.peak_strain, 1e-9);
  // ∮σ dε: the elastic part returns its work; the plastic part costs ∫σ dε_p = σ_m ε_r / 2.
  EXPECT_NEAR(r.loop_area, kCycle.sigma_max * residual / 2, 1e-12);
  EXPECT_DOUBLE_EQ(r.t_peak, 50);
  EXPECT_DOUBLE_EQ(r.t_end, 100);
  ASSERT_EQ(r.t.size(), 400u);
  EXPECT_NEAR(r.strain.back(), residual, 1e-12);
}

TEST(Cycle, ElasticCycleHasNoResidualEvenWhenTheShapeRings) {
  // Ringing of 10 % of the peak displacement, period 1.3 τ, decaying over 5 τ.
  const double peak = kCycle.sigma_max / kModulus * kGap;
  const Curve c = elastic_plastic(0, 130, [&](double t) {
    return t > 100 ? 0.1 * peak * std::exp(-(t - 100) / 5) * std::sin(2 * M_PI * (t - 100) / 1.3) : 0.0;
  });
  const CycleResult r = analyse_cycle(c.t, c.r, c.s, kCycle, kGap, {});
  EXPECT_NEAR(r.residual_strain, 0, 1e-3 * r.peak_strain);  // the window starts 20 τ after: e^-4 of the ringing
  EXPECT_TRUE(r.settled) << r.settle_reason;
}

TEST(Cycle, CreepingOrShortRunIsNotSettled) {
  // After the cycle the plate still creeps at 1e-5 D/τ: 1e-4 D over the 10 τ window,
  // against a tolerance of 5 % of 8e-4 D = 4e-5 D.
  const Curve creeping = elastic_plastic(0, 130, [](double t) { return t > 100 ? 1e-5 * (t - 100) : 0.0; });
  const CycleResult r = analyse_cycle(creeping.t, creeping.r, creeping.s, kCycle, kGap, {});
  EXPECT_FALSE(r.settled);
  EXPECT_NEAR(r.drift, 1e-4, 1e-12);
  const Curve short_run = elastic_plastic(2e-4, 103);
  const CycleResult s = analyse_cycle(short_run.t, short_run.r, short_run.s, kCycle, kGap, {});
  EXPECT_FALSE(s.settled);
  EXPECT_NE(s.settle_reason.find("less than settle-time"), std::string::npos) << s.settle_reason;
  EXPECT_NEAR(s.residual_strain, 2e-4, 1e-12);
}

using Result = jammap::testing::JamanaResult;
Result jamana(const std::string& arguments) { return jammap::testing::run_jamana(arguments); }

using jammap::testing::expect_one_line;

TEST(CycleFile, ReadsTheProtocolAndRefusesOtherRuns) {
  const fs::path dir = fs::temp_directory_path() / "jamana_cycle_file";
  fs::create_directories(dir);
  auto write = [&](const std::string& name, double t_max) {
    jammap::testing::SyntheticRun spec;
    spec.t_max = t_max;
    // A stored scene holds every protocol field, sigma included (docs/scene.md).
    spec.protocol = {{"type", "cycle"}, {"sigma", 0.5}, {"sigma_max", kCycle.sigma_max}, {"rate", kCycle.rate}};
    spec.position = [](double t) {
      return std::array<double, 2>{(cycle_stress(t) / kModulus + 2e-4 * std::min(1.0, t / 50)) * kGap, 0};
    };
    spec.stress = [](double t) { return std::array<double, 2>{cycle_stress(t), 0}; };
    jammap::testing::write_synthetic_run((dir / name).string(), spec);
    return (dir / name).string();
  };
  const Result ok = jamana("cycle " + write("cycle.h5", 120) + " --points 50");
  ASSERT_EQ(ok.code, 0) << ok.err;
  const auto j = nlohmann::json::parse(ok.out);
  EXPECT_NEAR(j["residual_strain"].get<double>(), 2e-4, 1e-12);
  EXPECT_TRUE(j["settled"].get<bool>());
  EXPECT_EQ(j["curve"]["t"].size(), 50u);
  EXPECT_DOUBLE_EQ(j["options"]["settle_time"].get<double>(), 10);
  EXPECT_TRUE(j["parameters"]["sigma"].is_null());  // the stored 0.5 is not the cycle's stress

  expect_one_line(jamana("cycle " + write("short.h5", 80)), "short.h5", "before the stress is back at 0");
  jammap::testing::SyntheticRun constant;
  jammap::testing::write_synthetic_run((dir / "constant.h5").string(), constant);
  expect_one_line(jamana("cycle " + (dir / "constant.h5").string()), "constant.h5", "expected \"cycle\"");
  EXPECT_EQ(jamana("cycle " + write("x.h5", 120) + " --settle-time -1").code, 2);
  fs::remove_all(dir);
}

}  // namespace
