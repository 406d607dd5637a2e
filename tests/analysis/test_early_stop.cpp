// `jamana early-stop` judges the engine's early stop on a full run. Its verdict must be
// what a real early-stopped run gives: the same stop time, and `classify --until` that
// time must classify the early-stopped run file exactly as classify does.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "jamana_cli.h"

namespace {

namespace fs = std::filesystem;

std::string capture(const std::string& command) {
  std::string out;
  if (FILE* p = ::popen(command.c_str(), "r")) {
    char buf[4096];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    EXPECT_EQ(::pclose(p), 0) << command;
  }
  return out;
}

nlohmann::json jamana(const std::string& args) {
  const jammap::testing::JamanaResult r = jammap::testing::run_jamana(args);
  EXPECT_EQ(r.code, 0) << args << ": " << r.err;
  return nlohmann::json::parse(r.out);
}

TEST(EarlyStopReplay, AgreesWithARealEarlyStoppedRun) {
  const fs::path dir = fs::temp_directory_path() / ("jamana_early_stop_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto simulate = [&](const std::string& name, bool early) {
    const fs::path scene = dir / (name + ".json"), out = dir / (name + ".h5");
    std::ofstream(scene) << nlohmann::json{{"fidelity", "draft"},
                                           {"system", {{"box", {6, 6, 6}}, {"phi", 0.62}, {"seed", 2}}},
                                           {"contact", {{"mu", 0.8}}},
                                           {"protocol", {{"type", "constant"}, {"sigma", 0.5}}},
                                           {"stop", {{"t_max", 30}, {"early", early}}}}
                                .dump();
    capture(std::string(JAMSIM_EXE) + " run " + scene.string() + " -o " + out.string() + " 2>/dev/null");
    return out.string();
  };
  const std::string full = simulate("full", false), early = simulate("early", true);

  const nlohmann::json verdict = jamana("early-stop " + full);
  ASSERT_FALSE(verdict["stop_time"].is_null()) << verdict.dump(1) << "\nthe phi = 0.62 slab should arrest within 20 tau";
  const nlohmann::json stopped_run = jamana("classify " + early);
  // The early-stopped run ends at the stop time (its series is the full run's prefix).
  EXPECT_EQ(stopped_run["observed_until"], verdict["stop_time"]);
  EXPECT_EQ(stopped_run["regime"], verdict["stopped"]["regime"]);
  EXPECT_EQ(stopped_run["t_jam"], verdict["stopped"]["t_jam"]);
  EXPECT_EQ(stopped_run["slip_strain"], verdict["stopped"]["slip_strain"]);
  EXPECT_TRUE(stopped_run["jammed"].get<bool>());
  // ...and `classify --until` on the full run is the same classification.
  const nlohmann::json truncated = jamana("classify " + full + " --until " + verdict["stop_time"].dump());
  EXPECT_EQ(truncated["regime"], stopped_run["regime"]);
  EXPECT_EQ(truncated["t_jam"], stopped_run["t_jam"]);
  EXPECT_EQ(verdict["saved_time"].get<double>(), verdict["run_until"].get<double>() - verdict["stop_time"].get<double>());
  fs::remove_all(dir);
}

}  // namespace
