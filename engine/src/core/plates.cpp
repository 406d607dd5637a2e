#include "plates.h"

#include <cmath>

namespace jammap {

namespace {

// A uniform grid over the periodic plane, cell edge >= spacing, so a candidate
// needs to be checked only against the 3x3 cells around it.
class PlaneGrid {
 public:
  PlaneGrid(double lx, double ly, double spacing)
      : lx_(lx),
        ly_(ly),
        nx_(std::max(1, static_cast<int>(lx / spacing))),
        ny_(std::max(1, static_cast<int>(ly / spacing))),
        cells_(static_cast<std::size_t>(nx_ * ny_)) {}

  bool is_free(double x, double y, double min_dist, const std::vector<Vec3>& points) const {
    const int cx = cell_x(x), cy = cell_y(y);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (std::size_t k : cells_[index(cx + dx, cy + dy)]) {
          double rx = x - points[k].x, ry = y - points[k].y;
          rx -= lx_ * std::round(rx / lx_);
          ry -= ly_ * std::round(ry / ly_);
          if (rx * rx + ry * ry < min_dist * min_dist) return false;
        }
    return true;
  }
  void insert(double x, double y, std::size_t k) { cells_[index(cell_x(x), cell_y(y))].push_back(k); }

 private:
  int cell_x(double x) const { return std::min(nx_ - 1, static_cast<int>(x / lx_ * nx_)); }
  int cell_y(double y) const { return std::min(ny_ - 1, static_cast<int>(y / ly_ * ny_)); }
  std::size_t index(int cx, int cy) const {
    cx = (cx % nx_ + nx_) % nx_;
    cy = (cy % ny_ + ny_) % ny_;
    return static_cast<std::size_t>(cy * nx_ + cx);
  }
  double lx_, ly_;
  int nx_, ny_;
  std::vector<std::vector<std::size_t>> cells_;
};

}  // namespace

std::vector<Vec3> make_rough_plate(const PlateSpec& spec, double lx, double ly, double z_centre, Random& random) {
  std::vector<Vec3> points;
  PlaneGrid grid(lx, ly, spec.spacing);
  // Saturation: stop after many consecutive rejections (RSA's jamming coverage is
  // approached slowly; 20000 misses in a row leave no gap a grain could pass through).
  constexpr int max_misses = 20000;
  for (int misses = 0; misses < max_misses;) {
    const double x = random.uniform(0, lx), y = random.uniform(0, ly);
    if (!grid.is_free(x, y, spec.spacing, points)) {
      ++misses;
      continue;
    }
    misses = 0;
    const double z = z_centre + spec.roughness * (random.uniform() - 0.5);
    grid.insert(x, y, points.size());
    points.push_back({x, y, z});
  }
  return points;
}

}  // namespace jammap
