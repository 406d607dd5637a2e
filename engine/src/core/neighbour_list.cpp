#include "neighbour_list.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace jammap {

namespace {

int cells_along(double length, double cutoff) { return std::max(1, static_cast<int>(std::floor(length / cutoff))); }

// A spring worth carrying over: any bit set (-0 components included, so that carrying
// only these is bitwise carrying all).

bool any_bit_set(const Vec3& u) {
  return u.x != 0 || u.y != 0 || u.z != 0 || std::signbit(u.x) || std::signbit(u.y) || std::signbit(u.z);
}

}  // namespace

namespace {

bool zero_with_negative_sign(const Vec3& u) {
  return u.x == 0 && u.y == 0 && u.z == 0 && (std::signbit(u.x) || std::signbit(u.y) || std::signbit(u.z));
}

// Keeps (sorted) a pair whose spring ended as a zero with a -0.
void keep(SpringStore& store, std::uint32_t p, const Vec3& u) {
  const auto at = std::lower_bound(store.kept_pair.begin(), store.kept_pair.end(), p);
  const auto k = at - store.kept_pair.begin();
  store.kept_pair.insert(at, p);
  store.kept_u.insert(store.kept_u.begin() + k, u);
}

// Calls f(pair, spring) for the entries of `store`, its kept ones included, in pair order.
template <class F>
void for_each_spring(const SpringStore& store, F&& f) {
  std::size_t a = 0, b = 0;
  while (a < store.pair.size() || b < store.kept_pair.size()) {
    if (b == store.kept_pair.size() || (a < store.pair.size() && store.pair[a] < store.kept_pair[b])) {
      f(store.pair[a], store.u[a]);
      ++a;
    } else {
      f(store.kept_pair[b], store.kept_u[b]);
      ++b;
    }
  }
}

}  // namespace

void align_springs(SpringStore& store, const std::uint32_t* touch, std::size_t n_touch) {
  const std::size_t n_old = store.pair.size();
  // Most steps of a jammed state: the same contacts, nothing to move.
  if (n_old == n_touch && std::equal(touch, touch + n_touch, store.pair.data())) return;
  if (n_touch > n_old) {
    store.pair.resize(n_touch);
    store.u.resize(n_touch);
  }
  std::uint32_t* pair = store.pair.data();
  SpringColumns& u = store.u;
  // Old entries are read at k (k >= c: slot c is read before it is rewritten), or from
  // `ahead`, where an entry is moved when its slot is about to be rewritten unread
  // (more contacts began than ended so far); ahead holds old entries before k, in order.
  store.ahead_pair.clear();
  store.ahead_u.clear();
  std::size_t k = 0, head = 0, ahead = 0;
  const bool any_kept = !store.kept_pair.empty();
  auto end_contact = [&](std::uint32_t q, const Vec3& v) {
    if (zero_with_negative_sign(v)) keep(store, q, v);
  };
  std::size_t c = 0;
  while (c < n_touch) {
    if (head == ahead && !any_kept) {
      // A run of contacts that go on: their springs move down together (if any ended
      // before them), the pairs are touch's.
      std::size_t run = 0;
      const std::size_t most = std::min(n_touch - c, n_old - k);
      while (run < most && pair[k + run] == touch[c + run]) ++run;
      if (run > 0) {
        if (k != c) {
          u.move(c, k, run);
          std::memcpy(pair + c, touch + c, run * sizeof(std::uint32_t));
        }
        c += run, k += run;
        continue;
      }
    }
    const std::uint32_t p = touch[c];
    if (k <= c && k < n_old) {  // slot c is about to be rewritten: move what it holds ahead
      store.ahead_pair.push_back(pair[k]);
      store.ahead_u.push_back(u[k]);
      ++k, ++ahead;
    }
    Vec3 v;  // a contact that begins: +0
    bool found = false;
    while (head < ahead) {
      const std::uint32_t q = store.ahead_pair[head];
      if (q > p) break;
      if (q == p)
        v = store.ahead_u[head], found = true;
      else
        end_contact(q, store.ahead_u[head]);
      ++head;
      if (found) break;
    }
    if (!found && head == ahead)
      for (; k < n_old && pair[k] <= p; ++k) {
        if (pair[k] == p) {
          v = u[k], found = true;
          ++k;
          break;
        }
        end_contact(pair[k], u[k]);
      }
    if (!found && any_kept) {
      const auto at = std::lower_bound(store.kept_pair.begin(), store.kept_pair.end(), p);
      if (at != store.kept_pair.end() && *at == p) {
        const auto e = at - store.kept_pair.begin();
        v = store.kept_u[static_cast<std::size_t>(e)];
        store.kept_pair.erase(at);
        store.kept_u.erase(store.kept_u.begin() + e);
      }
    }
    pair[c] = p;
    u.set(c, v);
    ++c;
  }
  for (; head < ahead; ++head) end_contact(store.ahead_pair[head], store.ahead_u[head]);
  for (; k < n_old; ++k) end_contact(pair[k], u[k]);
  store.pair.resize(n_touch);
  store.u.resize(n_touch);
}

