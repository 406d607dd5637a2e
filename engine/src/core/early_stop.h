// The early stop: end a run once the top plate is arrested, so that jammed runs do
// not simulate to t_max. Checked at every time-series row, and only after the
// protocol has finished.
//
// Rule `displacement` (the default) is jamana classify's arrest test seen from the
// run's side: the plate's x and y each stay within a band of `jam_displacement` for
// `jam_duration`. The window restarts whenever the band is left, so the engine's
// quiet window is never longer than the one classify finds looking back from the
// end: a run stopped by it classifies as jammed with the same t_jam (for protocols
// along x; docs/accuracy.md has the evidence over the default sweep).
// Rule `velocity` (the original one) asks for the in-plane speed to stay below
// `jam_velocity`; a jammed plate rings at up to ~1e-2 D/τ, so it rarely fires.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "scene.h"

namespace jammap {

struct ArrestWatch {
  // Start of the current quiet window and the plate's range within it.
  double quiet_since = 0;
  std::array<double, 2> low{0, 0}, high{0, 0};
  bool started = false;

  // Feed one series row; returns true when the plate counts as arrested.
  bool update(const StopSpec& stop, double time, const std::array<double, 2>& position,
              const std::array<double, 2>& velocity) {
    if (stop.rule == StopRule::velocity) {
      if (!started || std::hypot(velocity[0], velocity[1]) > stop.jam_velocity) restart(time, position);
    } else {
      bool inside = started;
      for (int a = 0; a < 2 && inside; ++a)
        inside = std::max(high[a], position[a]) - std::min(low[a], position[a]) <= stop.jam_displacement;
      if (!inside) {
        restart(time, position);
      } else {
        for (int a = 0; a < 2; ++a) {
          low[a] = std::min(low[a], position[a]);
          high[a] = std::max(high[a], position[a]);
        }
      }
    }
    return time - quiet_since >= stop.jam_duration;
  }

 private:
  void restart(double time, const std::array<double, 2>& position) {
    started = true;
    quiet_since = time;
    low = high = position;
  }
};

}  // namespace jammap
