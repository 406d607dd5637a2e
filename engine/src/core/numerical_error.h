// A NaN, an Inf or a runaway particle in the state: jamsim exits with code 3 and a
// message naming step, particle and quantity.
#pragma once

#include <stdexcept>

namespace jammap {

struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace jammap
