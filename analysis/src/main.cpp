// jamana: analysis of jamsim run files. Bad input of any kind is one line on
// stderr and exit code 2, so that workflow rules fail loudly and legibly.
#include <iostream>
#include <string>
#include <vector>

#include "command_line.h"
#include "commands.h"
#include "hdf5_file.h"
#include "input_error.h"
#include "run_file.h"

namespace {

using jammap::analysis::Command;
using jammap::analysis::kCommands;

std::string usage() {
  std::string out = "usage: jamana <command> [arguments] [-o FILE] [--human]\n";
  for (const Command& c : kCommands) {
    out += "  " + std::string(c.name) + " " + std::string(c.synopsis) + "\n      " + std::string(c.summary) + "\n";
  }
  out += "  --version\n      version and git revision\n";
  out += "jamana COMMAND --help for one command (--version works there too); exit codes: 0 ok, 1 repro found a difference, 2 bad input;\n"
         "see docs/analysis.md\n";
  return out;
}

// Exit 1 is a negative answer, for the commands that have one (docs/analysis.md).
std::string_view negative_answer(std::string_view name) {
  if (name == "repro") return "1 the files differ, ";
  if (name == "fit") return "1 no fit in these data (the JSON says why), ";
  return "";
}

std::string command_help(const Command& c) {
  std::string out = "usage: jamana " + std::string(c.name) + " " + std::string(c.synopsis) +
                    " [-o FILE] [--human]\n  " + std::string(c.summary) + "\n";
  if (c.options_help) out += c.options_help();
  out += "example:\n  " + std::string(c.example) + "\n";
  out += "exit codes: 0 ok, " + std::string(negative_answer(c.name)) +
         "2 bad input (one line on stderr naming the file or flag)\n";
  return out + "every option and output: docs/analysis.md, section `" + std::string(c.name) + "`\n";
}

bool asks_for_help(const std::vector<std::string>& args) {
  return args.size() == 1 && (args[0] == "--help" || args[0] == "-h");
}

bool asks_for_version(const std::vector<std::string>& args) { return args.size() == 1 && args[0] == "--version"; }

void print_version() {
  std::cout << "jamana " << jammap::jammap_version() << " (" << jammap::jammap_git_revision() << ")\n";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace jammap::analysis;
  jammap::h5::quiet_hdf5();
  if (argc < 2) {
    std::cerr << usage();
    return 2;
  }
  const std::string command = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  try {
    for (const Command& c : kCommands) {
      if (c.name != command) continue;
      if (asks_for_help(args)) {
        std::cout << command_help(c);
        return 0;
      }
      if (asks_for_version(args)) {
        print_version();
        return 0;
      }
      return c.run(args);
    }
    if (command == "--version") {
      print_version();
      return 0;
    }
    if (command == "-h" || command == "--help" || command == "help") {
      std::cout << usage();
      return 0;
    }
    std::cerr << "jamana: unknown command \"" << command << "\"\n" << usage();
    return 2;
  } catch (const std::exception& e) {
    // InputError, UsageError and output failures alike: one line, exit 2.
    std::cerr << "jamana " << command << ": " << e.what() << "\n";
    return 2;
  }
}
