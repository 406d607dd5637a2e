#include "contact_law.h"

#include <stdexcept>

namespace jammap {

namespace {

template <CoulombCap Cap, SpringRotation Rotation, FirstContact First = FirstContact::cap,
          class Normal = NormalSpringDashpot>
AnyContactLaw frictional(const ContactSpec& c) {
  ContactLaw<CoulombSpring<Cap, Rotation, First>, Normal> law;
  law.normal = {c.k_n, c.gamma_n};
  law.tangential.k_t = c.kt_over_kn * c.k_n;
  law.tangential.gamma_t = c.gamma_t;
  law.tangential.mu = c.mu;
  return law;
}

// LAMMPS' law with its options (scene_json allows them with cap total, rotation project).
template <class Normal>
AnyContactLaw lammps_law(const ContactSpec& c) {
  if (c.first_contact == FirstContact::zero)
    return frictional<CoulombCap::total, SpringRotation::project, FirstContact::zero, Normal>(c);
  return frictional<CoulombCap::total, SpringRotation::project, FirstContact::cap, Normal>(c);
}

}  // namespace

AnyContactLaw make_contact_law(const ContactSpec& c) {
  if (c.mu == 0) {
    if (c.limit_damping) return ContactLaw<NoTangential, LimitedSpringDashpot>{{c.k_n, c.gamma_n}, {}};
    return FrictionlessLaw{{c.k_n, c.gamma_n}, {}};
  }
  const bool lammps_options = c.limit_damping || c.first_contact == FirstContact::zero;
  if (lammps_options) {
    if (c.cap != CoulombCap::total || c.rotation != SpringRotation::project)
      throw std::invalid_argument("contact.limit_damping, contact.first_contact: only with cap \"total\", rotation \"project\"");
    return c.limit_damping ? lammps_law<LimitedSpringDashpot>(c) : lammps_law<NormalSpringDashpot>(c);
  }
  const bool rescale = c.rotation == SpringRotation::project_rescale;
  if (c.cap == CoulombCap::total)
    return rescale ? frictional<CoulombCap::total, SpringRotation::project_rescale>(c)
                   : frictional<CoulombCap::total, SpringRotation::project>(c);
  return rescale ? frictional<CoulombCap::elastic, SpringRotation::project_rescale>(c)
                 : frictional<CoulombCap::elastic, SpringRotation::project>(c);
}

}  // namespace jammap
