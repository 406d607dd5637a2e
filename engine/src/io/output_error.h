// An output that could not be written (disk full, I/O error, a rename that failed) once
// the work was done: one line naming the file and the system's reason. Not bad input:
// jamsim exits 4 on it, having removed its temporary file; an earlier checkpoint, if
// any, is intact, so freeing space and rerunning with --resume continues the run.
#pragma once

#include <stdexcept>

namespace jammap {

struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace jammap
