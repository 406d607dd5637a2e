// The pair loop, written once with the contact law and the kind of partner as
// template parameters (the HOOMD "evaluator" pattern): a frictionless law never
// touches springs or angular velocities, a fixed plate never loads a velocity, and
// observables (contact count, energy, virial, contact records) are computed only
// on the steps that asked for them.
#pragma once

#include <array>
#include <cmath>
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
};

struct PairGeometry {
  double contact_distance = 1;  // (d_i + d_j) / 2
  double m_eff = 0.5;
  double radius_i = 0.5, radius_j = 0.5;  // lever arms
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

// Adds the forces of pairs [begin, end) of `list`. Threads call it on disjoint ranges
// of pairs whose i they own (grains below `halo_begin`); a partner grain j >= halo_begin
// belongs to another thread, and its reaction goes to `halo` instead, in pair order.
template <Partner P, bool Observe, class Law>
void add_pair_forces(const Law& law, PairList& list, std::size_t begin, std::size_t end,
                     const Vec3* __restrict position, const Kinematics& k, const PairGeometry& g, double slip_dt,
                     Vec3* __restrict force, Vec3* __restrict torque, Vec3& partner_force, Observation* obs,
                     std::uint32_t halo_begin, std::vector<HaloForce>* halo, std::vector<std::uint32_t>& touching) {
  constexpr bool frictional = Law::frictional;
  // Everything loop-invariant in locals: the stores to force[j] could otherwise alias
  // the law and the geometry, and the compiler would reload them every pair.
  const NormalSpringDashpot normal = law.normal;
  const double sigma = g.contact_distance, sigma2 = sigma * sigma;
  const double m_eff = g.m_eff, radius_i = g.radius_i, radius_j = g.radius_j;
  const Vec3* __restrict velocity = k.velocity;
  const Vec3* __restrict angular_velocity = k.angular_velocity;
  const Vec3 plate_velocity = k.plate_velocity;
  const Pair* __restrict pairs = list.pairs.data();
  Vec3* __restrict springs = frictional ? list.spring.data() : nullptr;
  // Pass 1, without branches: which pairs overlap (most listed pairs are within the
  // skin but not touching, in no predictable pattern), and which springs die with their
  // overlap. A NaN distance counts as touching, so that it propagates.
  const std::size_t n = end - begin;
  if (touching.size() < n) touching.resize(n);
  std::uint32_t* __restrict touch = touching.data();
  std::size_t n_touch = 0, n_dead = 0;
  for (std::size_t p = begin; p < end; ++p) {
    const Pair pair = pairs[p];
    Vec3 r = position[pair.i] - position[pair.j];
    r.x += pair.shift_x;
    r.y += pair.shift_y;
    const bool touches = !(norm2(r) >= sigma2);
    touch[n_touch] = static_cast<std::uint32_t>(p);
    n_touch += touches;
    if constexpr (frictional) {
      const Vec3& u = springs[p];
      const bool dead = (!touches) & ((u.x != 0) | (u.y != 0) | (u.z != 0));
      touch[n - 1 - n_dead] = static_cast<std::uint32_t>(p);  // from the top: touching and dead exclude
      n_dead += dead;
    }
  }
  // The history of a contact dies with the overlap.
  if constexpr (frictional)
    for (std::size_t d = 0; d < n_dead; ++d) springs[touch[n - 1 - d]] = Vec3{};

  // Pass 2, the touching pairs. They come sorted by i: what belongs to i is loaded once
  // and its force and torque are summed in registers, stored once per i.
  std::uint32_t current = n_touch > 0 ? pairs[touch[0]].i : 0;
  Vec3 force_i, torque_i, on_partner;
  Vec3 x_i = n_touch > 0 ? position[current] : Vec3{};
  Vec3 v_i = n_touch > 0 ? velocity[current] : Vec3{};
  Vec3 w_i = (frictional && n_touch > 0) ? angular_velocity[current] : Vec3{};
  for (std::size_t c = 0; c < n_touch; ++c) {
    const std::size_t p = touch[c];
    const Pair pair = pairs[p];
    const std::uint32_t i = pair.i, j = pair.j;
    if (i != current) {
      force[current] += force_i;
      if constexpr (frictional) torque[current] += torque_i;
      force_i = torque_i = Vec3{};
      current = i;
      x_i = position[i];
      v_i = velocity[i];
      if constexpr (frictional) w_i = angular_velocity[i];
    }
    Vec3 r = x_i - position[j];
    r.x += pair.shift_x;
    r.y += pair.shift_y;
    const double r2 = norm2(r);
    const double dist = std::sqrt(r2);
    const Vec3 nrm = (1.0 / dist) * r;
    const double delta = sigma - dist;

    Vec3 v_rel = v_i;
    if constexpr (P == Partner::grain) v_rel -= velocity[j];
    if constexpr (P == Partner::moving_plate) v_rel -= plate_velocity;
    const double fn = normal.magnitude(delta, dot(v_rel, nrm), m_eff);
    Vec3 f = fn * nrm;

    [[maybe_unused]] Vec3 ft;
    if constexpr (frictional) {
      const auto& tan = law.tangential;
      // Contact-point velocity: (v_i - v_j) - (R_i w_i + R_j w_j) x n.
      Vec3 w_sum = radius_i * w_i;
      if constexpr (P == Partner::grain) w_sum += radius_j * angular_velocity[j];
      const Vec3 vc = v_rel - cross(w_sum, nrm);
      const Vec3 vt = vc - dot(vc, nrm) * nrm;
      Vec3 u = tan.advance_spring(springs[p], nrm, slip_dt * vt);
      ft = tan.force(u, vt, m_eff, fn, normal.k_n * delta);
      springs[p] = u;
      f += ft;
      const Vec3 n_x_ft = cross(nrm, ft);
      torque_i -= radius_i * n_x_ft;
      if constexpr (P == Partner::grain) {
        if (j < halo_begin)
          torque[j] -= radius_j * n_x_ft;
        else
          halo->push_back({j, -f, -(radius_j * n_x_ft)});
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
      ++obs->contacts;
      obs->elastic_energy += 0.5 * normal.k_n * delta * delta;
      if constexpr (frictional) obs->elastic_energy += 0.5 * law.tangential.k_t * norm2(springs[p]);
      const double ra[3] = {r.x, r.y, r.z}, fa[3] = {f.x, f.y, f.z};
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) obs->virial[3 * a + b] += ra[a] * fa[b];
      if (obs->records) {
        ContactRecord rec;
        rec.pair = {static_cast<std::int64_t>(i), static_cast<std::int64_t>(j)};
        const Vec3 fnv = fn * nrm;
        rec.normal_force = {fnv.x, fnv.y, fnv.z};
        if constexpr (frictional) rec.tangential_force = {ft.x, ft.y, ft.z};
        obs->records->push_back(rec);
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
