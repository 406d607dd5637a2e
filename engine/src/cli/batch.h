// `jamsim batch LIST`: many short runs in one process, so that a cluster job (or a
// Snakemake job) can hold K seeds instead of one. Each run is exactly `jamsim run` —
// same physics, same output, its own atomic run file — the batch only saves the
// scheduling of K jobs.
#pragma once

#include <string>
#include <vector>

#include "scene.h"

namespace jammap {

struct BatchEntry {
  std::string scene_path;  // as written in the list, for messages
  std::string from;        // packing or run file; empty for "-"
  std::string output;
  Scene scene;
};

// Reads and validates the whole list before any run starts: one run per line,
// `SCENE FROM OUTPUT` separated by blanks (FROM "-" = none), '#' starts a comment.
// Relative paths are taken from the working directory, as for `jamsim run`.
// Throws std::invalid_argument naming "LIST:line" and what was expected.
std::vector<BatchEntry> read_batch_list(const std::string& list_path);

// Runs every entry in order. A run that fails (numerical failure or bad input found
// only when it starts, e.g. an unreadable packing) does not stop the others; it is
// reported on stderr with its output path. Returns the exit code: 0 if all succeeded,
// else 3 if any run failed numerically, else 2.
int batch_command(const std::vector<BatchEntry>& entries, bool resume, int threads);

}  // namespace jammap
