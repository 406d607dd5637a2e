// Grains too deep inside each other to be an input: centres closer than half a diameter
// (an overlap of more than D/2) or coincident. The contact force there is enormous, or
// undefined for coincident centres (no normal direction), and a run would end as a
// numerical failure (exit 3) when it is the input that is wrong (exit 2). Checked on a
// scene's explicit grains (scene_json.cpp) and on a `--from` file's grains (the CLI).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

namespace jammap {

inline constexpr double kMinCentreDistance = 0.5;  // D

struct ClosePair {
  std::size_t first, second;  // first < second
  double distance;            // D, minimum image in x and y
};

// The first pair (in index order of `second`) closer than `min_distance`, found on a grid
// of cells at least one D wide (O(N)); x and y periodic with the box's edges, z not.
// With `diameters` (one per position), a pair's bound is min_distance (d_i + d_j) / 2:
// the same "overlap of at most half a (mean) diameter".
std::optional<ClosePair> find_close_pair(const std::vector<std::array<double, 3>>& positions,
                                         const std::array<double, 3>& box, double min_distance = kMinCentreDistance,
                                         const std::vector<double>* diameters = nullptr);

}  // namespace jammap
