#include "prepare.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "contact_law.h"
#include "contact_numbers.h"
#include "packing_plates.h"
#include "plates.h"
#include "random.h"
#include "observables.h"
#include "simulation.h"

namespace jammap {

namespace {

Triple to_triple(const Vec3& v) { return {v.x, v.y, v.z}; }

// Random non-overlapping spheres of diameter d in the gap, by random sequential
// addition on a cell grid (cells of edge >= d: check the 27 around a candidate).
// With `sizes` (one per grain), grain k has diameter d sizes[k], d the largest: two
// grains may not be closer than d (sizes[k] + sizes[l]) / 2. Placed in index order.
std::vector<Vec3> place_small_grains(std::size_t n, double d, const Triple& box, double z_lo, double z_hi,
                                     Random& random, const std::vector<double>* sizes = nullptr,
                                     double size_scale = 1) {
  const int nx = std::max(1, static_cast<int>(box[0] / d)), ny = std::max(1, static_cast<int>(box[1] / d)),
            nz = std::max(1, static_cast<int>((z_hi - z_lo) / d));
  std::vector<std::vector<std::size_t>> cells(static_cast<std::size_t>(nx * ny * nz));
  auto cell_of = [&](const Vec3& p, int& cx, int& cy, int& cz) {
    cx = std::min(nx - 1, static_cast<int>(p.x / box[0] * nx));
    cy = std::min(ny - 1, static_cast<int>(p.y / box[1] * ny));
    cz = std::clamp(static_cast<int>((p.z - z_lo) / (z_hi - z_lo) * nz), 0, nz - 1);
  };
  std::vector<Vec3> points;
  points.reserve(n);
  const std::size_t max_attempts = 1000 * n + 100000;
  for (std::size_t attempt = 0; points.size() < n; ++attempt) {
    if (attempt > max_attempts)
      throw std::invalid_argument("prepare.phi_initial: expected a value low enough to place " + std::to_string(n) +
                                  " grains at random; only " + std::to_string(points.size()) + " fitted");
    const Vec3 p{random.uniform(0, box[0]), random.uniform(0, box[1]), random.uniform(z_lo, z_hi)};
    int cx, cy, cz;
    cell_of(p, cx, cy, cz);
    bool free = true;
    for (int dz = -1; dz <= 1 && free; ++dz) {
      const int z = cz + dz;
      if (z < 0 || z >= nz) continue;
      for (int dy = -1; dy <= 1 && free; ++dy)
        for (int dx = -1; dx <= 1 && free; ++dx) {
          const int x = (cx + dx + nx) % nx, y = (cy + dy + ny) % ny;
          for (std::size_t k : cells[static_cast<std::size_t>((z * ny + y) * nx + x)]) {
            Vec3 r = p - points[k];
            r.x -= box[0] * std::round(r.x / box[0]);
            r.y -= box[1] * std::round(r.y / box[1]);
            double dmin = d;
            if (sizes) dmin = size_scale * 0.5 * ((*sizes)[points.size()] + (*sizes)[k]);
            if (norm2(r) < dmin * dmin) {
              free = false;
              break;
            }
          }
        }
    }
    if (!free) continue;
    cells[static_cast<std::size_t>((cz * ny + cy) * nx + cx)].push_back(points.size());
    points.push_back(p);
  }
  return points;
}

StateRecord plates_and_box(const Scene& scene) {
  StateRecord r;
  r.box = scene.system.box;
  r.periodic_z = scene.system.periodic_z;
  if (!scene.plates.enabled) return r;
  if (scene.plates.construction == PlateConstruction::packing) {
    const PlatePair plates = cut_plates_from_packing(scene);
    for (const Vec3& p : plates.bottom) r.bottom_plate.push_back(to_triple(p));
    for (const Vec3& p : plates.top) r.top_plate_reference.push_back(to_triple(p));
  } else {
    Random bottom_rng(scene.system.seed, RandomStream::bottom_plate);
    Random top_rng(scene.system.seed, RandomStream::top_plate);
    const double lx = r.box[0], ly = r.box[1];
    for (const Vec3& p : make_rough_plate(scene.plates, lx, ly, -0.5, bottom_rng)) r.bottom_plate.push_back(to_triple(p));
    for (const Vec3& p : make_rough_plate(scene.plates, lx, ly, r.box[2] + 0.5, top_rng))
      r.top_plate_reference.push_back(to_triple(p));
  }
  r.top_mass = scene.plates.top_mass > 0 ? scene.plates.top_mass : static_cast<double>(r.top_plate_reference.size());
  return r;
}

}  // namespace

// Volume fraction of grain centres in the slab at least 2 D away from both plates:
// a measure of phi that does not depend on where the gap is measured from.
double bulk_volume_fraction(const StateRecord& s) {
  const double z_lo = 2, z_hi = s.box[2] - 2;
  if (z_hi <= z_lo) return NAN;
  if (!s.diameter.empty()) {  // each grain's volume (its centre decides where it counts)
    double volume = 0;
    for (std::size_t i = 0; i < s.position.size(); ++i)
      if (s.position[i][2] >= z_lo && s.position[i][2] < z_hi) volume += s.diameter[i] * s.diameter[i] * s.diameter[i];
    return volume * (M_PI / 6) / (s.box[0] * s.box[1] * (z_hi - z_lo));
  }
  std::size_t inside = 0;
  for (const Triple& p : s.position) inside += (p[2] >= z_lo && p[2] < z_hi);
  return static_cast<double>(inside) * (M_PI / 6) / (s.box[0] * s.box[1] * (z_hi - z_lo));
}

double volume_fraction(const StateRecord& s) {
  if (!s.diameter.empty()) {
    double volume = 0;
    for (double d : s.diameter) volume += d * d * d;
    return volume * (M_PI / 6) / (s.box[0] * s.box[1] * s.box[2]);
  }
  return static_cast<double>(s.position.size()) * (M_PI / 6) / (s.box[0] * s.box[1] * s.box[2]);
}

namespace {
bool is_bidisperse(const SystemSpec& system) {
  return system.size_distribution == SizeDistribution::bidisperse && system.size_ratio != 1 &&
         system.small_fraction < 1;
}
}  // namespace

std::size_t grain_count(const SystemSpec& system) {
  const auto& b = system.box;
  if (is_bidisperse(system)) {
    const double f = system.small_fraction, r = system.size_ratio;
    return static_cast<std::size_t>(std::llround(system.phi * b[0] * b[1] * b[2] / ((M_PI / 6) * (f + (1 - f) * r * r * r))));
  }
  return static_cast<std::size_t>(std::llround(system.phi * b[0] * b[1] * b[2] / (M_PI / 6)));
}

std::vector<double> grain_diameters(const SystemSpec& system, std::size_t n) {
  if (!is_bidisperse(system)) return {};
  const auto n_small = static_cast<std::size_t>(std::llround(system.small_fraction * static_cast<double>(n)));
  std::vector<double> d(n, system.size_ratio);
  for (std::size_t k = 0; k < std::min(n_small, n); ++k) d[k] = 1.0;
  return d;
}

PreparedState initial_state(const Scene& scene, int threads, const PreparationProgress& progress) {
  if (scene.system.particles.empty()) return prepare_packing(scene, threads, progress);
  PreparedState out;
  out.state = plates_and_box(scene);
  // Fixed grains leave the grains' numbering: mobile grains keep the order given, the
  // fixed ones follow the plates (state_record.h).
  bool sized = false;
  for (const ParticleSpec& p : scene.system.particles) sized |= p.diameter != 1;
  for (const ParticleSpec& p : scene.system.particles) {
    if (p.fixed) {
      out.state.fixed_grains.push_back(p.position);
      if (sized) out.state.fixed_diameter.push_back(p.diameter);
      continue;
    }
    if (sized) out.state.diameter.push_back(p.diameter);
    out.state.position.push_back(p.position);
    out.state.image.push_back({0, 0, 0});
    out.state.velocity.push_back(p.velocity);
    out.state.angular_velocity.push_back(p.angular_velocity);
  }
  out.summary.grains = out.state.position.size();
  return out;
}

PreparedState prepare_packing(const Scene& scene, int threads, const PreparationProgress& progress) {
  const double dt =
      effective_time_step(scene.integration.dt, scene.integration.dt_over_tc, scene.contact.k_n, scene.contact.gamma_n);
  const PrepareSpec& prep = scene.prepare;
  StateRecord start = plates_and_box(scene);
  const std::size_t n = grain_count(scene.system);
  const std::vector<double> sizes = grain_diameters(scene.system, n);
  const double d0 = std::cbrt(prep.phi_initial / scene.system.phi);
  // The largest grain's initial diameter: grains are placed clear of the plates by its radius.
  double d0_max = d0;
  if (!sizes.empty()) d0_max = d0 * *std::max_element(sizes.begin(), sizes.end());
  // Small grains go between the plates' surfaces (a layer's sphere tops reach roughness/2
  // in; a slab cut from a packing has none beyond its surface).
  const bool layer = scene.plates.construction == PlateConstruction::layer;
  const double reach = scene.plates.enabled && layer ? 0.5 * scene.plates.roughness : 0.0;
  const double z_lo = reach + 0.5 * d0_max, z_hi = scene.system.box[2] - reach - 0.5 * d0_max;
  if (z_hi <= z_lo) throw std::invalid_argument("system.box[2]: expected a gap wider than the plates' roughness");
  Random grain_rng(scene.system.seed, RandomStream::grains);
  const std::vector<Vec3> placed = sizes.empty() ? place_small_grains(n, d0, start.box, z_lo, z_hi, grain_rng)
                                                 : place_small_grains(n, d0_max, start.box, z_lo, z_hi, grain_rng,
                                                                      &sizes, d0);
  for (const Vec3& p : placed) {
    start.position.push_back(to_triple(p));
    start.image.push_back({0, 0, 0});
    start.velocity.push_back({0, 0, 0});
    start.angular_velocity.push_back({0, 0, 0});
  }
  start.grain_diameter = d0;
  start.diameter = sizes;

  ContactSpec frictionless = scene.contact;
  frictionless.mu = 0;
  SimulationSettings settings;
  settings.law = make_contact_law(frictionless);
  settings.dt = dt;
  settings.skin = scene.integration.skin;
  settings.drag = prep.drag;
  settings.top_plate_free = false;  // both plates hold still while the grains grow
  settings.threads = threads;
  Simulation sim(System::from_record(start), settings);

  const auto grow_steps = static_cast<std::int64_t>(std::ceil(prep.t_grow / dt));
  const auto relax_steps = static_cast<std::int64_t>(std::ceil(prep.t_relax_max / dt));
  for (std::int64_t k = 1; k <= grow_steps; ++k) {
    sim.set_grain_diameter(d0 + (1.0 - d0) * static_cast<double>(k) / static_cast<double>(grow_steps));
    sim.step();
    if (progress) progress(sim.time(), sim.step_count());
  }
  sim.set_grain_diameter(1.0);
  // The top plate is released in x and y for the relaxation, so that a jammed packing
  // starts from zero shear stress: the applied sigma is then the only shear stress.
  if (scene.plates.enabled && sim.stored_system().n_top > 0) sim.set_top_plate_free(true);
  // Relax until the kinetic energy per grain is below ke_tol (checked every 100 steps).
  const double n_grains = static_cast<double>(std::max<std::size_t>(n, 1));
  bool relaxed = sim.kinetic_energy() / n_grains < prep.ke_tol;
  std::int64_t k = 0;
  for (; k < relax_steps && !relaxed; ++k) {
    sim.step();
    if (k % 100 == 99) relaxed = sim.kinetic_energy() / n_grains < prep.ke_tol;
    if (progress) progress(sim.time(), sim.step_count());
  }
  std::vector<ContactRecord> contacts;
  sim.step(true, &contacts);
  double max_overlap = 0;
  for (const ContactRecord& c : contacts) {
    const auto& f = c.normal_force;
    max_overlap = std::max(max_overlap, std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) / scene.contact.k_n);
  }

