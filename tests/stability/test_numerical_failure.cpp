// NaN or Inf anywhere: exit code 3, a message with step, particle and quantity, no
// output file, and the last checkpoint kept so the run can be resumed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

TEST(NumericalFailure, NanExitsThreeAndKeepsTheCheckpoint) {
  const fs::path dir = fs::temp_directory_path() / ("jammap_nan_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "scene.json") << R"({"system": {"box": [6, 6, 5], "phi": 0.62, "seed": 2},
    "prepare": {"t_grow": 1, "t_relax_max": 1},
    "protocol": {"type": "constant", "sigma": 0.5},
    "stop": {"t_max": 0.5},
    "output": {"series_interval": 0.01, "checkpoint_interval": 0.1}})";
  const std::string run =
      std::string(JAMSIM_EXE) + " run " + (dir / "scene.json").string() + " -o " + (dir / "run.h5").string();
  // Poisoned at step 2345: after the checkpoint of step 2000, caught at the next
  // series row (step 2400).
  const std::string cmd = "JAMMAP_FAULT_NAN_AT_STEP=2345 " + run + " 2> " + (dir / "err.txt").string();
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3);
  std::ifstream in(dir / "err.txt");
  const std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(err.find("step 2400"), std::string::npos) << err;
  EXPECT_NE(err.find("particle 0"), std::string::npos) << err;
  EXPECT_NE(err.find("not finite"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir / "run.h5"));
  EXPECT_TRUE(fs::exists(dir / "run.state.h5"));
  // The kept checkpoint resumes to a complete run (the fault is not injected again).
  EXPECT_EQ(std::system((run + " --resume 2>/dev/null").c_str()), 0);
  EXPECT_TRUE(fs::exists(dir / "run.h5"));
  EXPECT_FALSE(fs::exists(dir / "run.state.h5"));
  fs::remove_all(dir);
}

}  // namespace
