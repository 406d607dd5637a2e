// The shape every jamana subcommand shares: positional arguments, `--name value`
// options declared with defaults (so unknown or malformed flags are bad input),
// and the output rule: JSON to stdout or `-o FILE` (written atomically), and with
// `--human` a short summary on stdout instead of the JSON there.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace jammap::analysis {

// Bad usage (unknown flag, missing argument): one line, exit 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class CommandLine {
 public:
  // `args` excludes the program and subcommand names. `numeric` and `text` list the
  // options the subcommand accepts, with their defaults.
  CommandLine(const std::vector<std::string>& args, std::map<std::string, double> numeric,
              std::map<std::string, std::string> text = {});

  const std::vector<std::string>& positional() const { return positional_; }
  double number(const std::string& name) const { return numeric_.at(name); }
  const std::string& text(const std::string& name) const { return text_.at(name); }
  bool human() const { return human_; }
  const std::string& output_path() const { return output_; }
  // All numeric options with their effective values: stored in outputs.
  const std::map<std::string, double>& numbers() const { return numeric_; }

 private:
  std::vector<std::string> positional_;
  std::map<std::string, double> numeric_;
  std::map<std::string, std::string> text_;
  bool human_ = false;
  std::string output_;
};

// Writes `text` to `path` as `path.tmp.<pid>` + fsync + rename: readers never see
// half a file. Throws std::runtime_error naming the path.
void write_file_atomically(const std::string& path, const std::string& text);

// JSON to -o FILE or stdout; the human summary to stdout when asked for.
void emit(const CommandLine& cli, const nlohmann::json& result, const std::string& human_summary);

}  // namespace jammap::analysis
