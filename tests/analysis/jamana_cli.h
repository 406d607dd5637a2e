// Running the jamana executable from the analysis tests: exit code, stdout, stderr.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace jammap::testing {

struct JamanaResult {
  int code = -1;
  std::string out, err;
};

// `jamana ARGUMENTS`; stderr goes through a per-process file so that parallel tests
// do not share it.
inline JamanaResult run_jamana(const std::string& arguments) {
  const std::filesystem::path err_file =
      std::filesystem::temp_directory_path() / ("jamana_test_err_" + std::to_string(::getpid()));
  const std::string command = std::string(JAMANA_EXE) + " " + arguments + " 2>" + err_file.string();
  JamanaResult r;
  FILE* pipe = ::popen(command.c_str(), "r");
  std::array<char, 4096> buffer{};
  for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0;) r.out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_file);
  r.err.assign(std::istreambuf_iterator<char>(in), {});
  std::filesystem::remove(err_file);
  return r;
}

// Bad input: exit 2 and exactly one line naming the file and saying what is wrong.
inline void expect_one_line(const JamanaResult& r, const std::string& file, const std::string& what) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
}

}  // namespace jammap::testing
