#include "system.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "numerical_error.h"

namespace jammap {

namespace {

Vec3 to_vec(const Triple& t) { return {t[0], t[1], t[2]}; }
Triple to_triple(const Vec3& v) { return {v.x, v.y, v.z}; }

// Wrap one coordinate into [0, l). For the small excursions between neighbour
// builds this subtracts or adds l once, which is exact (Sterbenz): no drift.
// Callers guarantee |x| is within a few box lengths (see check_in_reach).
double wrap(double x, double l, std::int32_t& image) {
  while (x >= l) {
    x -= l;
    ++image;
  }
  while (x < 0) {
    x += l;
    --image;
  }
  return x;
}

// A position that is not finite, or further than a few boxes away, means the
// integration has broken down (or the input is corrupt): stop before wrapping it.
void check_in_reach(const Vec3& p, const Triple& box, bool periodic_z, std::size_t i) {
  const bool ok = std::isfinite(p.z) && std::abs(p.x) < 4 * box[0] && std::abs(p.y) < 4 * box[1] &&
                  (!periodic_z || std::abs(p.z) < 4 * box[2]);
  if (!ok)
    throw NumericalError("particle " + std::to_string(i) + ": position is not finite or ran away (" +
                         std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.z) + ")");
}

}  // namespace

void System::place_top_plate() {
  std::int32_t unused = 0;
  for (std::size_t k = 0; k < n_top; ++k) {
    Vec3 p = top_reference[k];
    p.x = wrap(p.x + top.motion.frac[0], box[0], unused);
    p.y = wrap(p.y + top.motion.frac[1], box[1], unused);
    position[top_begin() + k] = p;
  }
  top.drift_since_build = {};
}

void System::wrap_into_box() {
  for (std::size_t i = 0; i < n_grains; ++i)
    check_in_reach(position[i], box, periodic_z, grain_id.empty() ? i : grain_id[i]);
  for (std::size_t i = 0; i < n_grains; ++i) {
    position[i].x = wrap(position[i].x, box[0], image[i][0]);
    position[i].y = wrap(position[i].y, box[1], image[i][1]);
  }
  if (periodic_z)
    for (std::size_t i = 0; i < n_grains; ++i) position[i].z = wrap(position[i].z, box[2], image[i][2]);
  place_top_plate();
}

void System::move_top_plate(double dt) {
  for (int a = 0; a < 2; ++a) {
    const double step = top.motion.velocity[a] * dt;
    double& f = top.motion.frac[a];
    f += step;
    if (f >= box[a]) {
      f -= box[a];
      ++top.motion.image[a];
    }
    if (f < 0) {
      f += box[a];
      --top.motion.image[a];
    }
  }
  const Vec3 step{top.motion.velocity[0] * dt, top.motion.velocity[1] * dt, 0};
  top.drift_since_build += step;
  for (std::size_t k = top_begin(); k < top_begin() + n_top; ++k) position[k] += step;
}

namespace {

template <class T>
void gather(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  if (v.size() < order.size()) return;
  std::vector<T> moved(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) moved[k] = v[order[k]];
  for (std::size_t k = order.size(); k < v.size(); ++k) moved[k] = v[k];
  v.swap(moved);
}

}  // namespace

void System::set_sizes(const std::vector<double>& grain_sizes, const std::vector<double>& fixed_sizes) {
  size.clear();
  mass.clear();
  largest_size = largest_partner_size = 1;
  bool any = false;
  for (double d : grain_sizes) any |= d != 1;
  for (double d : fixed_sizes) any |= d != 1;
  if (!any) return;
  size.assign(n_particles(), plate_diameter);
  for (std::size_t k = 0; k < n_grains; ++k) size[k] = k < grain_sizes.size() ? grain_sizes[k] : 1.0;
  for (std::size_t k = 0; k < n_fixed; ++k) size[fixed_begin() + k] = k < fixed_sizes.size() ? fixed_sizes[k] : 1.0;
  mass.resize(n_grains);
  for (std::size_t k = 0; k < n_grains; ++k) mass[k] = size[k] * size[k] * size[k];
  update_largest_sizes();
}

void System::update_largest_sizes() {
  largest_size = largest_partner_size = 1;
  if (!sized()) return;
  largest_size = n_grains > 0 ? 0 : 1;
  largest_partner_size = plate_diameter;
  for (std::size_t k = 0; k < n_grains; ++k) largest_size = std::max(largest_size, size[k]);
  for (std::size_t k = n_grains; k < size.size(); ++k) largest_partner_size = std::max(largest_partner_size, size[k]);
}

void System::permute_grains(const std::vector<std::uint32_t>& order) {
  gather(position, order);  // grains first; plate spheres are copied unchanged
  gather(image, order);
  gather(velocity, order);
  gather(angular_velocity, order);
  gather(force, order);
  gather(torque, order);
  gather(grain_id, order);
  gather(size, order);  // plate spheres' and fixed grains' sizes stay in place
  gather(mass, order);
}