  PreparedState out;
  out.state = sim.stored_system().to_record(0, 0.0);
  // The run starts from rest; the residual kinetic energy is recorded below.
  for (auto& v : out.state.velocity) v = {0, 0, 0};
  out.state.top.velocity = {0, 0};
  const SeriesRow row = series_row(sim);
  PreparationSummary& summary = out.summary;
  summary.prepared = true;
  summary.grains = n;
  summary.phi = volume_fraction(out.state);
  summary.phi_bulk = bulk_volume_fraction(out.state);
  summary.gap_definition =
      layer ? "l_z between the plates' surfaces: planes through the inner faces of plate spheres "
                "centred at z = -D/2 and z = l_z + D/2 (+- roughness/2)"
              : "l_z between the plates' surfaces: planes through the inner faces of the outermost spheres "
                "of slabs cut from a packing, centres in [-D/2 - thickness, -D/2) and [l_z + D/2, l_z + D/2 + thickness)";
  summary.initial_diameter = d0;
  summary.grow_time = static_cast<double>(grow_steps) * dt;
  summary.relax_time = static_cast<double>(k) * dt;
  summary.relaxed = relaxed;
  summary.top_plate_offset = {out.state.top.unwrapped(0, out.state.box), out.state.top.unwrapped(1, out.state.box)};
  summary.kinetic_energy_per_grain = row.kinetic_energy / n_grains;
  summary.max_overlap_estimate = max_overlap;
  summary.mean_contact_number = row.mean_contact_number;
  summary.bottom_plate_spheres = out.state.bottom_plate.size();
  summary.top_plate_spheres = out.state.top_plate_reference.size();
  summary.top_mass = out.state.top_mass;
  summary.neighbour_builds = sim.neighbour_builds();
  summary.threads = threads;
  return out;
}

}  // namespace jammap
