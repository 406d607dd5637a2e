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

struct NormalSpringDashpot {
  double k_n = 2e5;
  double gamma_n = 50;  // per unit reduced mass
  // Normal force magnitude along n (positive = repulsive) for overlap delta and
  // normal relative velocity vn = (v_i - v_j) . n (negative when approaching).
  double magnitude(double delta, double vn, double m_eff) const { return k_n * delta - gamma_n * m_eff * vn; }
};

struct NoTangential {
  static constexpr bool frictional = false;
};

template <CoulombCap Cap, SpringRotation Rotation>
struct CoulombSpring {
  static constexpr bool frictional = true;
  static constexpr CoulombCap cap = Cap;
  static constexpr SpringRotation rotation = Rotation;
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
  // capped force (the elastic part of the slip is kept, the rest is lost).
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
    ft *= capped ? scale : 1.0;
    const Vec3 reset = (-1.0 / k_t) * (ft + damping * vt);
    const bool keep = !(capped & (k_t > 0));
    u = {keep ? u.x : reset.x, keep ? u.y : reset.y, keep ? u.z : reset.z};
    return ft;
  }
};

template <class Tangential>
struct ContactLaw {
  NormalSpringDashpot normal;
  [[no_unique_address]] Tangential tangential;
  static constexpr bool frictional = Tangential::frictional;
};

using FrictionlessLaw = ContactLaw<NoTangential>;
using AnyContactLaw =
    std::variant<FrictionlessLaw, ContactLaw<CoulombSpring<CoulombCap::total, SpringRotation::project>>,
                 ContactLaw<CoulombSpring<CoulombCap::total, SpringRotation::project_rescale>>,
                 ContactLaw<CoulombSpring<CoulombCap::elastic, SpringRotation::project>>,
                 ContactLaw<CoulombSpring<CoulombCap::elastic, SpringRotation::project_rescale>>>;

// mu = 0 selects the frictionless law: with a zero cap the tangential force vanishes
// identically, so dropping the springs changes nothing but the cost.
AnyContactLaw make_contact_law(const ContactSpec& spec);

}  // namespace jammap
