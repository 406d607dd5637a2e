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

// Adds the forces of pairs [begin, end) of `list`. Threads call it on disjoint ranges,
// each with its own force, torque and partner-force accumulators.
template <Partner P, bool Observe, class Law>
void add_pair_forces(const Law& law, PairList& list, std::size_t begin, std::size_t end, const Vec3* position,
                     const Kinematics& k, const PairGeometry& g, double slip_dt, Vec3* force, Vec3* torque,
                     Vec3& partner_force, Observation* obs) {
  constexpr bool frictional = Law::frictional;
  const double sigma2 = g.contact_distance * g.contact_distance;
  // Pairs come sorted by i: the force and torque on i are summed in registers and
  // stored once per i, instead of a store-to-load chain through memory per pair.
  std::uint32_t current = begin < end ? list.pairs[begin].i : 0;
  Vec3 force_i, torque_i;
  for (std::size_t p = begin; p < end; ++p) {
    const Pair& pair = list.pairs[p];
    const std::uint32_t i = pair.i, j = pair.j;
    if (i != current) {
      force[current] += force_i;
      if constexpr (frictional) torque[current] += torque_i;
      force_i = torque_i = Vec3{};
      current = i;
    }
    Vec3 r = position[i] - position[j];
    r.x += pair.shift_x;
    r.y += pair.shift_y;
    const double r2 = norm2(r);
    if (r2 >= sigma2) {
      // The history of a contact dies with the overlap.
      if constexpr (frictional) {
        Vec3& u = list.spring[p];
        if (u.x != 0 || u.y != 0 || u.z != 0) u = Vec3{};
      }
      continue;
    }
    const double dist = std::sqrt(r2);
    const Vec3 nrm = (1.0 / dist) * r;
    const double delta = g.contact_distance - dist;

    Vec3 v_rel = k.velocity[i];
    if constexpr (P == Partner::grain) v_rel -= k.velocity[j];
    if constexpr (P == Partner::moving_plate) v_rel -= k.plate_velocity;
    const double fn = law.normal.magnitude(delta, dot(v_rel, nrm), g.m_eff);
    Vec3 f = fn * nrm;

    [[maybe_unused]] Vec3 ft;
    if constexpr (frictional) {
      const auto& tan = law.tangential;
      // Contact-point velocity: (v_i - v_j) - (R_i w_i + R_j w_j) x n.
      Vec3 w_sum = g.radius_i * k.angular_velocity[i];
      if constexpr (P == Partner::grain) w_sum += g.radius_j * k.angular_velocity[j];
      const Vec3 vc = v_rel - cross(w_sum, nrm);
      const Vec3 vt = vc - dot(vc, nrm) * nrm;
      Vec3 u = tan.advance_spring(list.spring[p], nrm, slip_dt * vt);
      ft = tan.force(u, vt, g.m_eff, fn, law.normal.k_n * delta);
      list.spring[p] = u;
      f += ft;
      const Vec3 n_x_ft = cross(nrm, ft);
      torque_i -= g.radius_i * n_x_ft;
      if constexpr (P == Partner::grain) torque[j] -= g.radius_j * n_x_ft;
    }

    force_i += f;
    if constexpr (P == Partner::grain)
      force[j] -= f;
    else
      partner_force -= f;

    if constexpr (Observe) {
      ++obs->contacts;
      obs->elastic_energy += 0.5 * law.normal.k_n * delta * delta;
      if constexpr (frictional) obs->elastic_energy += 0.5 * law.tangential.k_t * norm2(list.spring[p]);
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
  if (begin < end) {
    force[current] += force_i;
    if constexpr (frictional) torque[current] += torque_i;
  }
}

}  // namespace jammap