std::vector<Vec3> springs_per_pair(const PairList& list) {
  if (!has_springs(list)) return {};
  std::vector<Vec3> out(list.pairs.size(), Vec3{});
  for (const SpringStore& store : list.springs) {
    for (std::size_t e = 0; e < store.pair.size(); ++e) out[store.pair[e]] = store.u[e];
    for (std::size_t e = 0; e < store.kept_pair.size(); ++e) out[store.kept_pair[e]] = store.kept_u[e];
  }
  return out;
}

void set_springs_per_pair(PairList& list, const std::vector<Vec3>& per_pair) {
  list.springs.clear();
  if (per_pair.empty() && !list.pairs.empty()) return;
  if (per_pair.size() != list.pairs.size()) throw std::invalid_argument("springs: expected one per pair");
  SpringStore store;
  store.end = per_pair.size();
  for (std::size_t p = 0; p < per_pair.size(); ++p)
    if (any_bit_set(per_pair[p])) {
      store.pair.push_back(static_cast<std::uint32_t>(p));
      store.u.push_back(per_pair[p]);
    }
  list.springs.push_back(std::move(store));
}

void split_springs(PairList& list, const std::vector<std::size_t>& bound) {
  if (!has_springs(list)) return;
  if (list.springs.size() == bound.size() - 1) {
    bool same = true;
    for (std::size_t r = 0; r + 1 < bound.size(); ++r)
      same = same && list.springs[r].first == bound[r] && list.springs[r].end == bound[r + 1];
    if (same) return;
  }
  std::vector<SpringStore> split(bound.size() - 1);
  for (std::size_t r = 0; r < split.size(); ++r) split[r].first = bound[r], split[r].end = bound[r + 1];
  std::size_t r = 0;
  for (const SpringStore& store : list.springs)  // consecutive ranges: entries come in pair order
    for_each_spring(store, [&](std::uint32_t p, const Vec3& u) {
      while (r + 1 < split.size() && p >= split[r].end) ++r;
      split[r].pair.push_back(p);
      split[r].u.push_back(u);
    });
  list.springs.swap(split);
}

void springs_to_carry(const PairList& list, std::vector<CarriedSpring>& out) {
  out.clear();
  for (const SpringStore& store : list.springs)
    for_each_spring(store, [&](std::uint32_t p, const Vec3& u) {
      if (any_bit_set(u)) out.push_back({list.pairs[p].key(), u});
    });
}

void carry_springs_over(const std::vector<CarriedSpring>& previous, PairList& next) {
  SpringStore store;
  store.end = next.pairs.size();
  std::size_t a = 0;
  for (std::size_t b = 0; b < next.pairs.size() && a < previous.size(); ++b) {
    const std::uint64_t key = next.pairs[b].key();
    while (a < previous.size() && previous[a].key < key) ++a;
    if (a < previous.size() && previous[a].key == key) {
      store.pair.push_back(static_cast<std::uint32_t>(b));
      store.u.push_back(previous[a].spring);
    }
  }
  next.springs.clear();
  next.springs.push_back(std::move(store));
}

