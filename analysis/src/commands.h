// jamana's subcommands, in one table: name, entry point, synopsis, a one-line summary and an example.
// main() dispatches from it and builds the usage text and each subcommand's --help from
// it, so a new command is its own *_command.cpp plus one row here (docs/architecture.md,
// "How to add a jamana command"). Each entry point returns the exit code and throws
// InputError or UsageError for bad input (main turns those into exit 2).
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace jammap::analysis {

using CommandArgs = std::vector<std::string>;  // the arguments after the subcommand's name

int repro_command(const CommandArgs& args);
int classify_command(const CommandArgs& args);
int contacts_command(const CommandArgs& args);
int fit_command(const CommandArgs& args);
int phase_command(const CommandArgs& args);
int propose_command(const CommandArgs& args);
int response_command(const CommandArgs& args);
int cycle_command(const CommandArgs& args);
int early_stop_command(const CommandArgs& args);
int collision_command(const CommandArgs& args);
int hessian_command(const CommandArgs& args);
int export_command(const CommandArgs& args);

std::string classify_thresholds_help();  // classify_command.cpp

struct Command {
  std::string_view name;
  int (*run)(const CommandArgs&);
  std::string_view synopsis;  // arguments after the name
  std::string_view summary;   // what it computes, one line
  std::string_view example;   // one command line that works, for --help
  std::string (*options_help)() = nullptr;  // extra lines for --help
};

inline constexpr std::array kCommands{
    Command{"repro", repro_command, "A.h5 B.h5 [--exclude GROUP]", "compare the physics content of two run files",
            "jamana repro run.h5 rerun.h5 --human"},
    Command{"classify", classify_command, "RUN.h5 [classify thresholds]",
            "regime, t_jam, steady velocity, slip, censoring", "jamana classify run.h5 --arrest-hold 5 -o run.json",
            classify_thresholds_help},
    Command{"contacts", contacts_command, "RUN.h5 [--snapshot K]", "Z, rattlers, forces, fabric, percolation",
            "jamana contacts run.h5 --snapshot -1 --human"},
    Command{"fit", fit_command, "TABLE.csv --law residual_strain|jam_time|jam_time_censored", "nonlinear least squares (GSL)",
            "jamana fit outcomes.csv --law jam_time_censored -o fit.json"},
    Command{"phase", phase_command, "RUNS... | --list FILE [--tables PREFIX]",
            "regime probabilities and transition lines", "jamana phase --list classified.txt --tables tables/phase",
            classify_thresholds_help},
    Command{"propose", propose_command, "--plan PLAN.json [RUNS... | --list FILE] [--outcomes CSV]",
            "the lines so far and the next runs of a mapping", "jamana propose --plan plan.json --list classified.txt",
            classify_thresholds_help},
    Command{"response", response_command, "RUN.h5 [RUN2.h5...]", "rotating perturbation: path, xi, closed/open, G",
            "jamana response rotate.h5 --human"},
    Command{"cycle", cycle_command, "RUN.h5", "stress cycle: strain curve, residual strain", "jamana cycle cycle.h5 --human"},
    Command{"early-stop", early_stop_command, "RUN.h5 [--rule displacement|velocity]",
            "where an early-stop rule would end a full run, and what it changes",
            "jamana early-stop run.h5 --rule displacement --human", classify_thresholds_help},
    Command{"collision", collision_command, "RUN.h5",
            "restitution and energy of binary collisions (accuracy study)", "jamana collision collision.h5 --human"},
    Command{"hessian", hessian_command, "RUN.h5 [--snapshot K] [--modes N] [--coulomb keep|drop|both]",
            "stiffness spectrum", "jamana hessian run.h5 --modes 10 --coulomb both -o hessian.json"},
    Command{"export", export_command, "RUN.h5 -o OUT.xyz [--snapshot K]",
            "snapshots as extended XYZ (OVITO, VMD, ASE): radii, velocities, forces", "jamana export run.h5 -o run.xyz"},
};

}  // namespace jammap::analysis
