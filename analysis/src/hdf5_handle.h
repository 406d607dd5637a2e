// HDF5 identifiers for the analysis readers (the engine's RAII handle), and the
// one-line error type every bad input becomes.
#pragma once

#include <hdf5.h>

#include <stdexcept>
#include <string>
#include <utility>

#include "hdf5_io.h"

namespace jammap::analysis {

// Unusable input (not HDF5, missing dataset, truncated, wrong shape): the message
// names the file and what was expected; jamana prints it on one line and exits 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The engine's owning handle (engine/src/hdf5_io.h), shared by both tools.
using H5Handle = h5::Handle;

// HDF5 prints its whole error stack on every failed call unless told not to;
// failures here are reported by InputError instead.
inline void silence_hdf5_errors() { h5::quiet_hdf5(); }

// Opens `path` read-only, distinguishing the ways a file can be unusable.
H5Handle open_hdf5_file(const std::string& path);

}  // namespace jammap::analysis
