// jamsim: the jammap engine's command line.
//   jamsim check SCENE                     validate only
//   jamsim prepare SCENE -o packing.h5     frictionless preparation
//   jamsim run SCENE [--from FILE] [--resume] -o run.h5   (--resume: continue from
//                                                          run.state.h5 if present)
//   jamsim batch LIST [--resume] [--threads N]  one `run` per line of LIST: SCENE FROM OUT
// Exit codes: 0 ok, 2 bad input (one line on stderr), 3 numerical failure.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "batch.h"
#include "commands.h"
#include "output_path.h"
#include "run_file.h"
#include "scene_json.h"

namespace {

constexpr const char* usage =
    "usage: jamsim check SCENE [--print]   (--print: the effective scene as JSON)\n"
    "       jamsim prepare SCENE [--threads N] -o PACKING.h5\n"
    "       jamsim run SCENE [--from PACKING.h5|RUN.h5] [--resume] [--threads N] -o RUN.h5\n"
    "       jamsim batch LIST [--resume] [--threads N]   (LIST: one 'SCENE FROM|- RUN.h5' per line)\n"
    "       jamsim --version\n";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Arguments {
  std::string command, scene, output, from;
  bool resume = false;
  bool print = false;
  int threads = 1;
};

int parse_threads(const std::string& text) {
  std::size_t used = 0;
  int n = 0;
  try {
    n = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || n < 1 || n > 256)
    throw UsageError("--threads: expected an integer in [1, 256], got '" + text + "'");
  return n;
}

Arguments parse_arguments(const std::vector<std::string>& args) {
  if (args.empty()) throw UsageError("expected a command (check, prepare, run, batch)");
  Arguments a;
  a.command = args[0];
  if (a.command != "check" && a.command != "prepare" && a.command != "run" && a.command != "batch")
    throw UsageError("unknown command '" + a.command + "' (expected check, prepare, run or batch)");
  const bool runs = a.command == "run" || a.command == "batch";
  for (std::size_t k = 1; k < args.size(); ++k) {
    const std::string& arg = args[k];
    auto value = [&](const char* flag) -> std::string {
      if (k + 1 >= args.size()) throw UsageError(std::string(flag) + ": expected a value");
      return args[++k];
    };
    if ((arg == "-o" || arg == "--output") && a.command != "batch")
      a.output = value("-o");
    else if (arg == "--from" && a.command == "run")
      a.from = value("--from");
    else if (arg == "--print" && a.command == "check")
      a.print = true;
    else if (arg == "--resume" && runs)
      a.resume = true;
    else if (arg == "--threads" && a.command != "check")
      a.threads = parse_threads(value("--threads"));
    else if (!arg.empty() && arg[0] == '-')
      throw UsageError("unknown option '" + arg + "' for " + a.command);
    else if (a.scene.empty())
      a.scene = arg;
    else
      throw UsageError("unexpected argument '" + arg + "'");
  }
  if (a.scene.empty()) throw UsageError(a.command + (a.command == "batch" ? ": expected a batch list" : ": expected a scene file"));
  if (a.command != "check" && a.command != "batch" && a.output.empty()) throw UsageError(a.command + ": expected -o OUTPUT");
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    std::fputs(usage, stdout);
    return 0;
  }
  if (!args.empty() && args[0] == "--version") {
    std::printf("jamsim %s (%s)\n", jammap::jammap_version().c_str(), jammap::jammap_git_revision().c_str());
    return 0;
  }
  try {
    const Arguments a = parse_arguments(args);
    if (a.command == "batch") return jammap::batch_command(jammap::read_batch_list(a.scene), a.resume, a.threads);
    if (!a.output.empty()) jammap::check_output_path(a.output, {a.scene, a.from});
    const jammap::Scene scene = jammap::load_scene(a.scene);
    if (a.command == "check") {
      if (a.print)
        std::printf("%s\n", jammap::scene_to_json(scene).dump(2).c_str());
      else
        std::printf("%s: ok\n", a.scene.c_str());
    } else if (a.command == "prepare") {
      jammap::prepare_command(scene, a.output, a.threads);
    } else {
      jammap::run_command(scene, a.from, a.output, a.resume, a.threads);
    }
    return 0;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "jamsim: %s\n%s", e.what(), usage);
    return 2;
  } catch (const jammap::NumericalError& e) {
    std::fprintf(stderr, "jamsim: numerical failure: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    // Scene, file and argument errors: one line naming the field or file.
    std::fprintf(stderr, "jamsim: %s\n", e.what());
    return 2;
  }
}
