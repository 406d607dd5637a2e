// The pair loop, written once with the contact law and the kind of partner as
// template parameters (the HOOMD "evaluator" pattern): a frictionless law never
// touches springs or angular velocities, a fixed plate never loads a velocity, and
// observables (contact count, energy, virial, contact records) are computed only
// on the steps that asked for them.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include "contact_law.h"
#include "neighbour_list.h"
#include "state_record.h"
#include "vec3.h"

namespace jammap {

enum class Partner { grain, fixed_plate, moving_plate };

// Velocities the kernels read: those of the half step, v(t + dt/2), which is where
// velocity Verlet has them when forces at t + dt are computed. They are the exact
// displacement rate over the step, so springs advance by v dt without error; the
// dashpots see them too, as in LAMMPS. (An extrapolated end-of-step velocity was
// tried and measured: it did not reduce the restitution error, whose ~3e-3 scatter at
// dt = 1e-4 comes from where first touch falls between steps; docs/architecture.md.)
struct Kinematics {
  const Vec3* velocity = nullptr;
  const Vec3* angular_velocity = nullptr;
  Vec3 plate_velocity;
  // The moving plate's sphere positions, if not those of `position`: sphere j at
  // top_position[j - top_begin] (with several threads, each thread's own copy, so that
  // no thread reads the lines the plate's mover wrote this step).
  const Vec3* top_position = nullptr;
  std::uint32_t top_begin = 0;
};

struct PairGeometry {
  double contact_distance = 1;  // (d_i + d_j) / 2
  double m_eff = 0.5;
  double radius_i = 0.5, radius_j = 0.5;  // lever arms
  // Sized systems (the `Sized` kernels; the scalars above are then unused): each pair's
  // radii R_i = scale_i size[i], R_j = scale_j size[j], contact distance R_i + R_j, and
  // reduced mass from mass[i] and the partner's: mass[j] for a grain, infinite for a
  // fixed sphere, partner_mass for the moving plate (0: held, infinite).
  const double* size = nullptr;  // per particle (System::size)
  const double* mass = nullptr;  // per grain
  double scale_i = 0.5, scale_j = 0.5;
  double partner_mass = 0;
};

struct Observation {
  std::size_t contacts = 0;
  double elastic_energy = 0;
  std::array<double, 9> virial{};                 // sum over contacts of r_ij (x) F_ij, row-major
  std::vector<ContactRecord>* records = nullptr;  // filled when non-null
};

// What a thread owes grains it does not own: the reaction on partner j of one contact.
struct HaloForce {
  std::uint32_t j;
  Vec3 force, torque;
};

// Pass 2 of add_pair_forces works on blocks of touching pairs in structure-of-arrays
// form, so that the per-contact arithmetic (compute_contacts) vectorises.
struct ContactBlock {
  static constexpr std::size_t size = 64;
  // In: r_ij (with its periodic shift), v_i - v_j, R_i w_i + R_j w_j (the springs are
  // read and advanced where they are stored: SpringColumns).
  // Out: the force f on i, n x ft, and for the observables the normal magnitude fn,
  // the normal n, the overlap and ft.
  double rx[size], ry[size], rz[size];
  double vx[size], vy[size], vz[size];
  double wx[size], wy[size], wz[size];
  double fx[size], fy[size], fz[size];
  double tx[size], ty[size], tz[size];
  double nx[size], ny[size], nz[size];
  double fn[size], delta[size];
  double ftx[size], fty[size], ftz[size];
  // Sized systems only: each contact's distance R_i + R_j, reduced mass and radii.
  double sig[size], meff[size], ri[size], rj[size];
};

// The contact law on contacts [0, m) of a block, whose springs are ux[0, m), uy, uz
// (advanced in place; unused by a frictionless law): every expression as in a one-loop
// kernel, so each element is bitwise what the scalar code gives. Baseline x86-64 has
// 2-double vectors (SSE2); an AVX2 clone with 4 and an AVX-512 one with 8, picked at
// load time on CPUs that have them, are the same arithmetic: AVX2 alone has no fused
// multiply-add, and the engine is compiled with -ffp-contract=off, so the AVX-512
// clone (whose target has FMA) never fuses either. The AVX-512 clone is 13 % of the
// jammed step (docs/architecture.md, "Speed, sixth round").
// What only the observables need is stored only when they are observed.
// `Sized`: each contact's distance and reduced mass come from the block (sig, meff),
// not from the scalars sigma and m_eff.
template <bool Observe, class Law, bool Sized = false>
__attribute__((target_clones("avx512f", "avx2", "default"))) void compute_contacts(const Law& law, double sigma, double m_eff,
                                                                        double slip_dt, ContactBlock& b,
                                                                        std::size_t m, double* __restrict ux,
                                                                        double* __restrict uy,
                                                                        double* __restrict uz) {
  const auto normal = law.normal;
  [[maybe_unused]] const auto tan = law.tangential;
  for (std::size_t c = 0; c < m; ++c) {
    if constexpr (Sized) sigma = b.sig[c], m_eff = b.meff[c];
    const Vec3 r{b.rx[c], b.ry[c], b.rz[c]};
    const double dist = std::sqrt(norm2(r));
    const Vec3 nrm = (1.0 / dist) * r;
    const double delta = sigma - dist;
    const Vec3 v_rel{b.vx[c], b.vy[c], b.vz[c]};
    const double fn = normal.magnitude(delta, dot(v_rel, nrm), m_eff);
    Vec3 f = fn * nrm;
    if constexpr (Law::frictional) {
      // Contact-point velocity: (v_i - v_j) - (R_i w_i + R_j w_j) x n.
      const Vec3 w_sum{b.wx[c], b.wy[c], b.wz[c]};
      const Vec3 vc = v_rel - cross(w_sum, nrm);
      const Vec3 vt = vc - dot(vc, nrm) * nrm;
      Vec3 u = tan.advance_spring(Vec3{ux[c], uy[c], uz[c]}, nrm, slip_dt * vt);
      const Vec3 ft = tan.force(u, vt, m_eff, fn, normal.k_n * delta);
      f += ft;
      const Vec3 n_x_ft = cross(nrm, ft);
      ux[c] = u.x, uy[c] = u.y, uz[c] = u.z;
      b.tx[c] = n_x_ft.x, b.ty[c] = n_x_ft.y, b.tz[c] = n_x_ft.z;
      if constexpr (Observe) b.ftx[c] = ft.x, b.fty[c] = ft.y, b.ftz[c] = ft.z;
    }
    b.fx[c] = f.x, b.fy[c] = f.y, b.fz[c] = f.z;
    if constexpr (Observe) {
      b.fn[c] = fn, b.delta[c] = delta;
      b.nx[c] = nrm.x, b.ny[c] = nrm.y, b.nz[c] = nrm.z;
    }
  }
}

// Index scratch of the pair passes, sized to a thread's pairs but written only in part
// (the touching pairs, the near pairs): its
// elements are not zeroed, so the pages never written are never resident.
template <class T>
struct UninitialisedAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitialisedAllocator<U>;
  };
  UninitialisedAllocator() = default;
  template <class U>
  UninitialisedAllocator(const UninitialisedAllocator<U>&) {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;  // default-initialised: no store
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
using IndexScratch = std::vector<std::uint32_t, UninitialisedAllocator<std::uint32_t>>;

// The near pairs of one thread's range of a list: those closer than contact + margin
// at the last full pass, in increasing order. Until the pairs may have closed that
// margin (the caller's bound on how far the particles moved since), no other pair of
// the range can touch, so pass 1 looks at these only.
struct NearPairs {
  double margin = 0;                // D; 0: no near list, every pass is full
  bool full = true;                 // in: scan the whole range (and refill the near list)
  IndexScratch index;                // capacity scratch; the first `count` are the near pairs
  std::size_t count = 0;
};

// Adds the forces of pairs [begin, end) of `list`. Threads call it on disjoint ranges
// of pairs whose i they own (grains below `halo_begin`); a partner grain j >= halo_begin
// belongs to another thread, and its reaction goes to `halo` instead, in pair order.
// With `near` (margin > 0), pass 1 scans only its pairs unless near->full.
// `PeriodicZ`: the box is periodic in z, and the list carries each pair's z image.
// `Sized`: per-grain radii and masses (PairGeometry's size, mass, scales); chosen once
// per run, so that a monodisperse system runs the code it ran before sizes existed.
template <Partner P, bool Observe, class Law, bool PeriodicZ = false, bool Sized = false>
void add_pair_forces(const Law& law, PairList& list, std::size_t begin, std::size_t end,
                     const Vec3* __restrict position, const Kinematics& k, const PairGeometry& g, double slip_dt,
                     Vec3* __restrict force, Vec3* __restrict torque, Vec3& partner_force, Observation* obs,
                     std::uint32_t halo_begin, std::vector<HaloForce>* halo, IndexScratch& touching,
                     NearPairs* near = nullptr) {
  constexpr bool frictional = Law::frictional;
  // Everything loop-invariant in locals: the stores to force[j] could otherwise alias
  // the law and the geometry, and the compiler would reload them every pair.
  const auto normal = law.normal;
  const double sigma = g.contact_distance, sigma2 = sigma * sigma;
  const double m_eff = g.m_eff, radius_i = g.radius_i, radius_j = g.radius_j;
  [[maybe_unused]] const double* __restrict size = g.size;
  [[maybe_unused]] const double* __restrict mass = g.mass;
  [[maybe_unused]] const double scale_i = g.scale_i, scale_j = g.scale_j, partner_mass = g.partner_mass;
  // A sized pair's contact distance R_i + R_j.
  [[maybe_unused]] auto pair_sigma = [&](const Pair& pair) { return scale_i * size[pair.i] + scale_j * size[pair.j]; };
  const Vec3* __restrict velocity = k.velocity;
  const Vec3* __restrict angular_velocity = k.angular_velocity;
  const Vec3 plate_velocity = k.plate_velocity;
  // Where partner j's position is: the grains' array, or the moving plate's own copy.
  [[maybe_unused]] const Vec3* __restrict top_position = k.top_position;
  [[maybe_unused]] const std::uint32_t top_begin = k.top_begin;
  auto partner_position = [&](std::uint32_t j) -> const Vec3& {
    if constexpr (P == Partner::moving_plate)
      if (top_position) return top_position[j - top_begin];
    return position[j];
  };
  const Pair* __restrict pairs = list.pairs.data();
  const ImageShifts shifts = list.shifts;
  // The springs of this range: those of the pairs that touched at the last evaluation
  // (SpringStore), rewritten below for the pairs touching now.
  SpringStore* store = nullptr;
  if constexpr (frictional) {
    for (SpringStore& candidate : list.springs)
      if (candidate.first == begin && candidate.end == end) store = &candidate;
    if (store == nullptr) throw std::logic_error("pair loop: no springs for this range of pairs");
  }
  [[maybe_unused]] const std::uint8_t* __restrict image_z = PeriodicZ ? list.image_z.data() : nullptr;
  // Pass 1, without branches: which pairs overlap (most listed pairs are within the
  // skin but not touching, in no predictable pattern). A NaN distance counts as
  // touching, so that it propagates. The springs are not looked at: those of the
  // contacts that ended are found by align_springs, from the touching pairs.
  // The touching pairs (in increasing order) are the same whichever pairs are scanned,
  // so the near list changes no result.
  const std::size_t n = end - begin;
  if (touching.size() < n) touching.resize(n);
  std::uint32_t* __restrict touch = touching.data();
  std::size_t n_touch = 0;
  auto visit = [&](std::size_t p, const Vec3& r) {
    double contact2 = sigma2;
    if constexpr (Sized) {
      const double sp = pair_sigma(pairs[p]);
      contact2 = sp * sp;
    }
    const bool touches = !(norm2(r) >= contact2);
    touch[n_touch] = static_cast<std::uint32_t>(p);
    n_touch += touches;
  };
  auto separation = [&](std::size_t p) {
    const Pair pair = pairs[p];
    Vec3 r = position[pair.i] - partner_position(pair.j);
    r.x += shifts.x[pair.image_x];
    r.y += shifts.y[pair.image_y];
    if constexpr (PeriodicZ) r.z += shifts.z[image_z[p]];
    return r;
  };
  if (near == nullptr || !(near->margin > 0)) {
    for (std::size_t p = begin; p < end; ++p) visit(p, separation(p));
  } else if (near->full) {
    // A NaN distance is near too, so that it stays in the scan.
    const double near2 = (sigma + near->margin) * (sigma + near->margin);
    if (near->index.size() < n) near->index.resize(n);
    std::uint32_t* __restrict out = near->index.data();
    std::size_t n_near = 0;
    for (std::size_t p = begin; p < end; ++p) {
      const Vec3 r = separation(p);
      visit(p, r);
      out[n_near] = static_cast<std::uint32_t>(p);
      if constexpr (Sized) {
        const double reach = pair_sigma(pairs[p]) + near->margin;
        n_near += !(norm2(r) >= reach * reach);
      } else {
        n_near += !(norm2(r) >= near2);
      }
    }
    near->count = n_near;
  } else {
    const std::uint32_t* __restrict in = near->index.data();
    for (std::size_t q = 0; q < near->count; ++q) visit(in[q], separation(in[q]));
  }
  // The springs: entry c of the store becomes touch[c]'s (the history of a contact
  // dies with the overlap: those that ended leave the store).
  [[maybe_unused]] double *spring_x = nullptr, *spring_y = nullptr, *spring_z = nullptr;
  if constexpr (frictional) {
    align_springs(*store, touch, n_touch);
    spring_x = store->u.x.data(), spring_y = store->u.y.data(), spring_z = store->u.z.data();
  }

  // Pass 2, the touching pairs, in blocks: (a) gather each contact's inputs, (b) the
  // arithmetic on structure-of-arrays, where it vectorises, (c) the sums, serially in
  // pair order, so the floating-point summation order is that of a one-loop kernel
  // and the results are bitwise the same (IEEE +, *, / and sqrt are exact per element).
  // The pairs come sorted by i: what belongs to i is summed in registers, stored once.
  ContactBlock b;
  std::uint32_t current = n_touch > 0 ? pairs[touch[0]].i : 0;
  Vec3 force_i, torque_i, on_partner;
  for (std::size_t c0 = 0; c0 < n_touch; c0 += ContactBlock::size) {
    const std::size_t m = std::min(ContactBlock::size, n_touch - c0);
    for (std::size_t c = 0; c < m; ++c) {
      const std::size_t p = touch[c0 + c];
      const Pair pair = pairs[p];
      const std::uint32_t i = pair.i, j = pair.j;
      Vec3 r = position[i] - partner_position(j);
      r.x += shifts.x[pair.image_x];
      r.y += shifts.y[pair.image_y];
      if constexpr (PeriodicZ) r.z += shifts.z[image_z[p]];
      Vec3 v_rel = velocity[i];
      if constexpr (P == Partner::grain) v_rel -= velocity[j];
      if constexpr (P == Partner::moving_plate) v_rel -= plate_velocity;
      b.rx[c] = r.x, b.ry[c] = r.y, b.rz[c] = r.z;
      b.vx[c] = v_rel.x, b.vy[c] = v_rel.y, b.vz[c] = v_rel.z;
      [[maybe_unused]] double r_i = radius_i, r_j = radius_j;
      if constexpr (Sized) {
        // LAMMPS' gran/hooke/history: m_eff = m_i m_j / (m_i + m_j), the moving grain's
        // own mass against a frozen (fixed) partner.
        r_i = scale_i * size[i], r_j = scale_j * size[j];
        const double m_i = mass[i];
        double me = m_i;
        if constexpr (P == Partner::grain) me = m_i * mass[j] / (m_i + mass[j]);
        if constexpr (P == Partner::moving_plate)
          if (partner_mass > 0) me = m_i * partner_mass / (m_i + partner_mass);
        b.sig[c] = r_i + r_j, b.meff[c] = me, b.ri[c] = r_i, b.rj[c] = r_j;
      }
      if constexpr (frictional) {
        Vec3 w_sum = r_i * angular_velocity[i];
        if constexpr (P == Partner::grain) w_sum += r_j * angular_velocity[j];
        b.wx[c] = w_sum.x, b.wy[c] = w_sum.y, b.wz[c] = w_sum.z;
      }
    }
    if constexpr (frictional)
      compute_contacts<Observe, Law, Sized>(law, sigma, m_eff, slip_dt, b, m, spring_x + c0, spring_y + c0,
                                            spring_z + c0);
    else
      compute_contacts<Observe, Law, Sized>(law, sigma, m_eff, slip_dt, b, m, nullptr, nullptr, nullptr);
    for (std::size_t c = 0; c < m; ++c) {
      const std::size_t p = touch[c0 + c];
      const std::uint32_t i = pairs[p].i, j = pairs[p].j;
      if (i != current) {
        force[current] += force_i;
        if constexpr (frictional) torque[current] += torque_i;
        force_i = torque_i = Vec3{};
        current = i;
      }
      const Vec3 f{b.fx[c], b.fy[c], b.fz[c]};
      if constexpr (frictional) {
        const Vec3 n_x_ft{b.tx[c], b.ty[c], b.tz[c]};
        double r_i = radius_i, r_j = radius_j;
        if constexpr (Sized) r_i = b.ri[c], r_j = b.rj[c];
        torque_i -= r_i * n_x_ft;
        if constexpr (P == Partner::grain) {
          if (j < halo_begin)
            torque[j] -= r_j * n_x_ft;
          else
            halo->push_back({j, -f, -(r_j * n_x_ft)});
        }
      } else if constexpr (P == Partner::grain) {
        if (j >= halo_begin) halo->push_back({j, -f, Vec3{}});
      }

      force_i += f;
      if constexpr (P == Partner::grain) {
        if (j < halo_begin) force[j] -= f;
      } else {
        on_partner -= f;
      }

      if constexpr (Observe) {
        const double delta = b.delta[c];
        ++obs->contacts;
        obs->elastic_energy += 0.5 * normal.k_n * delta * delta;
        if constexpr (frictional)
          obs->elastic_energy +=
              0.5 * law.tangential.k_t * norm2(Vec3{spring_x[c0 + c], spring_y[c0 + c], spring_z[c0 + c]});
        const double ra[3] = {b.rx[c], b.ry[c], b.rz[c]}, fa[3] = {f.x, f.y, f.z};
        for (int a = 0; a < 3; ++a)
          for (int d = 0; d < 3; ++d) obs->virial[3 * a + d] += ra[a] * fa[d];
        if (obs->records) {
          ContactRecord rec;
          rec.pair = {static_cast<std::int64_t>(i), static_cast<std::int64_t>(j)};
          const Vec3 fnv = b.fn[c] * Vec3{b.nx[c], b.ny[c], b.nz[c]};
          rec.normal_force = {fnv.x, fnv.y, fnv.z};
          if constexpr (frictional) rec.tangential_force = {b.ftx[c], b.fty[c], b.ftz[c]};
          obs->records->push_back(rec);
        }
      }
    }
  }
  if (n_touch > 0) {
    force[current] += force_i;
    if constexpr (frictional) torque[current] += torque_i;
  }

  partner_force += on_partner;
}

}  // namespace jammap
