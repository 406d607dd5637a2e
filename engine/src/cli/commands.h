// The jamsim subcommands, from a validated scene to a committed output file.
#pragma once

#include <stdexcept>
#include <string>

#include "numerical_error.h"
#include "scene.h"

namespace jammap {

// `jamsim prepare`: frictionless inflation and relaxation -> packing file.
void prepare_command(const Scene& scene, const std::string& output, int threads = 1);

// `jamsim run`: start from `from` (a packing or run file; empty = prepare first or use
// the scene's explicit particles), switch friction on with zero springs, apply the
// protocol until stop.t_max or the early stop, write the run file. With
// output.checkpoint_interval > 0 a checkpoint (checkpoint_path_for(output)) is kept
// while the run goes; `resume` continues from it, bit for bit, if it exists.
// `threads`: threads of the pair loop; results agree across thread counts to
// round-off (they are bitwise reproducible for a given count).
// `settled`: continue the state `jamsim settle` wrote (settle_command) instead of starting
// from `from`: the scene may differ from the settled one only in what acts after the
// settle (protocol.delta_sigma, t_ramp, t_hold, period, turns; stop.t_max), and the run file is the one the run would have written settling on its own.
void run_command(const Scene& scene, const std::string& from, const std::string& output, bool resume = false,
                 int threads = 1, const std::string& settled = "");

// `jamsim settle`: a rotate scene whose settle waits for the arrest test (protocol.settle
// until arrested), from `from` until that settle ends; writes the state there (a
// checkpoint file, atomically) to `output`, and no run file. Every run of one state (the
// same scene but for delta_sigma and the schedule after the settle) can continue it with
// `jamsim run --settled`: one settle for a whole delta_sigma series, at any period
// (docs/architecture.md, "One settle, many delta_sigma").
void settle_command(const Scene& scene, const std::string& from, const std::string& output, int threads = 1);

}  // namespace jammap
