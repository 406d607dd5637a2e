// jamsim: the jammap engine's command line (docs/engine.md).
//   jamsim check SCENE [--print]            validate only
//   jamsim prepare SCENE -o packing.h5      frictionless preparation
//   jamsim run SCENE [--from FILE | --settled STATE] [--resume] -o run.h5
//   jamsim settle SCENE [--from FILE] -o STATE.h5   a rotate run's settle, its end state
//   jamsim batch LIST [--resume] [--threads N]  one `run` per line of LIST: SCENE FROM OUT
//   jamsim [COMMAND] --help | --version
// Exit codes: 0 ok, 2 bad input (one line on stderr), 3 numerical failure, 4 an output
// that could not be written (disk full), 128 + N after signal N (SIGTERM, SIGINT, SIGHUP).
//
// The parser is by hand: five subcommands with seven options, every rule of which
// (repeats refused, options per command, help per command) is tested in
// tests/unit/test_cli.cpp; docs/architecture.md says why not CLI11 yet.
#include <malloc.h>
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "batch.h"
#include "commands.h"
#include "interrupt.h"
#include "output_error.h"
#include "output_path.h"
#include "run_file.h"
#include "scene_json.h"

namespace {

constexpr const char* usage =
    "usage: jamsim check SCENE [--print]\n"
    "       jamsim prepare SCENE [--threads N] -o PACKING.h5\n"
    "       jamsim run SCENE [--from PACKING.h5|RUN.h5 | --settled STATE.h5] [--resume] [--threads N] -o RUN.h5\n"
    "       jamsim settle SCENE [--from PACKING.h5|RUN.h5] [--threads N] -o STATE.h5\n"
    "       jamsim batch LIST [--resume] [--threads N]\n"
    "       jamsim [COMMAND] --help | --version\n";

constexpr const char* exit_codes =
    "exit codes: 0 ok; 2 bad input (scene, file, flag or output path: one line naming it, nothing written);\n"
    "            3 numerical failure (the last checkpoint is kept); 4 an output could not be written\n"
    "            (disk full: nothing half-written is left, the last checkpoint is intact);\n"
    "            128+N after signal N (SIGHUP 129, SIGINT 130, SIGTERM 143: a final checkpoint when\n"
    "            checkpoints are on, then --resume continues)\n"
    "docs: docs/engine.md (commands), docs/scene.md (scene fields and units)\n";

const std::map<std::string, std::string> command_help = {
    {"check",
     "jamsim check SCENE [--print]\n"
     "  Validates a scene (JSON, docs/scene.md) without running it: prints 'SCENE: ok', or one\n"
     "  line naming the field at fault and what was expected.\n"
     "  --print    print the effective scene (preset applied, every default filled in) as JSON\n"
     "  example:   jamsim check examples/shear.json --print\n"},
    {"prepare",
     "jamsim prepare SCENE [--threads N] -o PACKING.h5\n"
     "  Frictionless inflation and relaxation of the scene's packing (docs/physics.md), written\n"
     "  as a packing file for later runs (--from). Ends with one summary line.\n"
     "  -o FILE       the packing file to write (refused if it is an input, a directory, a device)\n"
     "  --threads N   threads of the pair loop, 1..256 (results are bitwise reproducible per N)\n"
     "  example:      jamsim prepare examples/shear.json -o packing.h5\n"},
    {"run",
     "jamsim run SCENE [--from PACKING.h5|RUN.h5 | --settled STATE.h5] [--resume] [--threads N] -o RUN.h5\n"
     "  Switches friction on and applies the scene's protocol until stop.t_max or the early\n"
     "  stop; writes the run file (H5MD) and its wall clock beside it (RUN.timing.json).\n"
     "  With output.checkpoint_interval > 0 a checkpoint RUN.state.h5 is kept while it runs.\n"
     "  -o FILE       the run file to write\n"
     "  --from FILE   start from a packing or run file (default: prepare first, or the scene's\n"
     "                explicit particles)\n"
     "  --settled STATE  continue the state `jamsim settle` wrote for a scene that differs from\n"
     "                this one at most in what acts after the settle (protocol.delta_sigma,\n"
     "                t_ramp, t_hold, period, turns; stop.t_max): the run file is the one this\n"
     "                scene writes settling on its own, bit for bit\n"
     "  --resume      continue from RUN.state.h5 if present, bit for bit as if uninterrupted\n"
     "  --threads N   threads of the pair loop, 1..256; a checkpoint resumes with the same N\n"
     "  example:      jamsim run examples/shear.json --from packing.h5 -o run.h5\n"},
    {"settle",
     "jamsim settle SCENE [--from PACKING.h5|RUN.h5] [--threads N] -o STATE.h5\n"
     "  Runs a rotate scene whose settle waits for the arrest test (protocol.settle.until\n"
     "  \"arrested\") until that settle ends, and writes the state there (a checkpoint file):\n"
     "  every run of the same state under another delta_sigma or period continues it (run\n"
     "  --settled), so a delta_sigma series settles once. Writes no run file.\n"
     "  -o FILE       the settled state to write\n"
     "  --from FILE   as for run\n"
     "  --threads N   as for run; the runs that continue the state use the same N\n"
     "  example:      jamsim settle rotate.json --from packing.h5 -o settled.h5\n"},
    {"batch",
     "jamsim batch LIST [--resume] [--threads N]\n"
     "  One `jamsim run` per line of LIST, in order, in one process: 'SCENE FROM RUN.h5' per\n"
     "  line, FROM '-' for none; '#' starts a comment. Every line is checked before any run.\n"
     "  A failed run is reported and the batch goes on; the exit code is the worst failure.\n"
     "  --resume      as for run, per line\n"
     "  --threads N   as for run\n"
     "  example:      printf 'shear.json packing.h5 a.h5\\n' > list; jamsim batch list\n"},
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Arguments {
  std::string command, scene, output, from, settled;
  bool resume = false;
  bool print = false;
  bool help = false;
  bool version = false;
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

bool known_command(const std::string& c) { return command_help.count(c) > 0; }

Arguments parse_arguments(const std::vector<std::string>& args) {
  if (args.empty()) throw UsageError("expected a command (check, prepare, run, settle, batch)");
  Arguments a;
  a.command = args[0];
  if (!known_command(a.command))
    throw UsageError("unknown command '" + a.command + "' (expected check, prepare, run, settle or batch; see jamsim --help)");
  const bool runs = a.command == "run" || a.command == "batch";
  bool threads_given = false;
  for (std::size_t k = 1; k < args.size(); ++k) {
    const std::string& arg = args[k];
    auto value = [&](const char* flag) -> std::string {
      if (k + 1 >= args.size()) throw UsageError(a.command + " " + flag + ": expected a value");
      return args[++k];
    };
    // A repeated option is a mistake to report, not a choice to make silently.
    auto once = [&](const std::string& current, bool given, const char* flag) {
      if (given || !current.empty())
        throw UsageError(a.command + ": " + flag + " given twice (expected it once)");
    };
    if (arg == "--help" || arg == "-h") {
      a.help = true;
    } else if (arg == "--version") {
      a.version = true;
    } else if ((arg == "-o" || arg == "--output") && (a.command == "prepare" || a.command == "run" || a.command == "settle")) {
      once(a.output, false, "-o");
      a.output = value("-o");
    } else if ((arg == "-o" || arg == "--output") && a.command == "check") {
      throw UsageError("check: -o is not an option of check (it writes nothing; use --print > FILE for the "
                       "effective scene)");
    } else if ((arg == "-o" || arg == "--output") && a.command == "batch") {
      throw UsageError("batch: -o is not an option of batch (each line of LIST names its own output)");
    } else if (arg == "--from" && (a.command == "run" || a.command == "settle")) {
      once(a.from, false, "--from");
      a.from = value("--from");
    } else if (arg == "--settled" && a.command == "run") {
      once(a.settled, false, "--settled");
      a.settled = value("--settled");
    } else if (arg == "--print" && a.command == "check") {
      a.print = true;
    } else if (arg == "--resume" && runs) {
      a.resume = true;
    } else if (arg == "--threads" && a.command != "check") {
      once("", threads_given, "--threads");
      a.threads = parse_threads(value("--threads"));
      threads_given = true;
    } else if (!arg.empty() && arg[0] == '-' && arg != "-") {
      throw UsageError("unknown option '" + arg + "' for " + a.command + " (see jamsim " + a.command + " --help)");
    } else if (a.scene.empty()) {
      a.scene = arg;
    } else {
      throw UsageError(a.command + ": unexpected argument '" + arg + "' (one " +
                       (a.command == "batch" ? "batch list" : "scene") + " per command)");
    }
  }
  if (a.help || a.version) return a;
  if (a.scene.empty()) throw UsageError(a.command + (a.command == "batch" ? ": expected a batch list" : ": expected a scene file"));
  if ((a.command == "prepare" || a.command == "run" || a.command == "settle") && a.output.empty())
    throw UsageError(a.command + ": expected -o OUTPUT");
  if (!a.from.empty() && !a.settled.empty())
    throw UsageError("run: --from and --settled both given (a settled state holds the start already)");
  return a;
}

void print_version() {
  std::printf("jamsim %s (%s)\n", jammap::jammap_version().c_str(), jammap::jammap_git_revision().c_str());
}

// More threads than CPUs is allowed (the results depend only on the count) but slow:
// each step waits for the slowest thread, and oversubscribed threads wait for a core.
void warn_if_oversubscribed(int threads) {
  const long cpus = ::sysconf(_SC_NPROCESSORS_ONLN);
  if (cpus > 0 && threads > cpus)
    std::fprintf(stderr,
                 "jamsim: warning: --threads %d is more than the %ld CPUs available; the run will be much slower "
                 "(results depend only on the count)\n",
                 threads, cpus);
}

}  // namespace

int main(int argc, char** argv) {
  // Large arrays (>= 256 KB) are mapped, not carved from the heap, so that what is
  // released (the input packing once read, the simulation before the last frame and
  // the commit) goes back to the system: glibc's default threshold rises to 32 MB as
  // such arrays are freed, after which freed memory stays resident and the run's
  // peak RSS is the sum of everything it ever held (docs/architecture.md, "Speed,
  // fourth round"). Setting the threshold fixes it.
  mallopt(M_MMAP_THRESHOLD, 256 * 1024);
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    std::fputs(usage, stdout);
    std::fputs("\ncommands (jamsim COMMAND --help for each):\n"
               "  check     validate a scene\n"
               "  prepare   make a frictionless packing file\n"
               "  run       run a scene's protocol to a run file\n"
               "  settle    a rotate scene's settle, to the state there (run --settled continues it)\n"
               "  batch     several runs in one process\n"
               "\nexample: jamsim run examples/shear.json -o run.h5\n\n",
               stdout);
    std::fputs(exit_codes, stdout);
    return 0;
  }
  if (!args.empty() && args[0] == "--version") {
    print_version();
    return 0;
  }
  try {
    const Arguments a = parse_arguments(args);
    if (a.help) {
      std::fputs(command_help.at(a.command).c_str(), stdout);
      std::fputs(exit_codes, stdout);
      return 0;
    }
    if (a.version) {
      print_version();
      return 0;
    }
    warn_if_oversubscribed(a.threads);
    if (a.command == "batch") return jammap::batch_command(jammap::read_batch_list(a.scene), a.resume, a.threads);
    if (!a.output.empty()) jammap::check_output_path(a.output, {a.scene, a.from, a.settled});
    const jammap::Scene scene = jammap::load_scene(a.scene);
    if (a.command == "check") {
      if (a.print)
        std::printf("%s\n", jammap::scene_to_json(scene).dump(2).c_str());
      else
        std::printf("%s: ok\n", a.scene.c_str());
    } else if (a.command == "prepare") {
      jammap::prepare_command(scene, a.output, a.threads);
    } else if (a.command == "settle") {
      jammap::settle_command(scene, a.from, a.output, a.threads);
    } else {
      jammap::run_command(scene, a.from, a.output, a.resume, a.threads, a.settled);
    }
    return 0;
  } catch (const UsageError& e) {
    // One line, as every error: the usage is one --help away.
    const std::string what = e.what();
    std::fprintf(stderr, "jamsim: %s%s\n", what.c_str(),
                 what.find("--help") == std::string::npos ? " (see jamsim --help)" : "");
    return 2;
  } catch (const jammap::NumericalError& e) {
    std::fprintf(stderr, "jamsim: numerical failure: %s\n", e.what());
    return 3;
  } catch (const jammap::OutputError& e) {
    std::fprintf(stderr, "jamsim: %s (free space and rerun; with a checkpoint, --resume continues)\n", e.what());
    return 4;
  } catch (const jammap::Interrupted& e) {
    std::fprintf(stderr, "jamsim: %s\n", e.what());
    return 128 + e.signal;
  } catch (const std::exception& e) {
    // Scene, file and argument errors: one line naming the field or file.
    std::fprintf(stderr, "jamsim: %s\n", e.what());
    return 2;
  }
}
