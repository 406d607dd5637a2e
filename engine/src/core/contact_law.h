// The contact law as value types: a normal spring-dashpot plus a tangential part.
//
// The tangential part is either absent (frictionless: no springs, no torques, no
// rotational integration) or a Coulomb-capped spring with history whose cap and
// frame-rotation rules are compile-time choices. A run picks one combination once,
// from a closed list (AnyContactLaw), and the pair loop is instantiated for it: no
// per-pair branching on scene options (style.md, "disabled means absent").
#pragma once

#include <variant>

#include "scene.h"
#include "vec3.h"

namespace jammap {

// The normal spring-dashpot. `LimitDamping` is LAMMPS' `limit_damping`: the dashpot
// may not make the normal force attractive, F_n = max(0, k_n delta - gamma_n m_eff vn).
// A compile-time choice, so that scenes without it carry no clamp.
template <bool LimitDamping>
struct SpringDashpot {
  static constexpr bool limit_damping = LimitDamping;
  double k_n = 2e5;
  double gamma_n = 50;  // per unit reduced mass
  // Normal force magnitude along n (positive = repulsive) for overlap delta and
  // normal relative velocity vn = (v_i - v_j) . n (negative when approaching).
  double magnitude(double delta, double vn, double m_eff) const {
    const double f = k_n * delta - gamma_n * m_eff * vn;
    if constexpr (LimitDamping) return f < 0 ? 0.0 : f;  // a NaN stays NaN
    return f;
  }
};
using NormalSpringDashpot = SpringDashpot<false>;
using LimitedSpringDashpot = SpringDashpot<true>;

struct NoTangential {
  static constexpr bool frictional = false;
};

template <CoulombCap Cap, SpringRotation Rotation, FirstContact First = FirstContact::cap>
struct CoulombSpring {
  static constexpr bool frictional = true;
  static constexpr CoulombCap cap = Cap;
  static constexpr SpringRotation rotation = Rotation;
  static constexpr FirstContact first_contact = First;
  double k_t = 2e5 * 2.0 / 7.0;
  double gamma_t = 0;
  double mu = 0.8;

  // Carry the spring into the current tangent plane (normal n), then add the
  // tangential displacement of the contact point over this step.
  Vec3 advance_spring(Vec3 u, const Vec3& n, const Vec3& slip) const {
    const double old_len2 = norm2(u);
    u -= dot(u, n) * n;
    if constexpr (Rotation == SpringRotation::project_rescale) {
      const double new_len2 = norm2(u);
      if (new_len2 > 0) u *= std::sqrt(old_len2 / new_len2);
    }
    return u + slip;
  }

  // Tangential force on i from spring u and tangential velocity vt (dashpot), capped at
  // the Coulomb limit; when capped the spring is reset to the length that produces the
  // capped force (the elastic part of the slip is kept, the rest is lost). With
  // FirstContact::zero, a capped contact whose spring is still zero (a contact met at
  // the initial force evaluation, where no slip has been added) gets no tangential
  // force and keeps its zero spring, as LAMMPS' gran/hooke/history does.
  // Written with selects instead of branches, so that the pair loop vectorises: both
  // outcomes are computed and one is kept (ft * 1.0 is ft exactly, so the uncapped
  // result is bitwise the branchy one's).
  Vec3 force(Vec3& u, const Vec3& vt, double m_eff, double fn_total, double fn_elastic) const {
    const double damping = gamma_t * m_eff;
    Vec3 ft = -k_t * u - damping * vt;
    const double limit = mu * (Cap == CoulombCap::total ? std::abs(fn_total) : std::abs(fn_elastic));
    const double ft2 = norm2(ft);
    const bool capped = ft2 > limit * limit;
    const double scale = limit / std::sqrt(ft2);  // computed either way: no branch
    if constexpr (First == FirstContact::zero) {
      const bool fresh = (u.x == 0) & (u.y == 0) & (u.z == 0);
      ft *= capped ? (fresh ? 0.0 : scale) : 1.0;
      const Vec3 reset = (-1.0 / k_t) * (ft + damping * vt);
      const bool keep = !(capped & !fresh & (k_t > 0));
      u = {keep ? u.x : reset.x, keep ? u.y : reset.y, keep ? u.z : reset.z};
      return ft;
    }
    ft *= capped ? scale : 1.0;
    const Vec3 reset = (-1.0 / k_t) * (ft + damping * vt);
    const bool keep = !(capped & (k_t > 0));
    u = {keep ? u.x : reset.x, keep ? u.y : reset.y, keep ? u.z : reset.z};
    return ft;
  }
};

template <class Tangential, class Normal = NormalSpringDashpot>
struct ContactLaw {
  Normal normal;
  [[no_unique_address]] Tangential tangential;
  static constexpr bool frictional = Tangential::frictional;
};

using FrictionlessLaw = ContactLaw<NoTangential>;
// LAMMPS' law (cap total, rotation project) with its options: limit_damping, the
// first-contact rule. The options exist only on that law and on the frictionless one
// (scene_json refuses them elsewhere), so that the list stays short.
template <FirstContact First, class Normal>
using LammpsLaw = ContactLaw<CoulombSpring<CoulombCap::total, SpringRotation::project, First>, Normal>;
using AnyContactLaw =
    std::variant<FrictionlessLaw, LammpsLaw<FirstContact::cap, NormalSpringDashpot>,
                 ContactLaw<CoulombSpring<CoulombCap::total, SpringRotation::project_rescale>>,
                 ContactLaw<CoulombSpring<CoulombCap::elastic, SpringRotation::project>>,
                 ContactLaw<CoulombSpring<CoulombCap::elastic, SpringRotation::project_rescale>>,
                 ContactLaw<NoTangential, LimitedSpringDashpot>, LammpsLaw<FirstContact::cap, LimitedSpringDashpot>,
                 LammpsLaw<FirstContact::zero, NormalSpringDashpot>, LammpsLaw<FirstContact::zero, LimitedSpringDashpot>>;

// mu = 0 selects the frictionless law: with a zero cap the tangential force vanishes
// identically, so dropping the springs changes nothing but the cost.
AnyContactLaw make_contact_law(const ContactSpec& spec);

}  // namespace jammap
