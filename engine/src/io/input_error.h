// Bad or unreadable input file (a run, packing or checkpoint file, a list or table):
// one line naming the file and what was expected. jamsim and jamana both exit 2 on it.
#pragma once

#include <stdexcept>

namespace jammap {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace jammap
