// jamana collision RUN.h5 [-o FILE] [--human]: restitution and energy of the binary
// collisions of a collision scene (collision.h), beside the analytic restitution.
#include <cmath>
#include <sstream>

#include "collision.h"
#include "command_line.h"
#include "commands.h"
#include "contact_numbers.h"
#include "input_error.h"
#include "run_file_reader.h"

namespace jammap::analysis {

int collision_command(const std::vector<std::string>& args) {
  const CommandLine cli(args, {});
  if (cli.positional().size() != 1) {
    throw UsageError("collision: expected one run file, got " + std::to_string(cli.positional().size()));
  }
  const std::string& path = cli.positional()[0];
  const RunFileReader in(path);
  const Scene scene = in.scene();
  const RunHistory history = in.history();
  if (history.snapshots.size() < 2) throw InputError(path + ": expected a first and a last snapshot");
  const StateRecord& before = history.snapshots.front();
  const StateRecord& after = history.snapshots.back();
  // Equal grains only: the pairs' energies and the analytic numbers below take m = 1.
  if (!after.diameter.empty())
    throw InputError(path + ": has grains of different sizes (/particles/grains/diameter), which collision does not "
                            "handle yet (equal grains, m = 1)");
  const double inertia = 0.1 * after.grain_diameter * after.grain_diameter;  // m = 1: solid spheres
  CollisionResult r;
  try {
    r = analyse_collisions(before, after, history.contacts.back().size(), inertia);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
  const double k_n = scene.contact.k_n, gamma_n = scene.contact.gamma_n;
  const double t_c = collision_time(k_n, gamma_n);
  const double dt = effective_time_step(scene.integration.dt, scene.integration.dt_over_tc, k_n, gamma_n);
  const double e_exact = restitution_coefficient(k_n, gamma_n);
  nlohmann::json out = r.to_json();
  out["file"] = path;
  out["k_n"] = k_n;
  out["gamma_n"] = gamma_n;
  out["mu"] = scene.contact.mu;
  out["dt"] = dt;
  out["dt_over_tc"] = dt / t_c;
  out["restitution_exact"] = e_exact;
  out["restitution_bias"] = r.restitution_mean - e_exact;
  out["restitution_max_error"] = std::max(std::abs(r.restitution_max - e_exact), std::abs(r.restitution_min - e_exact));
  // Undamped scenes conserve energy exactly in the continuum: their error is the step's.
  out["energy_max_error"] = std::max(std::abs(r.energy_ratio_max - 1), std::abs(r.energy_ratio_min - 1));
  std::ostringstream human;
  human << path << ": " << r.pairs << " pairs, dt = t_c/" << t_c / dt << ": e = " << r.restitution_mean << " ["
        << r.restitution_min << ", " << r.restitution_max << "] vs exact " << e_exact << "; energy ratio "
        << r.energy_ratio_mean << "\n";
  emit(cli, out, human.str());
  return 0;
}

}  // namespace jammap::analysis