void rename_grains(std::vector<CarriedSpring>& carried, const std::vector<std::uint32_t>& new_index,
                   std::size_t n_grains) {
  for (CarriedSpring& c : carried) {
    std::uint32_t i = new_index[c.key >> 32], j = static_cast<std::uint32_t>(c.key);
    if (j < n_grains) j = new_index[j];
    if (i > j) {
      std::swap(i, j);
      c.spring = -c.spring;
    }
    c.key = (static_cast<std::uint64_t>(i) << 32) | j;
  }
  std::sort(carried.begin(), carried.end(), [](const CarriedSpring& a, const CarriedSpring& b) { return a.key < b.key; });
}

void rename_grains(PairList& list, const std::vector<std::uint32_t>& new_index, std::size_t n_grains) {
  const bool springs = has_springs(list);
  std::vector<Vec3> spring = springs_per_pair(list);
  const bool images_z = !list.image_z.empty();
  for (std::size_t p = 0; p < list.pairs.size(); ++p) {
    Pair& pair = list.pairs[p];
    pair.i = new_index[pair.i];
    if (pair.j < n_grains) pair.j = new_index[pair.j];
    if (pair.i > pair.j) {
      // r_ji = -r_ij: the shift and the spring (displacement of i relative to j) flip.
      const std::uint32_t i = pair.i;
      pair.i = pair.j;
      pair.j = i;
      pair.image_x = opposite_image(pair.image_x);
      pair.image_y = opposite_image(pair.image_y);
      if (images_z) list.image_z[p] = static_cast<std::uint8_t>(opposite_image(list.image_z[p]));
      if (springs) spring[p] = -spring[p];
    }
  }
  // Counting sort by i (stable), then by j within each i: O(pairs).
  std::vector<std::uint32_t> start(n_grains + 1, 0);
  for (const Pair& pair : list.pairs) ++start[pair.i + 1];
  for (std::size_t k = 0; k < n_grains; ++k) start[k + 1] += start[k];
  std::vector<std::uint32_t> order(list.pairs.size());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t p = 0; p < list.pairs.size(); ++p) order[fill[list.pairs[p].i]++] = static_cast<std::uint32_t>(p);
  for (std::size_t k = 0; k < n_grains; ++k)
    std::sort(order.begin() + start[k], order.begin() + start[k + 1],
              [&](std::uint32_t a, std::uint32_t b) { return list.pairs[a].j < list.pairs[b].j; });
  std::vector<Pair> pairs(list.pairs.size());
  std::vector<Vec3> sorted_spring(spring.size());
  std::vector<std::uint8_t> image_z(list.image_z.size());
  for (std::size_t p = 0; p < order.size(); ++p) {
    pairs[p] = list.pairs[order[p]];
    if (springs) sorted_spring[p] = spring[order[p]];
    if (images_z) image_z[p] = list.image_z[order[p]];
  }
  list.pairs.swap(pairs);
  list.image_z.swap(image_z);
  if (springs) set_springs_per_pair(list, sorted_spring);
}

double NeighbourBuilder::max_displacement2(const System& s, std::size_t begin, std::size_t end) const {
  double max2 = norm2(s.top.drift_since_build);
  for (std::size_t i = begin; i < end; ++i) max2 = std::max(max2, norm2(s.position[i] - position_at_build_[i]));
  return max2;
}

bool NeighbourBuilder::needs_rebuild(const System& s) const {
  return needs_rebuild_for(s, max_displacement2(s, 0, s.n_grains));
}

void NeighbourBuilder::reorder(System& s) {
  // Order of the cells: columns (x, y) in row-major order, z fastest inside a column.
  // The slab is thin in z, so a grain's partners lie within about one row of columns.
  const std::size_t n = s.n_grains, n_cells = static_cast<std::size_t>(nx_) * ny_ * nz_;
  auto rank = [&](std::uint32_t c) {
    const std::uint32_t cx = c % static_cast<std::uint32_t>(nx_), cy = (c / nx_) % ny_, cz = c / (nx_ * ny_);
    return (cy * static_cast<std::uint32_t>(nx_) + cx) * static_cast<std::uint32_t>(nz_) + cz;
  };
  std::vector<std::uint32_t> start(n_cells + 1, 0);
  for (std::size_t k = 0; k < n; ++k) ++start[rank(particle_cell_[k]) + 1];
  for (std::size_t c = 0; c < n_cells; ++c) start[c + 1] += start[c];
  std::vector<std::uint32_t> order(n), new_index(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t to = start[rank(particle_cell_[k])]++;
    order[to] = static_cast<std::uint32_t>(k);
    new_index[k] = to;
  }
  s.permute_grains(order);
  if (with_springs_)
    for (auto& carried : carried_) rename_grains(carried, new_index, n);
}

