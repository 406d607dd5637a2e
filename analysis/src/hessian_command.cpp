// jamana hessian RUN.h5 [--snapshot K] [--modes N] [--coulomb keep|drop|both] [--solver lanczos|dense]
//                       [--zero-tolerance T] [--coulomb-tolerance T] [--rattler-min-contacts N]
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>

#include "command_line.h"
#include "commands.h"
#include "input_error.h"
#include "hessian.h"
#include "parameters_json.h"

namespace jammap::analysis {

int hessian_command(const std::vector<std::string>& args) {
  const HessianSettings hd;
  const SpectrumSettings sd;
  const CommandLine cli(args,
                        {{"snapshot", -1},
                         {"modes", sd.modes},
                         {"zero-tolerance", sd.zero_tolerance},
                         {"coulomb-tolerance", hd.coulomb_tolerance},
                         {"rattler-min-contacts", hd.rattler_min_contacts}},
                        {{"coulomb", "both"}, {"solver", "lanczos"}});
  if (cli.positional().size() != 1) {
    throw UsageError("hessian: expected one run file, got " + std::to_string(cli.positional().size()));
  }
  const double snapshot = cli.number("snapshot"), modes = cli.number("modes");
  if (snapshot != std::floor(snapshot)) throw UsageError("hessian: --snapshot must be an integer");
  if (modes != std::floor(modes) || modes < 1) throw UsageError("hessian: --modes must be an integer >= 1");
  HessianSettings settings;
  settings.coulomb_tolerance = cli.number("coulomb-tolerance");
  settings.rattler_min_contacts = static_cast<int>(cli.number("rattler-min-contacts"));
  if (settings.coulomb_tolerance < 0 || settings.coulomb_tolerance >= 1) {
    throw UsageError("hessian: --coulomb-tolerance must be in [0, 1)");
  }
  if (settings.rattler_min_contacts < 0) throw UsageError("hessian: --rattler-min-contacts must be >= 0");
  SpectrumSettings spectrum;
  spectrum.modes = static_cast<int>(modes);
  spectrum.zero_tolerance = cli.number("zero-tolerance");
  if (!(spectrum.zero_tolerance > 0 && spectrum.zero_tolerance < 1)) {
    throw UsageError("hessian: --zero-tolerance must be in (0, 1)");
  }
  const std::string& solver = cli.text("solver");
  if (solver != "lanczos" && solver != "dense") throw UsageError("hessian: --solver must be lanczos or dense");
  spectrum.dense = solver == "dense";
  const std::string& coulomb = cli.text("coulomb");
  if (coulomb != "keep" && coulomb != "drop" && coulomb != "both") {
    throw UsageError("hessian: --coulomb must be keep, drop or both, got \"" + coulomb + "\"");
  }

  const std::string& path = cli.positional()[0];
  const RunFileReader in(path);
  const RunParameters p = in.parameters();
  const Scene scene = in.scene();
  StiffnessLaw law;
  law.k_n = scene.contact.k_n;
  law.mu = scene.contact.mu;
  law.k_t = law.mu > 0 ? scene.contact.kt_over_kn * scene.contact.k_n : 0.0;  // μ = 0: no springs at all
  law.cap_on_total = scene.contact.cap == CoulombCap::total;
  const ContactNetwork net = in.contact_network(static_cast<long>(snapshot));
  if (!net.state.fixed_grains.empty())
    throw InputError(path + ": has fixed grains (/particles/fixed_grains), which hessian does not handle yet");
  law.grain_radius = 0.5 * net.state.grain_diameter;

  const auto start = std::chrono::steady_clock::now();
  const StiffnessNetwork sn = stiffness_network(net.state, net.contacts, law, settings);
  if (sn.dof == 0)
    throw InputError(path + ": snapshot " + std::to_string(net.snapshot) + ": no grain is held (all rattlers)");
  nlohmann::json treatments = nlohmann::json::array();
  std::ostringstream human;
  human << path << " snapshot " << net.snapshot << " (t = " << net.state.time << "): " << sn.dof << " dof, "
        << sn.contacts.size() << " contacts (" << sn.at_coulomb_limit << " at the Coulomb limit), " << sn.rattlers
        << " rattlers removed\n";
  std::optional<nlohmann::json> previous;  // without contacts at the limit, keep = drop
  for (const CoulombTreatment t : {CoulombTreatment::keep, CoulombTreatment::drop}) {
    const char* name = t == CoulombTreatment::keep ? "keep" : "drop";
    if (coulomb != "both" && coulomb != name) continue;
    const Eigen::SparseMatrix<double> k = stiffness_matrix(sn, law, t);
    Spectrum s;
    if (previous && sn.at_coulomb_limit == 0) {
      treatments.push_back(*previous);
      treatments.back()["coulomb"] = name;
      human << "  coulomb " << name << ": the same matrix (no contact at the limit)\n";
      continue;
    }
    try {
      s = lowest_modes(k, spectrum);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(path + ": " + name + ": " + e.what());
    }
    nlohmann::json j = s.to_json();
    j["coulomb"] = name;
    j["nonzeros"] = k.nonZeros();
    previous = j;
    treatments.push_back(j);
    human << "  coulomb " << name << ": " << s.negative << " negative, " << s.zero << " zero, " << s.positive
          << " positive (|lambda| <= " << s.tolerance << " is zero); lowest " << (s.lowest.empty() ? 0 : s.lowest[0])
          << "\n";
  }
  // The size of what the energy leaves out: the engine's frame-rotation terms.
  const double omitted = tangential_frame_rotation(sn).norm();
  const double kept_norm = stiffness_matrix(sn, law, CoulombTreatment::keep).norm();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  nlohmann::json out;
  out["file"] = path;
  out["snapshot"] = net.snapshot;
  out["snapshots"] = net.snapshots;
  out["time"] = net.state.time;
  out["parameters"] = parameters_json(p);
  out["law"] = {{"k_n", law.k_n}, {"k_t", law.k_t}, {"mu", law.mu}, {"cap", law.cap_on_total ? "total" : "elastic"}};
  out["grains"] = sn.grains;
  out["rattlers"] = sn.rattlers;
  out["rattler_removal_rounds"] = sn.removal_rounds;
  out["dof"] = sn.dof;
  out["top_plate_dof"] = sn.plate_dof >= 0;
  out["contacts_listed"] = net.contacts.size();
  out["contacts_used"] = sn.contacts.size();
  out["contacts_at_coulomb_limit"] = sn.at_coulomb_limit;
  // How close the others are: a relaxed state keeps contacts that slid just inside the cone.
  double max_ratio = 0;
  std::array<std::size_t, 3> near{};
  const std::array<double, 3> levels{0.9, 0.99, 0.999};
  for (const StiffnessContact& c : sn.contacts) {
    max_ratio = std::max(max_ratio, c.coulomb_ratio);
    for (std::size_t l = 0; l < levels.size(); ++l) near[l] += c.coulomb_ratio >= levels[l];
  }
  out["coulomb_ratio"] = {{"max", max_ratio}, {"at_least", levels}, {"contacts", near}};
  out["frame_rotation_norm_ratio"] = kept_norm > 0 ? omitted / kept_norm : 0.0;
  out["treatments"] = treatments;
  out["settings"] = {{"modes", spectrum.modes},
                     {"zero_tolerance", spectrum.zero_tolerance},
                     {"shift", spectrum.shift},
                     {"solver", solver},
                     {"coulomb", coulomb},
                     {"coulomb_tolerance", settings.coulomb_tolerance},
                     {"rattler_min_contacts", sn.rattler_min_contacts}};
  human << "  (" << seconds << " s for the matrices and spectra)\n";
  emit(cli, out, human.str());
  return 0;
}

}  // namespace jammap::analysis
