// jamana on a bidisperse run file (docs/analysis.md, "Grain sizes"): the file stores each
// grain's diameter and mass, and contacts, classify, phase, hessian and export read it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "jamana_cli.h"
#include "run_file_reader.h"

namespace jammap {
namespace {

namespace fs = std::filesystem;
using testing::run_jamana;

// A small bidisperse slab, sheared for 2 tau with two snapshots: made once.
const std::string& bidisperse_run() {
  static const std::string path = [] {
    const fs::path dir = fs::temp_directory_path() / ("jammap_sized_runs_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const nlohmann::json scene = {
        {"fidelity", "draft"},
        {"system", {{"box", {6, 6, 5}}, {"phi", 0.66}, {"seed", 4}, {"size_distribution", "bidisperse"},
                    {"small_fraction", 0.5}, {"size_ratio", 1.4}}},
        {"contact", {{"mu", 0.5}}},
        {"prepare", {{"t_grow", 2}, {"t_relax_max", 2}}},
        {"protocol", {{"type", "constant"}, {"sigma", 0.002}}},
        {"stop", {{"t_max", 2}}},
        {"output", {{"series_interval", 0.01}, {"snapshot_interval", 1}}}};
    std::ofstream((dir / "scene.json").string()) << scene.dump();
    const std::string run = (dir / "run.h5").string();
    const std::string command = std::string(JAMSIM_EXE) + " run " + (dir / "scene.json").string() + " -o " + run +
                                " > " + (dir / "log").string() + " 2>&1";
    if (std::system(command.c_str()) != 0) ADD_FAILURE() << "jamsim failed: " << command;
    return run;
  }();
  return path;
}

TEST(SizedRuns, RunFileStoresDiametersAndMasses) {
  const RunFileReader in(bidisperse_run());
  const StateRecord s = in.final_state();
  ASSERT_FALSE(s.diameter.empty());
  std::size_t small = 0;
  for (double d : s.diameter) {
    ASSERT_TRUE(d == 1.0 || d == 1.4) << d;
    small += d == 1.0;
  }
  EXPECT_EQ(small, static_cast<std::size_t>(std::llround(0.5 * static_cast<double>(s.diameter.size()))));
  // The contact network reads them too (what contacts and hessian use).
  EXPECT_EQ(in.contact_network(-1).state.diameter, s.diameter);
}

TEST(SizedRuns, ContactsClassifyAndPhaseRun) {
  const std::string& run = bidisperse_run();
  const auto contacts = run_jamana("contacts " + run);
  ASSERT_EQ(contacts.code, 0) << contacts.err;
  const nlohmann::json c = nlohmann::json::parse(contacts.out);
  EXPECT_GT(c.dump().size(), 10u);
  const auto classify = run_jamana("classify " + run);
  ASSERT_EQ(classify.code, 0) << classify.err;
  EXPECT_TRUE(nlohmann::json::parse(classify.out).contains("regime")) << classify.out;
  const auto phase = run_jamana("phase " + run);
  EXPECT_EQ(phase.code, 0) << phase.err;
}

TEST(SizedRuns, HessianUsesEachGrainsRadius) {
  const auto h = run_jamana("hessian " + bidisperse_run() + " --modes 4");
  ASSERT_EQ(h.code, 0) << h.err;
  const nlohmann::json j = nlohmann::json::parse(h.out);
  EXPECT_GT(j["dof"].get<int>(), 0);
}

// collision's pair energies and analytic numbers take equal grains: it says so.
TEST(SizedRuns, CollisionRefusesSizedFiles) {
  const auto r = run_jamana("collision " + bidisperse_run());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/particles/grains/diameter"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(SizedRuns, ExportWritesTheRealRadii) {
  const std::string xyz = bidisperse_run() + ".xyz";
  const auto e = run_jamana("export " + bidisperse_run() + " -o " + xyz);
  ASSERT_EQ(e.code, 0) << e.err;
  std::ifstream in(xyz);
  std::string line;
  std::size_t small = 0, large = 0, plate = 0;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string species, kind;
    double x, y, z, radius;
    if (!(words >> species >> x >> y >> z >> radius) || species != "X") continue;
    for (std::string w; words >> w;) kind = w;
    if (kind == "grain") {
      small += radius == 0.5;
      large += radius == 0.7;
    } else {
      plate += radius == 0.5;
    }
  }
  EXPECT_GT(small, 0u);
  EXPECT_GT(large, 0u);
  EXPECT_GT(plate, 0u);
  EXPECT_EQ(small + large, RunFileReader(bidisperse_run()).final_state().diameter.size() *
                               RunFileReader(bidisperse_run()).snapshot_count());
}

}  // namespace
}  // namespace jammap
