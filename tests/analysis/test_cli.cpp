// The jamana executable: exit codes, one-line errors for bad input, atomic -o,
// and classify on short real jamsim runs at a dense and a dilute φ.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <fstream>
#include <nlohmann/json.hpp>

#include "synthetic_run.h"
#include "jamana_cli.h"

namespace fs = std::filesystem;

namespace {

using Result = jammap::testing::JamanaResult;
Result run(const std::string& arguments) { return jammap::testing::run_jamana(arguments); }

// Exactly one line, naming the file.
void expect_one_line_naming(const Result& r, const std::string& name) {
  EXPECT_EQ(r.code, 2) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("jamana_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
    jammap::testing::SyntheticRun spec;
    spec.t_max = 20;
    spec.displacement = [](double t) { return 0.3 * (1 - std::exp(-t)); };
    jammap::testing::write_synthetic_run(path("run.h5"), spec);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(Cli, NotAnHdf5File) {
  std::ofstream(path("text.h5")) << "hello\n";
  const Result r = run("classify " + path("text.h5"));
  expect_one_line_naming(r, "text.h5");
  EXPECT_NE(r.err.find("not an HDF5 file"), std::string::npos);
}

// A directory or a device given as the run file is called what it is, not "no such file"
// (issue 19, Messages), and a missing file is still "no such file".
TEST_F(Cli, DirectoryOrDeviceAsTheRunFileSaysSo) {
  fs::create_directories(path("runs.h5"));
  const Result directory = run("classify " + path("runs.h5"));
  expect_one_line_naming(directory, "runs.h5");
  EXPECT_NE(directory.err.find("is a directory"), std::string::npos) << directory.err;
  const Result device = run("contacts /dev/null");
  expect_one_line_naming(device, "/dev/null");
  EXPECT_NE(device.err.find("not a regular file"), std::string::npos) << device.err;
  const Result missing = run("repro " + path("run.h5") + " " + path("missing.h5"));
  expect_one_line_naming(missing, "missing.h5");
  EXPECT_NE(missing.err.find("no such file"), std::string::npos) << missing.err;
}

// A table fit cannot use is bad input (exit 2, one line naming the file), not a failed fit
// (exit 1), and so is a directory given as the table (issue 19, Messages).
TEST_F(Cli, FitOnATableItCannotUseIsBadInput) {
  std::ofstream(path("short.csv")) << "phi,value,error\n0.6,1,0.1\n0.62,2,0.1\n";
  const Result too_short = run("fit " + path("short.csv") + " --law jam_time");
  expect_one_line_naming(too_short, "short.csv");
  EXPECT_NE(too_short.err.find("expected at least 4 points"), std::string::npos) << too_short.err;
  std::ofstream(path("zero.csv")) << "phi,value,error\n0.6,1,0.1\n0.62,2,0\n0.64,3,0.1\n0.66,4,0.1\n";
  const Result zero_error = run("fit " + path("zero.csv") + " --law jam_time");
  expect_one_line_naming(zero_error, "zero.csv");
  EXPECT_NE(zero_error.err.find("line 3: expected error > 0, got 0"), std::string::npos) << zero_error.err;
  std::ofstream(path("times.csv")) << "phi,t_jam,observed_until\n0.6,,100\n0.62,-5,100\n";
  const Result negative_time = run("fit " + path("times.csv") + " --law jam_time_censored");
  expect_one_line_naming(negative_time, "times.csv");
  EXPECT_NE(negative_time.err.find("line 3: expected t_jam > 0, got -5"), std::string::npos) << negative_time.err;
  fs::create_directories(path("table.csv"));
  const Result directory = run("fit " + path("table.csv") + " --law jam_time");
  expect_one_line_naming(directory, "table.csv");
  EXPECT_NE(directory.err.find("is a directory"), std::string::npos) << directory.err;
  const Result list_directory = run("phase --list " + dir_.string());
  EXPECT_NE(list_directory.err.find("is a directory"), std::string::npos) << list_directory.err;
}

// Per-seed rows: a point's error counts each run's own error (the residual strain's
// resolution floor), not only the scatter over seeds. Seeds that agree by chance (the zeros
// above phi_j3, all ~1e-9) once got errors of ~1e-10, which pinned the law to zero there
// and left the fit undetermined (or, on real sweeps, b biased high: 1.9 for 1.15).
TEST_F(Cli, FitPerSeedCountsEachRunsOwnError) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss(0, 1);
  std::ofstream table(path("seeds.csv"));
  table << "phi,value,error,seed\n";
  for (int k = 0; k <= 9; ++k) {
    const double phi = 0.600 + 0.005 * k, truth = 2.0 * std::pow(0.6495 - phi, 1.2);
    for (int seed = 1; seed <= 4; ++seed) table << phi << "," << truth * (1 + 0.08 * gauss(rng)) << ",1e-5," << seed << "\n";
  }
  for (const double phi : {0.652, 0.655, 0.66, 0.665})
    for (int seed = 1; seed <= 4; ++seed) table << phi << "," << 1e-9 * (1 + 0.1 * gauss(rng)) << ",1e-5," << seed << "\n";
  table.close();
  for (const char* law : {"residual_strain", "residual_strain_log"}) {
    const Result r = run("fit " + path("seeds.csv") + " --law " + law + " --bootstrap 0 -o " + path("fit.json"));
    ASSERT_EQ(r.code, 0) << law << ": " << r.err << r.out;
    std::ifstream in(path("fit.json"));
    const auto fit = nlohmann::json::parse(in);
    const auto& b = fit["parameters"]["b"];
    const auto& phi_j3 = fit["parameters"]["phi_j3"];
    EXPECT_LT(std::abs(b["value"].get<double>() - 1.2), 2 * b["error"].get<double>() + 0.02) << law << ": " << fit.dump();
    EXPECT_LT(std::abs(phi_j3["value"].get<double>() - 0.6495), 2 * phi_j3["error"].get<double>() + 0.001) << law;
  }
}

TEST_F(Cli, TruncatedFile) {
  const auto size = fs::file_size(path("run.h5"));
  fs::copy_file(path("run.h5"), path("cut.h5"));
  fs::resize_file(path("cut.h5"), size / 2);
  expect_one_line_naming(run("classify " + path("cut.h5")), "cut.h5");
  expect_one_line_naming(run("repro " + path("run.h5") + " " + path("cut.h5")), "cut.h5");
}

TEST_F(Cli, MissingDataset) {
  // A packing-like file: no /observables series.
  {
    jammap::RunFileWriter writer(path("bare.h5"), "run");
    writer.write_parameters(jammap::testing::synthetic_scene({}), 1);
    writer.append_snapshot(jammap::testing::tiny_state(0), {});
    writer.commit();
  }
  const Result r = run("classify " + path("bare.h5"));
  expect_one_line_naming(r, "bare.h5");
  EXPECT_NE(r.err.find("missing dataset /observables/plate_position/value"), std::string::npos) << r.err;
}

TEST_F(Cli, EmptyList) {
  std::ofstream(path("runs.txt")) << "# no runs yet\n";
  const Result r = run("phase --list " + path("runs.txt"));
  expect_one_line_naming(r, "runs.txt");
  EXPECT_EQ(run("phase").code, 2);
}

TEST_F(Cli, UnknownOptionAndMissingArguments) {
  EXPECT_EQ(run("classify " + path("run.h5") + " --no-such-flag 1").code, 2);
  EXPECT_EQ(run("repro " + path("run.h5")).code, 2);
  EXPECT_EQ(run("no-such-command").code, 2);
}

TEST_F(Cli, ReproExitCodes) {
  fs::copy_file(path("run.h5"), path("copy.h5"));
  const Result same = run("repro " + path("run.h5") + " " + path("copy.h5"));
  EXPECT_EQ(same.code, 0) << same.err;
  EXPECT_TRUE(nlohmann::json::parse(same.out)["identical"].get<bool>());
  jammap::testing::SyntheticRun other;
  other.t_max = 20;
  other.displacement = [](double t) { return 0.3 * (1 - std::exp(-t)) + (t > 10 ? 1e-12 : 0); };
  jammap::testing::write_synthetic_run(path("other.h5"), other);
  const Result differ = run("repro " + path("run.h5") + " " + path("other.h5"));
  EXPECT_EQ(differ.code, 1);
  const auto j = nlohmann::json::parse(differ.out);
  EXPECT_EQ(j["first_difference"]["path"], "/observables/plate_position/value");
  EXPECT_EQ(j["first_difference"]["index"], nlohmann::json({1001, 0}));
}

TEST_F(Cli, OutputFileIsWrittenWholeAndHoldsTheThresholds) {
  const Result r = run("classify " + path("run.h5") + " --slip-strain 0.01 -o " + path("out.json"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  std::ifstream in(path("out.json"));
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["regime"], "Slip & Jam");
  EXPECT_DOUBLE_EQ(j["thresholds"]["slip_strain"].get<double>(), 0.01);
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  }
}

// Real engine runs (draft fidelity, 8 x 8 x 8, 20 τ; ~4 s together on one core):
// a dense packing responds elastically, a dilute one flows.
TEST(CliRealRuns, DenseJamsAndDiluteFlows) {
  const fs::path dir = fs::temp_directory_path() / "jamana_real_runs";
  fs::create_directories(dir);
  auto simulate = [&](double phi) {
    const fs::path scene = dir / ("phi" + std::to_string(phi) + ".json");
    const fs::path out = dir / ("phi" + std::to_string(phi) + ".h5");
    std::ofstream(scene) << nlohmann::json{
        {"fidelity", "draft"},
        {"system", {{"phi", phi}, {"seed", 1}}},
        {"contact", {{"mu", 0.8}}},
        {"protocol", {{"type", "constant"}, {"sigma", 0.5}}},
        {"stop",
         {{"t_max", 20}}}}.dump();
    const std::string command =
        std::string(JAMSIM_EXE) + " run " + scene.string() + " -o " + out.string() + " 2>/dev/null";
    EXPECT_EQ(std::system(command.c_str()), 0);
    const Result r = run("classify " + out.string());
    EXPECT_EQ(r.code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  const auto dense = simulate(0.655);
  EXPECT_EQ(dense["regime"], "Jam") << dense["reason"];
  const auto dilute = simulate(0.56);
  EXPECT_EQ(dilute["regime"], "Flow") << dilute["reason"];
  EXPECT_TRUE(dilute["censored"].get<bool>());
  fs::remove_all(dir);
}

}  // namespace

// Every command of the table answers --help (exit 0, its own usage line, an example, the exit
// codes, the doc page) and --version.
TEST(CliTable, EveryCommandAnswersHelpAndVersion) {
  const Result all = run("--help");
  ASSERT_EQ(all.code, 0);
  int commands = 0;
  for (const char* name : {"repro", "classify", "contacts", "fit", "phase", "propose", "response", "cycle", "early-stop",
                           "collision", "hessian", "export"}) {
    EXPECT_NE(all.out.find(std::string("  ") + name + " "), std::string::npos) << name << " missing from usage";
    const Result help = run(std::string(name) + " --help");
    EXPECT_EQ(help.code, 0) << name << ": " << help.err;
    EXPECT_EQ(help.out.rfind(std::string("usage: jamana ") + name + " ", 0), 0u) << help.out;
    // An example of this command, the exit codes and the doc page (issue 19, Help).
    EXPECT_NE(help.out.find(std::string("example:\n  jamana ") + name + " "), std::string::npos) << help.out;
    EXPECT_NE(help.out.find("exit codes: 0 ok, "), std::string::npos) << help.out;
    EXPECT_NE(help.out.find("2 bad input"), std::string::npos) << help.out;
    EXPECT_NE(help.out.find(std::string("docs/analysis.md, section `") + name + "`"), std::string::npos) << help.out;
    const Result version = run(std::string(name) + " --version");
    EXPECT_EQ(version.code, 0) << name;
    EXPECT_EQ(version.out.rfind("jamana ", 0), 0u) << version.out;
    ++commands;
  }
  EXPECT_EQ(commands, 12);
}

// A threshold out of its range is bad input naming the flag and the bound, from the one
// table of thresholds; classify's --help lists every threshold with its range.
TEST_F(Cli, ThresholdOutOfRangeNamesTheFlag) {
  const Result r = run("classify " + path("run.h5") + " --steady-ratio 0.5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--steady-ratio: expected >= 1, got 0.5"), std::string::npos) << r.err;
  const Result p = run("phase " + path("run.h5") + " --block-time 0");
  EXPECT_EQ(p.code, 2);
  EXPECT_NE(p.err.find("--block-time: expected > 0, got 0"), std::string::npos) << p.err;
  const Result help = run("classify --help");
  for (const char* flag : {"--block-time", "--arrest-displacement", "--arrest-hold", "--flow-velocity",
                           "--steady-ratio", "--steady-duration", "--slip-strain", "--until"}) {
    EXPECT_NE(help.out.find(flag), std::string::npos) << flag;
  }
}

// -o never replaces an input (the run file, a list) or a directory (issue 19).
TEST_F(Cli, OutputThatNamesAnInputOrADirectoryIsRefused) {
  const auto size = fs::file_size(path("run.h5"));
  expect_one_line_naming(run("classify " + path("run.h5") + " -o " + path("run.h5")), "run.h5");
  EXPECT_EQ(fs::file_size(path("run.h5")), size);
  std::ofstream(path("list.txt")) << path("run.h5") << "\n";
  expect_one_line_naming(run("phase --list " + path("list.txt") + " -o " + path("list.txt")), "list.txt");
  expect_one_line_naming(run("classify " + path("run.h5") + " -o " + dir_.string()), dir_.filename().string());
}