void NeighbourBuilder::bin_particles(const System& s, double cutoff) {
  const std::size_t n = s.n_particles();
  double zlo = INFINITY, zhi = -INFINITY;
  for (const Vec3& p : s.position) {
    zlo = std::min(zlo, p.z);
    zhi = std::max(zhi, p.z);
  }
  nx_ = cells_along(s.box[0], cutoff);
  ny_ = cells_along(s.box[1], cutoff);
  if (s.periodic_z) {  // grains are wrapped into [0, l_z): cells tile the period
    nz_ = cells_along(s.box[2], cutoff);
    z_min_ = 0;
    cell_z_ = s.box[2] / nz_;
  } else {
    nz_ = std::min(cells_along(zhi - zlo + 1e-9, cutoff), 1 << 16);
    z_min_ = zlo;
    cell_z_ = std::max(cutoff, (zhi - zlo + 1e-9) / nz_);
  }
  const std::size_t n_cells = static_cast<std::size_t>(nx_) * ny_ * nz_;

  // Counting sort by cell: members of a cell stay in increasing id order.
  particle_cell_.resize(n);
  cell_start_.assign(n_cells + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& p = s.position[k];
    const int cx = std::min(nx_ - 1, static_cast<int>(p.x / s.box[0] * nx_));
    const int cy = std::min(ny_ - 1, static_cast<int>(p.y / s.box[1] * ny_));
    const int cz = std::min(nz_ - 1, static_cast<int>((p.z - z_min_) / cell_z_));
    particle_cell_[k] = static_cast<std::uint32_t>((cz * ny_ + cy) * nx_ + cx);
    ++cell_start_[particle_cell_[k] + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_members_.resize(n);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t k = 0; k < n; ++k) cell_members_[fill[particle_cell_[k]]++] = static_cast<std::uint32_t>(k);
}

void NeighbourBuilder::build_list_for(const System& s, double cutoff, NeighbourLists& lists) {
  const double lx = s.box[0], ly = s.box[1], lz = s.box[2], cut2 = cutoff * cutoff;
  const bool periodic_z = s.periodic_z;
  for (PairList* l : {&lists.grain_grain, &lists.grain_bottom, &lists.grain_top}) {
    l->pairs.clear();
    l->image_z.clear();
    l->shifts = periodic_z ? ImageShifts(lx, ly, lz) : ImageShifts(lx, ly);
  }
  std::vector<std::uint32_t> neighbour_cells;
  neighbour_cells.reserve(27);
  for (std::uint32_t i = 0; i < s.n_grains; ++i) {
    const std::uint32_t c = particle_cell_[i];
    const int cx = static_cast<int>(c % nx_), cy = static_cast<int>((c / nx_) % ny_),
              cz = static_cast<int>(c / (nx_ * ny_));
    // Unique neighbour cells: with fewer than three cells along a periodic axis the
    // same cell would otherwise be visited twice.
    neighbour_cells.clear();
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = periodic_z ? (cz + dz + nz_) % nz_ : cz + dz;
      if (z < 0 || z >= nz_) continue;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = (cx + dx + nx_) % nx_, y = (cy + dy + ny_) % ny_;
          neighbour_cells.push_back(static_cast<std::uint32_t>((z * ny_ + y) * nx_ + x));
        }
    }
    std::sort(neighbour_cells.begin(), neighbour_cells.end());
    neighbour_cells.erase(std::unique(neighbour_cells.begin(), neighbour_cells.end()), neighbour_cells.end());

    candidates_.clear();
    const Vec3 pi = s.position[i];
    // Sized grains: each pair's own range, R_i + R_j + skin (as LAMMPS' bins), so that
    // the small grains do not list their neighbours out to the large ones' reach.
    const bool sized = s.sized();
    const double half_scale = 0.5 * s.grain_diameter, r_i = sized ? half_scale * s.size[i] : 0.0;
    for (std::uint32_t cell : neighbour_cells)
      for (std::uint32_t m = cell_start_[cell]; m < cell_start_[cell + 1]; ++m) {
        const std::uint32_t j = cell_members_[m];
        if (j <= i) continue;
        const Vec3 raw = pi - s.position[j];
        const double kx = std::round(raw.x / lx), ky = std::round(raw.y / ly);
        const double kz = periodic_z ? std::round(raw.z / lz) : 0.0;
        const Vec3 r{raw.x - lx * kx, raw.y - ly * ky, raw.z - lz * kz};
        if (std::abs(kx) > 1 || std::abs(ky) > 1 || std::abs(kz) > 1)
          throw std::logic_error("neighbour list: particle " + std::to_string(j) + " outside the periodic box");
        double pair_cut2 = cut2;
        if (sized) {
          const double reach = r_i + (j < s.n_grains ? half_scale : 0.5) * s.size[j] + skin_;
          pair_cut2 = reach * reach;
        }
        if (norm2(r) < pair_cut2)
          candidates_.push_back({{i, j, image_code(kx), image_code(ky)}, static_cast<std::uint8_t>(image_code(kz))});
      }
    std::sort(candidates_.begin(), candidates_.end(),
              [](const Candidate& a, const Candidate& b) { return a.pair.j < b.pair.j; });
    for (const Candidate& c : candidates_) {
      const Pair& p = c.pair;
      // Fixed grains (ids after the top plate's) are fixed spheres: the bottom list.
      PairList& list = p.j < s.n_grains                                   ? lists.grain_grain
                       : p.j < s.top_begin() || p.j >= s.fixed_begin() ? lists.grain_bottom
                                                                          : lists.grain_top;
      list.pairs.push_back(p);
      if (periodic_z) list.image_z.push_back(c.image_z);
    }
  }
}

