#include "report_json.h"

namespace jammap {

nlohmann::json preparation_summary_json(const PreparationSummary& s) {
  if (!s.prepared) return {{"grains", s.grains}, {"prepared", false}};
  return {
      {"prepared", true},
      {"grains", s.grains},
      {"phi", s.phi},
      {"phi_bulk", s.phi_bulk},
      {"gap_definition", s.gap_definition},
      {"initial_diameter", s.initial_diameter},
      {"grow_time", s.grow_time},
      {"relax_time", s.relax_time},
      {"relaxed", s.relaxed},
      {"relax_top_plate", "free in x and y (zero shear stress)"},
      {"top_plate_offset", {s.top_plate_offset[0], s.top_plate_offset[1]}},
      {"kinetic_energy_per_grain", s.kinetic_energy_per_grain},
      {"max_overlap_estimate", s.max_overlap_estimate},
      {"mean_contact_number", s.mean_contact_number},
      {"bottom_plate_spheres", s.bottom_plate_spheres},
      {"top_plate_spheres", s.top_plate_spheres},
      {"top_mass", s.top_mass},
      {"neighbour_builds", s.neighbour_builds},
      {"threads", s.threads},
  };
}

nlohmann::json stage_profile_json(const StageProfile& profile) {
  nlohmann::json j;
  for (std::size_t k = 0; k < stage_names.size(); ++k) j[stage_names[k]] = profile.seconds(static_cast<Stage>(k));
  return j;
}

}  // namespace jammap
