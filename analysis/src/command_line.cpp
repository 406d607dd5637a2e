#include "command_line.h"

#include "output_path.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>

namespace jammap::analysis {

CommandLine::CommandLine(const std::vector<std::string>& args, std::map<std::string, double> numeric,
                         std::map<std::string, std::string> text)
    : numeric_(std::move(numeric)), text_(std::move(text)) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--human") {
      human_ = true;
      continue;
    }
    const bool is_output = arg == "-o" || arg == "--output";
    if (!is_output && (arg.size() < 3 || arg.compare(0, 2, "--") != 0)) {
      positional_.push_back(arg);
      continue;
    }
    if (i + 1 >= args.size()) throw UsageError(arg + ": expected a value after it");
    const std::string& value = args[++i];
    if (is_output) {
      output_ = value;
      continue;
    }
    const std::string name = arg.substr(2);
    if (auto found = numeric_.find(name); found != numeric_.end()) {
      std::size_t used = 0;
      double parsed = 0;
      try {
        parsed = std::stod(value, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != value.size() || !std::isfinite(parsed)) {
        throw UsageError(arg + ": expected a finite number, got \"" + value + "\"");
      }
      found->second = parsed;
    } else if (auto found_text = text_.find(name); found_text != text_.end()) {
      found_text->second = value;
    } else {
      std::string known;
      for (const auto& [key, unused] : numeric_) known += " --" + key;
      for (const auto& [key, unused] : text_) known += " --" + key;
      throw UsageError(arg + ": unknown option (expected one of -o --human" + known + ")");
    }
  }
  // Before any work: an -o that names an input (a run file, a list, a table), a directory
  // or a device is refused, and so is one in a directory that cannot be written.
  if (!output_.empty()) {
    std::vector<std::string> inputs = positional_;
    for (const auto& [key, value] : text_) inputs.push_back(value);
    try {
      check_output_path(output_, inputs);
    } catch (const std::exception& e) {
      throw UsageError("-o " + std::string(e.what()));
    }
  }
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error(path + ": cannot create " + temporary + ": " + std::strerror(errno));
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      ::close(fd);
      ::unlink(temporary.c_str());
      throw std::runtime_error(path + ": cannot write: " + reason);
    }
    written += static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  const bool closed = ::close(fd) == 0;
  if (!synced || !closed || std::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(temporary.c_str());
    throw std::runtime_error(path + ": cannot publish: " + reason);
  }
}

void emit(const CommandLine& cli, const nlohmann::json& result, const std::string& human_summary) {
  const std::string text = result.dump(2) + "\n";
  if (!cli.output_path().empty()) write_file_atomically(cli.output_path(), text);
  if (cli.human()) {
    std::cout << human_summary;
    if (!human_summary.empty() && human_summary.back() != '\n') std::cout << '\n';
  } else if (cli.output_path().empty()) {
    std::cout << text;
  }
  std::cout.flush();
}

}  // namespace jammap::analysis
