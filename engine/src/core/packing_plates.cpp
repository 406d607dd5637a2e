#include "packing_plates.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "prepare.h"
#include "random.h"

namespace jammap {

namespace {
std::string short_number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", x);
  return buffer;
}
}  // namespace

Scene plate_packing_scene(const Scene& scene) {
  const double t = scene.plates.thickness;
  Scene p;  // struct defaults, then the recipe
  p.system.box = {scene.system.box[0], scene.system.box[1],
                  2 * kPlatePackingMargin + 2 * t + kPlatePackingSeparation};
  p.system.phi = kPlatePackingPhi;
  p.system.seed = derived_seed(scene.system.seed, kPlatePackingSeedPurpose);
  // The packing's own walls: rough layers, so that the layering they cause decays
  // within the margin.
  p.plates.construction = PlateConstruction::layer;
  p.plates.roughness = 1;
  // Only the geometry is kept, so the cheapest sound dynamics: the draft stiffness with
  // the restitution of the paper's law, and no friction (as every preparation).
  p.contact.k_n = 2e4;
  p.contact.gamma_n = 50 * std::sqrt(0.1);
  p.contact.mu = 0;
  p.integration.dt_over_tc = 1.0 / 25;
  p.prepare.t_relax_max = 10;
  p.protocol = NoStress{};
  return p;
}

double widest_vertical_channel(const std::vector<Vec3>& plate, double lx, double ly, double step) {
  if (plate.empty()) return INFINITY;
  const int nx = std::max(1, static_cast<int>(std::ceil(lx / step))), ny = std::max(1, static_cast<int>(std::ceil(ly / step)));
  double widest = 0;
  for (int a = 0; a < nx; ++a)
    for (int b = 0; b < ny; ++b) {
      const double x = (a + 0.5) * lx / nx, y = (b + 0.5) * ly / ny;
      double nearest2 = INFINITY;
      for (const Vec3& p : plate) {
        double rx = x - p.x, ry = y - p.y;
        rx -= lx * std::round(rx / lx);
        ry -= ly * std::round(ry / ly);
        nearest2 = std::min(nearest2, rx * rx + ry * ry);
      }
      widest = std::max(widest, nearest2);
    }
  return std::sqrt(widest);
}

PlatePair cut_plates_from_packing(const Scene& scene) {
  const Scene recipe = plate_packing_scene(scene);
  const PreparedState packing = prepare_packing(recipe, 1);
  const double t = scene.plates.thickness, h = recipe.system.box[2], lz = scene.system.box[2];
  // Slab windows of the packing's centres, each kPlatePackingMargin from its walls.
  const double bottom_lo = kPlatePackingMargin, top_lo = h - kPlatePackingMargin - t;
  PlatePair plates;
  for (const Triple& c : packing.state.position) {
    if (c[2] >= bottom_lo && c[2] < bottom_lo + t) plates.bottom.push_back({c[0], c[1], c[2] - (bottom_lo + t) - 0.5});
    if (c[2] >= top_lo && c[2] < top_lo + t) plates.top.push_back({c[0], c[1], c[2] - top_lo + lz + 0.5});
  }
  // A channel as wide as D lets a grain through; the grid step bounds how much wider
  // the true channel can be than the sampled one.
  const double step = 0.02, limit = 1 - step / std::sqrt(2.0);
  for (const auto* slab : {&plates.bottom, &plates.top}) {
    const double channel = widest_vertical_channel(*slab, scene.system.box[0], scene.system.box[1], step);
    if (channel >= limit)
      throw std::invalid_argument("plates.thickness: expected a slab thick enough to hold the grains (a vertical channel " +
                                  short_number(channel) + " D wide from any plate centre lets a grain through), got " +
                                  short_number(t));
  }
  return plates;
}

}  // namespace jammap