System System::in_original_order() const {
  System s = *this;
  if (grain_id.size() != n_grains) return s;
  std::vector<std::uint32_t> order(n_grains);
  for (std::size_t k = 0; k < n_grains; ++k) order[grain_id[k]] = static_cast<std::uint32_t>(k);
  s.permute_grains(order);
  return s;
}

System System::from_record(const StateRecord& r) {
  System s;
  s.box = r.box;
  s.periodic_z = r.periodic_z;
  s.grain_diameter = r.grain_diameter;
  s.n_grains = r.position.size();
  s.n_bottom = r.bottom_plate.size();
  s.n_top = r.top_plate_reference.size();
  s.n_fixed = r.fixed_grains.size();
  s.position.resize(s.n_particles());
  s.image = r.image;
  s.image.resize(s.n_grains, {0, 0, 0});
  s.velocity.resize(s.n_grains);
  s.angular_velocity.resize(s.n_grains);
  s.force.assign(s.n_grains, Vec3{});
  s.torque.assign(s.n_grains, Vec3{});
  s.grain_id.resize(s.n_grains);
  for (std::size_t i = 0; i < s.n_grains; ++i) s.grain_id[i] = static_cast<std::uint32_t>(i);
  for (std::size_t i = 0; i < s.n_grains; ++i) {
    s.position[i] = to_vec(r.position[i]);
    if (i < r.velocity.size()) s.velocity[i] = to_vec(r.velocity[i]);
    if (i < r.angular_velocity.size()) s.angular_velocity[i] = to_vec(r.angular_velocity[i]);
  }
  for (std::size_t k = 0; k < s.n_bottom; ++k) s.position[s.bottom_begin() + k] = to_vec(r.bottom_plate[k]);
  for (const auto& t : r.top_plate_reference) s.top_reference.push_back(to_vec(t));
  for (std::size_t k = 0; k < s.n_fixed; ++k) s.position[s.fixed_begin() + k] = to_vec(r.fixed_grains[k]);
  s.top.mass = r.top_mass;
  s.top.motion = r.top;
  s.set_sizes(r.diameter, r.fixed_diameter);
  s.wrap_into_box();
  return s;
}

StateRecord System::frame_header(std::int64_t step, double time) const {
  StateRecord r;
  r.box = box;
  r.periodic_z = periodic_z;
  r.grain_diameter = grain_diameter;
  r.step = step;
  r.time = time;
  r.top_mass = top.mass;
  r.top = top.motion;
  return r;
}

void System::record_grain_array(GrainArray array, StateRecord& r) const {
  // Written in original ids, whatever the memory order.
  auto original = [&](std::size_t k) { return grain_id.size() == n_grains ? grain_id[k] : k; };
  // Positions in the record are wrapped, whatever the state of the neighbour build;
  // the image counts the wraps.
  auto wrapped = [&](std::size_t k, std::array<std::int32_t, 3>& img) {
    img = image[k];
    Vec3 p = position[k];
    p.x = wrap(p.x, box[0], img[0]);
    p.y = wrap(p.y, box[1], img[1]);
    if (periodic_z) p.z = wrap(p.z, box[2], img[2]);
    return p;
  };
  std::array<std::int32_t, 3> img;
  switch (array) {
    case GrainArray::position:
      r.position.resize(n_grains);
      for (std::size_t k = 0; k < n_grains; ++k) r.position[original(k)] = to_triple(wrapped(k, img));
      break;
    case GrainArray::image:
      r.image.resize(n_grains);
      for (std::size_t k = 0; k < n_grains; ++k) {
        wrapped(k, img);
        r.image[original(k)] = img;
      }
      break;
    case GrainArray::velocity:
      r.velocity.resize(n_grains);
      for (std::size_t k = 0; k < n_grains; ++k) r.velocity[original(k)] = to_triple(velocity[k]);
      break;
    case GrainArray::angular_velocity:
      r.angular_velocity.resize(n_grains);
      for (std::size_t k = 0; k < n_grains; ++k) r.angular_velocity[original(k)] = to_triple(angular_velocity[k]);
      break;
  }
}

StateRecord System::to_record(std::int64_t step, double time) const {
  StateRecord r = frame_header(step, time);
  for (GrainArray array : kGrainArrays) record_grain_array(array, r);
  if (sized()) {
    r.diameter.resize(n_grains);
    for (std::size_t k = 0; k < n_grains; ++k) r.diameter[grain_id.size() == n_grains ? grain_id[k] : k] = size[k];
    for (std::size_t k = 0; k < n_fixed; ++k) r.fixed_diameter.push_back(size[fixed_begin() + k]);
  }
  for (std::size_t k = 0; k < n_bottom; ++k) r.bottom_plate.push_back(to_triple(position[bottom_begin() + k]));
  for (const auto& t : top_reference) r.top_plate_reference.push_back(to_triple(t));
  for (std::size_t k = 0; k < n_fixed; ++k) r.fixed_grains.push_back(to_triple(position[fixed_begin() + k]));
  return r;
}

}  // namespace jammap
