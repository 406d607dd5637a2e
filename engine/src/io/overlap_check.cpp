#include "overlap_check.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace jammap {

std::optional<ClosePair> find_close_pair(const std::vector<std::array<double, 3>>& p,
                                         const std::array<double, 3>& box, double min_distance,
                                         const std::vector<double>* diameters) {
  if (p.size() < 2) return std::nullopt;
  // Cells at least one D (>= min_distance) wide, wider for grains above D = 1 (as wide as
  // the largest pair's bound); z is not periodic, so its cells are counted from the lowest grain.
  double width = 1;
  if (diameters)
    for (double d : *diameters) width = std::max(width, min_distance * d);
  std::array<long, 3> cells{};
  for (int a = 0; a < 2; ++a) cells[a] = std::max(1L, static_cast<long>(std::floor(box[a] / width)));
  double z_lo = p[0][2];
  for (const auto& x : p) z_lo = std::min(z_lo, x[2]);
  auto cell_of = [&](const std::array<double, 3>& x) {
    std::array<long, 3> c{};
    for (int a = 0; a < 2; ++a) {
      const double f = x[a] / box[a] - std::floor(x[a] / box[a]);
      c[a] = std::clamp(static_cast<long>(f * static_cast<double>(cells[a])), 0L, cells[a] - 1);
    }
    c[2] = static_cast<long>(std::floor((x[2] - z_lo) / width));
    return c;
  };
  std::map<std::array<long, 3>, std::vector<std::size_t>> grid;
  for (std::size_t i = 0; i < p.size(); ++i) grid[cell_of(p[i])].push_back(i);
  std::optional<ClosePair> found;
  for (std::size_t j = 0; j < p.size(); ++j) {
    const auto c = cell_of(p[j]);
    std::vector<std::array<long, 3>> visited;
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          const std::array<long, 3> n = {((c[0] + dx) % cells[0] + cells[0]) % cells[0],
                                         ((c[1] + dy) % cells[1] + cells[1]) % cells[1], c[2] + dz};
          if (std::find(visited.begin(), visited.end(), n) != visited.end()) continue;  // narrow boxes
          visited.push_back(n);
          const auto cell = grid.find(n);
          if (cell == grid.end()) continue;
          for (const std::size_t i : cell->second) {
            if (i >= j) continue;
            double d2 = 0;
            for (int a = 0; a < 3; ++a) {
              double d = p[j][a] - p[i][a];
              if (a < 2) d -= box[a] * std::round(d / box[a]);
              d2 += d * d;
            }
            const double d = std::sqrt(d2);
            const double bound = diameters ? min_distance * 0.5 * ((*diameters)[i] + (*diameters)[j]) : min_distance;
            if (d < bound && (!found || i < found->first)) found = ClosePair{i, j, d};
          }
        }
    if (found) return found;
  }
  return std::nullopt;
}

}  // namespace jammap
