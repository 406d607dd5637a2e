// Checkpoints: everything a run needs to continue bit for bit, in one HDF5 file
// (`<output stem>.state.h5`) written under a temporary name and renamed.
//
// A checkpoint holds the simulation state in memory order (positions as the
// neighbour lists see them, the original id of each stored grain, velocities, angular velocities, forces and torques of the last step, the top
// plate's motion and force, every pair of the Verlet lists with its periodic shift
// and tangential spring, the builder's reference positions), the run loop's own
// state, the effective scene and the run's origin, and a byte image of the run file
// written so far, from which a resumed run replays its output. The run itself uses
// no random numbers (only preparation does, and it is finished before any
// checkpoint), so there is no generator state to keep.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "early_stop.h"
#include "simulation.h"

namespace jammap {

struct RunProgress {
  ArrestWatch arrest;  // the early stop's window
  // A rotate settle `until: arrested` (protocol.settle): the arrest test's window and
  // the time the settle ended (+inf while it has not; t_settle for other settles).
  ArrestWatch settle;
  double settle_end = 0;
  bool settle_arrested = false;  // ended by the arrest test (false: at settle.max)
};

struct Checkpoint {
  SimulationState simulation;
  RunProgress progress;
  nlohmann::json scene;   // effective scene the run was started with
  nlohmann::json origin;  // where the run's initial state came from
  std::vector<std::uint8_t> run_file_image;
};

// `path` for output `run.h5` is `run.state.h5`.
std::string checkpoint_path_for(const std::string& output);

void write_checkpoint(const std::string& path, const Checkpoint& checkpoint);
// Throws InputError naming the file if it is missing, truncated or incomplete.
Checkpoint read_checkpoint(const std::string& path);

}  // namespace jammap
