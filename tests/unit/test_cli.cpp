// jamsim as a user meets it: exit codes, one-line errors, no half-written output.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code;
  std::string err;
};

Result jamsim(const std::string& args) {
  const fs::path err = fs::temp_directory_path() / ("jamsim_err_" + std::to_string(::getpid()));
  const std::string cmd = std::string(JAMSIM_EXE) + " " + args + " 2> " + err.string() + " > /dev/null";
  const int status = std::system(cmd.c_str());
  std::ifstream in(err);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove(err);
  return {WEXITSTATUS(status), text};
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

}  // namespace
