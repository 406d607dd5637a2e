// jamana: analysis of jamsim run files. Bad input of any kind is one line on
// stderr and exit code 2, so that workflow rules fail loudly and legibly.
#include <iostream>
#include <string>
#include <vector>

#include "command_line.h"
#include "commands.h"
#include "hdf5_handle.h"
#include "run_file.h"

namespace {

constexpr const char* kUsage =
    "usage: jamana <command> [arguments] [-o FILE] [--human]\n"
    "  repro A.h5 B.h5          compare the physics content of two run files\n"
    "  classify RUN.h5          regime, t_jam, steady velocity, slip, censoring\n"
    "  contacts RUN.h5 [--snapshot K]  Z, rattlers, forces, fabric, percolation\n"
    "  fit TABLE.csv --law residual_strain|jam_time   nonlinear least squares (GSL)\n"
    "  phase RUNS... | --list FILE   regime probabilities and transition lines\n"
    "  propose --plan PLAN.json [RUNS... | --list FILE] [--outcomes CSV]  next runs of a mapping\n"
    "  response RUN.h5 [RUN2.h5...]  rotating perturbation: path, xi, closed/open, G\n"
    "  cycle RUN.h5             stress cycle: strain curve, residual strain\n"
    "  early-stop RUN.h5        where an early-stop rule would end a full run, and what it changes\n"
    "  collision RUN.h5         restitution and energy of binary collisions (accuracy study)\n"
    "  hessian RUN.h5 [--snapshot K] [--modes N] [--coulomb keep|drop|both]  stiffness spectrum\n"
    "  --version                version and git revision\n"
    "see docs/analysis.md\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace jammap::analysis;
  silence_hdf5_errors();
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string command = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  try {
    if (command == "repro") return repro_command(args);
    if (command == "classify") return classify_command(args);
    if (command == "contacts") return contacts_command(args);
    if (command == "fit") return fit_command(args);
    if (command == "phase") return phase_command(args);
    if (command == "propose") return propose_command(args);
    if (command == "response") return response_command(args);
    if (command == "cycle") return cycle_command(args);
    if (command == "early-stop") return early_stop_command(args);
    if (command == "collision") return collision_command(args);
    if (command == "hessian") return hessian_command(args);
    if (command == "--version") {
      std::cout << "jamana " << jammap::jammap_version() << " (" << jammap::jammap_git_revision() << ")\n";
      return 0;
    }
    if (command == "-h" || command == "--help" || command == "help") {
      std::cout << kUsage;
      return 0;
    }
    std::cerr << "jamana: unknown command \"" << command << "\"\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    // InputError, UsageError and output failures alike: one line, exit 2.
    std::cerr << "jamana " << command << ": " << e.what() << "\n";
    return 2;
  }
}
