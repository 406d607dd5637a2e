// jamsim as a user meets it: exit codes, one-line errors, no half-written output.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code;
  std::string err;
  std::string out;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

Result jamsim(const std::string& args) {
  const fs::path err = fs::temp_directory_path() / ("jamsim_err_" + std::to_string(::getpid()));
  const fs::path out = fs::temp_directory_path() / ("jamsim_out_" + std::to_string(::getpid()));
  const std::string cmd = std::string(JAMSIM_EXE) + " " + args + " 2> " + err.string() + " > " + out.string();
  const int status = std::system(cmd.c_str());
  Result r{WEXITSTATUS(status), slurp(err), slurp(out)};
  fs::remove(err);
  fs::remove(out);
  return r;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("jamsim_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

fs::path write_scene(const std::string& name, const std::string& json) {
  const fs::path p = scratch(name);
  std::ofstream(p) << json;
  return p;
}

void expect_rejected(const std::string& json, const std::string& field) {
  const fs::path scene = write_scene("bad.json", json);
  const fs::path out = scratch("bad.h5");
  fs::remove(out);
  const Result r = jamsim("run " + scene.string() + " -o " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(field), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  EXPECT_FALSE(fs::exists(out));
  for (const auto& entry : fs::directory_iterator(out.parent_path()))
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
}

TEST(Cli, RejectsBadScenesWithFieldPathAndNoOutput) {
  expect_rejected(R"({"system": {"phi": 0.75}})", "system.phi");
  expect_rejected(R"({"system": {"phi": 0}})", "system.phi");
  expect_rejected(R"({"contact": {"k_n": -1}})", "contact.k_n");
  expect_rejected(R"({"integration": {"dt": 1e-3}})", "integration.dt");
  expect_rejected(R"({"contact": {"mu": "high"}})", "contact.mu");
  expect_rejected(R"({"protocol": {"sigmaa": 1}})", "protocol.sigmaa");
  expect_rejected(R"({"system": )", "invalid JSON");
}

// Issue 19: inputs that crashed or ran silently empty are one-line errors, exit 2.
TEST(Cli, DeepNestingAndStepOverflowAreBadInput) {
  const std::string deep(70000, '[');
  expect_rejected(R"({"system": {"box": )" + deep + std::string(70000, ']') + "}}", "system.box");
  expect_rejected(R"({"stop": {"t_max": 1e16, "early": true}})", "stop.t_max");
  expect_rejected(R"({"stop": {"t_max": 1e-7}})", "stop.t_max");
}

// -o never replaces an input, a directory or a device, and a bad -o fails before any work.
TEST(Cli, OutputThatIsAnInputADirectoryOrADeviceIsRefused) {
  const fs::path scene = write_scene("o.json", R"({"system": {"box": [4, 4, 4], "phi": 0.3}, "stop": {"t_max": 0.01}})");
  const std::string before = [&] { std::ifstream in(scene); return std::string(std::istreambuf_iterator<char>(in), {}); }();
  for (const std::string& out : {scene.string(), scene.parent_path().string(), std::string("/dev/null"),
                                 (scene.parent_path() / "no_such_dir" / "x.h5").string()}) {
    const Result r = jamsim("run " + scene.string() + " -o " + out);
    EXPECT_EQ(r.exit_code, 2) << out << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
  }
  const std::string after = [&] { std::ifstream in(scene); return std::string(std::istreambuf_iterator<char>(in), {}); }();
  EXPECT_EQ(before, after);
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

TEST(Cli, TimeStepAboveBoundNamesTheBound) {
  const fs::path scene = write_scene("dt.json", R"({"integration": {"dt": 1e-3}})");
  const Result r = jamsim("check " + scene.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("9.129e-04"), std::string::npos) << r.err;
}

TEST(Cli, CheckAcceptsTheExamples) {
  for (const char* name : {"collision.json", "shear.json"}) {
    const Result r = jamsim(std::string("check ") + JAMMAP_SOURCE_DIR + "/examples/" + name);
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
  }
}

TEST(Cli, CheckPrintsTheEffectiveScene) {
  const fs::path scene = write_scene("preset.json", R"({"fidelity": "draft", "contact": {"k_n": 3e4}})");
  const std::string cmd = std::string(JAMSIM_EXE) + " check " + scene.string() + " --print";
  std::string text;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[4096];
    while (std::fgets(buf, sizeof buf, p)) text += buf;
    EXPECT_EQ(::pclose(p), 0);
  }
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["contact"]["k_n"], 3e4);                                // explicit wins
  EXPECT_EQ(j["system"]["box"], nlohmann::json::array({8, 8, 8}));    // from the draft preset
  EXPECT_EQ(j["integration"]["dt_over_tc"], 1.0 / 25);
  EXPECT_EQ(jamsim("run " + scene.string() + " --print -o x.h5").exit_code, 2);  // check only
}

TEST(Cli, BadArgumentsExitTwo) {
  EXPECT_EQ(jamsim("").exit_code, 2);
  EXPECT_EQ(jamsim("fly scene.json").exit_code, 2);
  EXPECT_EQ(jamsim(std::string("run ") + JAMMAP_SOURCE_DIR + "/examples/collision.json").exit_code, 2);  // no -o
  EXPECT_EQ(jamsim(std::string("run ") + JAMMAP_SOURCE_DIR + "/examples/collision.json -o x.h5 --bogus").exit_code, 2);
  const Result missing = jamsim("check /nonexistent/scene.json");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("/nonexistent/scene.json"), std::string::npos);
}

TEST(Cli, RunFromANonHdf5FileFailsCleanly) {
  const fs::path junk = write_scene("junk.h5", "not hdf5");
  const fs::path out = scratch("from_junk.h5");
  const Result r = jamsim(std::string("run ") + JAMMAP_SOURCE_DIR + "/examples/collision.json --from " + junk.string() +
                          " -o " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(junk.string()), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, CollisionExampleWritesAnH5mdFile) {
  const fs::path out = scratch("collision.h5");
  const Result r = jamsim(std::string("run ") + JAMMAP_SOURCE_DIR + "/examples/collision.json -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(out));
  // h5py, as a user would open it: H5MD version and creator in place.
  const std::string check =
      "/usr/bin/python3 -c \"import h5py,sys; f=h5py.File(sys.argv[1]); "
      "assert list(f['h5md'].attrs['version'])==[1,1]; "
      "assert f['h5md/creator'].attrs['name']==b'jammap'; "
      "assert f['particles/grains/position/value'].shape[1:]==(2,3)\" " +
      out.string();
  EXPECT_EQ(std::system(check.c_str()), 0);
}

// `jamsim batch`: each line is exactly a `jamsim run`, each output committed on its own.
// h5diff's exit code: 0 when the files hold the same physics (timing excluded).
int physics_diff(const fs::path& a, const fs::path& b) {
  const std::string cmd = "h5diff -q --exclude-path /jammap/timing " + a.string() + " " + b.string();
  return WEXITSTATUS(std::system(cmd.c_str()));
}

TEST(Cli, BatchRunsEqualSeparateRuns) {
  const std::string scene = std::string(JAMMAP_SOURCE_DIR) + "/examples/collision.json";
  const fs::path single = scratch("single.h5"), first = scratch("batch_a.h5"), second = scratch("batch_b.h5");
  for (const auto& p : {single, first, second}) fs::remove(p);
  ASSERT_EQ(jamsim("run " + scene + " -o " + single.string()).exit_code, 0);
  const fs::path list = write_scene("list.txt", "# scene from output\n" + scene + " - " + first.string() +
                                                   "\n\n" + scene + " - " + second.string() + "  # again\n");
  const Result r = jamsim("batch " + list.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(physics_diff(single, first), 0);
  EXPECT_EQ(physics_diff(single, second), 0);
  // --resume keeps complete outputs: nothing is rewritten.
  const auto stamp = fs::last_write_time(first);
  ASSERT_EQ(jamsim("batch " + list.string() + " --resume").exit_code, 0);
  EXPECT_EQ(fs::last_write_time(first), stamp);
}

TEST(Cli, BatchFailureOfOneRunLeavesTheOthers) {
  const std::string scene = std::string(JAMMAP_SOURCE_DIR) + "/examples/collision.json";
  const fs::path junk = write_scene("junk_packing.h5", "not hdf5");
  const fs::path bad = scratch("batch_bad.h5"), good = scratch("batch_good.h5");
  fs::remove(bad);
  fs::remove(good);
  const fs::path list = write_scene("list_fail.txt", scene + " " + junk.string() + " " + bad.string() + "\n" +
                                                         scene + " - " + good.string() + "\n");
  const Result r = jamsim("batch " + list.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bad.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 of 2 runs failed"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(bad));
  EXPECT_TRUE(fs::exists(good));
}

TEST(Cli, BatchListIsCheckedBeforeAnyRun) {
  const std::string scene = std::string(JAMMAP_SOURCE_DIR) + "/examples/collision.json";
  const fs::path out = scratch("never.h5");
  fs::remove(out);
  const fs::path bad_bad = write_scene("bad_scene.json", R"({"contact": {"k_n": -1}})");
  const std::pair<std::string, std::string> cases[] = {
      {scene + " - " + out.string() + "\n" + scene + " " + out.string() + "\n", "list.txt:2: expected SCENE FROM OUTPUT"},
      {scene + " - " + out.string() + "\n" + scene + " - " + out.string() + "\n", "appears twice"},
      {scene + " - " + out.string() + "\n" + bad_bad.string() + " - x.h5\n", "list.txt:2: " + bad_bad.string() + ": contact.k_n"},
      {"# nothing\n", "expected at least one run"},
  };
  for (const auto& [text, message] : cases) {
    const fs::path list = write_scene("list.txt", text);
    const Result r = jamsim("batch " + list.string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  EXPECT_EQ(jamsim("batch").exit_code, 2);
  EXPECT_EQ(jamsim("batch " + scratch("list.txt").string() + " -o x.h5").exit_code, 2);
}

// ---- issue 19: help, parsing, and the weaker bad-input cases ----------------------

const std::string kCollision = std::string(JAMMAP_SOURCE_DIR) + "/examples/collision.json";

TEST(Cli, EveryCommandAnswersHelpWithAnExampleExitCodesAndTheDocs) {
  for (const std::string command : {"", "check ", "prepare ", "run ", "settle ", "batch "}) {
    const Result r = jamsim(command + "--help");
    EXPECT_EQ(r.exit_code, 0) << command << r.err;
    EXPECT_NE(r.out.find("example"), std::string::npos) << command << r.out;
    EXPECT_NE(r.out.find("exit codes"), std::string::npos) << command << r.out;
    EXPECT_NE(r.out.find("docs/engine.md"), std::string::npos) << command << r.out;
    EXPECT_NE(r.out.find("128+N"), std::string::npos) << command << r.out;
  }
  EXPECT_NE(jamsim("run --help").out.find("--resume"), std::string::npos);
  EXPECT_EQ(jamsim("run " + kCollision + " -h").exit_code, 0);  // help wins over the rest
}

TEST(Cli, VersionAfterAnyCommand) {
  for (const std::string command : {"", "check ", "prepare ", "run ", "settle ", "batch "}) {
    const Result r = jamsim(command + "--version");
    EXPECT_EQ(r.exit_code, 0) << command;
    EXPECT_EQ(r.out.rfind("jamsim ", 0), 0u) << command << r.out;
  }
}

// A repeated option is an error, not a silent choice of the last; so is -o for check.
TEST(Cli, RepeatedOptionsAndCheckOutputAreRefused) {
  const fs::path a = scratch("a.h5"), b = scratch("b.h5");
  const std::pair<std::string, std::string> cases[] = {
      {"run " + kCollision + " -o " + a.string() + " -o " + b.string(), "-o given twice"},
      {"run " + kCollision + " --from x.h5 --from y.h5 -o " + a.string(), "--from given twice"},
      {"run " + kCollision + " --threads 1 --threads 2 -o " + a.string(), "--threads given twice"},
      {"check " + kCollision + " -o " + a.string(), "-o is not an option of check"},
      {"run " + kCollision + " " + kCollision + " -o " + a.string(), "unexpected argument"},
      {"run " + kCollision + " --settled x.h5 --settled y.h5 -o " + a.string(), "--settled given twice"},
      {"run " + kCollision + " --from x.h5 --settled y.h5 -o " + a.string(), "--from and --settled both given"},
      {"settle " + kCollision + " --resume -o " + a.string(), "unknown option '--resume' for settle"},
      {"settle " + kCollision + " --settled x.h5 -o " + a.string(), "unknown option '--settled' for settle"},
      {"settle " + kCollision, "settle: expected -o OUTPUT"},
      // a scene without a settle that waits for the arrest test has nothing to share
      {"settle " + kCollision + " -o " + a.string(), "no settle that waits for the arrest test"},
  };
  for (const auto& [args, message] : cases) {
    const Result r = jamsim(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
    EXPECT_FALSE(fs::exists(a) || fs::exists(b));
  }
}

TEST(Cli, ThreadsAboveTheCpusWarn) {
  const Result r = jamsim("run /nonexistent/scene.json --threads 256 -o " + scratch("t.h5").string());
  EXPECT_NE(r.err.find("warning: --threads 256 is more than the"), std::string::npos) << r.err;
  EXPECT_EQ(jamsim("run /nonexistent/scene.json --threads 1 -o " + scratch("t.h5").string()).err.find("warning"),
            std::string::npos);
}

TEST(Cli, DuplicateKeysCoincidentAndDeeplyOverlappingGrainsAndHugeBoxesAreBadInput) {
  expect_rejected(R"({"stop": {"t_max": 1, "t_max": 2}})", "\"t_max\" appears twice");
  expect_rejected(R"({"system": {"box": [4, 4, 4]}, "system": {"box": [5, 5, 5]}})", "\"system\" appears twice");
  const std::string grains = R"({"system": {"box": [4, 4, 4], "particles": [{"position": [1, 1, 1]}, )";
  expect_rejected(grains + R"({"position": [1, 1, 1]}]}})", "system.particles[1].position: expected a grain apart");
  expect_rejected(grains + R"({"position": [1.1, 1, 1]}]}})", "an overlap of 0.9 D");
  // Across the periodic boundary: x = 0.05 and x = 3.95 are 0.1 apart.
  expect_rejected(R"({"system": {"box": [4, 4, 4], "particles": [{"position": [0.05, 1, 1]}, {"position": [3.95, 1, 1]}]}})",
                  "system.particles[1].position");
  expect_rejected(R"({"system": {"box": [100000, 100000, 10000]}})", "system.box: expected a box of at most 1e+08 grains");
  // A modest overlap (0.2 D) is a start the contact law handles.
  const fs::path ok = write_scene("ok.json", grains + R"({"position": [1.8, 1, 1]}]}})");
  EXPECT_EQ(jamsim("check " + ok.string()).exit_code, 0);
}

TEST(Cli, DirectoryAsTheSceneIsNamed) {
  const fs::path dir = scratch("a_directory");
  fs::create_directories(dir);
  const Result r = jamsim("check " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(dir.string() + ": is a directory"), std::string::npos) << r.err;
}

TEST(Cli, CorruptCheckpointSaysItIsTheCheckpointAndWhatToDo) {
  const fs::path out = scratch("cp.h5"), checkpoint = scratch("cp.state.h5");
  fs::remove(out);
  std::ofstream(checkpoint) << "not a checkpoint";
  const Result r = jamsim("run " + kCollision + " --resume -o " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(checkpoint.string() + ": unusable checkpoint"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("remove it to start the run afresh"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out));
  fs::remove(checkpoint);
}

// One summary line at the end: what was written, simulated time, steps, wall time, why.
TEST(Cli, RunAndBatchEndWithASummaryLine) {
  const fs::path out = scratch("summary#1.h5");  // a '#' inside a path is not a comment
  fs::remove(out);
  const Result run = jamsim("run " + kCollision + " -o '" + out.string() + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("jamsim run: wrote " + out.string() + ": t = "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find(" steps, "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find(" s wall; stopped: t_max reached"), std::string::npos) << run.out;
  EXPECT_TRUE(fs::exists(scratch("summary#1.timing.json")));
  fs::remove(out);
  const fs::path list = write_scene("hash_list.txt", kCollision + " - " + out.string() + "  # a comment\n");
  const Result batch = jamsim("batch " + list.string());
  ASSERT_EQ(batch.exit_code, 0) << batch.err;
  EXPECT_TRUE(fs::exists(out));
  EXPECT_NE(batch.out.find("jamsim batch: 1 of 1 runs written, 0 failed"), std::string::npos) << batch.out;
}

}  // namespace
