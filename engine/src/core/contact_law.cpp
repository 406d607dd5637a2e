#include "contact_law.h"

namespace jammap {

namespace {

template <CoulombCap Cap, SpringRotation Rotation>
AnyContactLaw frictional(const ContactSpec& c) {
  ContactLaw<CoulombSpring<Cap, Rotation>> law;
  law.normal = {c.k_n, c.gamma_n};
  law.tangential.k_t = c.kt_over_kn * c.k_n;
  law.tangential.gamma_t = c.gamma_t;
  law.tangential.mu = c.mu;
  return law;
}

}  // namespace

AnyContactLaw make_contact_law(const ContactSpec& c) {
  if (c.mu == 0) return FrictionlessLaw{{c.k_n, c.gamma_n}, {}};
  const bool rescale = c.rotation == SpringRotation::project_rescale;
  if (c.cap == CoulombCap::total)
    return rescale ? frictional<CoulombCap::total, SpringRotation::project_rescale>(c)
                   : frictional<CoulombCap::total, SpringRotation::project>(c);
  return rescale ? frictional<CoulombCap::elastic, SpringRotation::project_rescale>(c)
                 : frictional<CoulombCap::elastic, SpringRotation::project>(c);
}

}  // namespace jammap