void NeighbourBuilder::keep_springs(const NeighbourLists& lists) {
  springs_to_carry(lists.grain_grain, carried_[0]);
  springs_to_carry(lists.grain_bottom, carried_[1]);
  springs_to_carry(lists.grain_top, carried_[2]);
}

void NeighbourBuilder::build(System& s, NeighbourLists& lists) {
  // Range: the largest contact distance in the system plus the skin (the largest grain
  // against the largest grain, plate sphere or fixed grain).
  const double d = s.largest_grain_diameter();
  const double partner = s.sized() ? s.largest_partner_size : s.plate_diameter;
  const double contact = std::max(d, 0.5 * (d + partner));
  const double cutoff = contact + skin_;
  if (s.n_particles() >= Pair::max_particles)
    throw std::invalid_argument("system: expected fewer than " + std::to_string(Pair::max_particles) + " particles");
  if (s.box[0] < 2 * cutoff || s.box[1] < 2 * cutoff || (s.periodic_z && s.box[2] < 2 * cutoff))
    throw std::invalid_argument(std::string("system.box: expected l_x, l_y") + (s.periodic_z ? ", l_z" : "") +
 " >= 2 (D + integration.skin) = " + std::to_string(2 * cutoff) +
                                " for the minimum-image convention");
  s.wrap_into_box();
  if (with_springs_) keep_springs(lists);
  bin_particles(s, cutoff);
  if (reorder_every_ > 0 && builds_ % static_cast<std::uint64_t>(reorder_every_) == 0) {
    reorder(s);
    bin_particles(s, cutoff);
  }
  build_list_for(s, cutoff, lists);
  if (with_springs_) {
    carry_springs_over(carried_[0], lists.grain_grain);
    carry_springs_over(carried_[1], lists.grain_bottom);
    carry_springs_over(carried_[2], lists.grain_top);
    // Released, not kept for the next build: 32 B per live spring would otherwise sit
    // beside the lists through every snapshot (the run's peak memory).
    for (auto& carried : carried_) std::vector<CarriedSpring>().swap(carried);
  }
  // The cell lists are scratch of this build only (see the header).
  std::vector<std::uint32_t>().swap(cell_start_);
  std::vector<std::uint32_t>().swap(cell_members_);
  std::vector<std::uint32_t>().swap(particle_cell_);
  std::vector<Candidate>().swap(candidates_);
  position_at_build_.assign(s.position.begin(), s.position.begin() + static_cast<std::ptrdiff_t>(s.n_grains));
  diameter_at_build_ = s.largest_grain_diameter();
  ++builds_;
}

}  // namespace jammap
