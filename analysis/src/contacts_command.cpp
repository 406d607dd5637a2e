// jamana contacts RUN.h5 [--snapshot K] [--rattler-min-contacts N] [--strong-fraction F]
#include <cmath>
#include <sstream>

#include "command_line.h"
#include "commands.h"
#include "contacts.h"
#include "force_balance.h"
#include "parameters_json.h"

namespace jammap::analysis {

int contacts_command(const std::vector<std::string>& args) {
  const ContactSettings d;
  const CommandLine cli(args, {{"snapshot", -1},
                               {"rattler-min-contacts", d.rattler_min_contacts},
                               {"strong-fraction", d.strong_fraction},
                               {"histogram-bins", d.histogram_bins},
                               {"histogram-max", d.histogram_max}});
  if (cli.positional().size() != 1) {
    throw UsageError("contacts: expected one run file, got " + std::to_string(cli.positional().size()));
  }
  const double snapshot = cli.number("snapshot");
  ContactSettings settings;
  settings.rattler_min_contacts = static_cast<int>(cli.number("rattler-min-contacts"));
  settings.strong_fraction = cli.number("strong-fraction");
  settings.histogram_bins = static_cast<int>(cli.number("histogram-bins"));
  settings.histogram_max = cli.number("histogram-max");
  if (snapshot != std::floor(snapshot) || settings.strong_fraction <= 0 || settings.strong_fraction > 1 ||
      settings.histogram_bins < 1 || settings.histogram_max <= 0 || settings.rattler_min_contacts < 0) {
    throw UsageError("contacts: --snapshot must be an integer, --strong-fraction in (0, 1], histogram settings > 0");
  }
  const std::string& path = cli.positional()[0];
  const RunFileReader in(path);
  const RunParameters p = in.parameters();
  const ContactNetwork net = in.contact_network(static_cast<long>(snapshot));
  const ContactAnalysis a = analyse_contacts(net.state, net.contacts, p.mu, settings);
  nlohmann::json out = a.to_json();
  out["file"] = path;
  out["snapshot"] = net.snapshot;
  out["snapshots"] = net.snapshots;
  out["time"] = net.state.time;
  out["parameters"] = parameters_json(p);
  out["force_balance"] = force_balance(net.state.position.size(), net.contacts).to_json();
  out["settings"] = {{"rattler_min_contacts", a.rattler_min_contacts},
                     {"strong_fraction", settings.strong_fraction},
                     {"histogram_bins", settings.histogram_bins},
                     {"histogram_max", settings.histogram_max}};
  std::ostringstream human;
  human << path << " snapshot " << net.snapshot << " (t = " << net.state.time << "): Z = " << a.z_all << ", without "
        << a.rattlers << " rattlers Z = " << a.z_without_rattlers << "; <|F_n|> = " << a.mean_force
        << "; fabric anisotropy all " << a.fabric_all.anisotropy << ", strongest " << settings.strong_fraction * 100
        << " % " << a.fabric_strong.anisotropy << "; strong network "
        << (a.strong_percolates ? "spans" : "does not span") << " the plates\n";
  emit(cli, out, human.str());
  return 0;
}

}  // namespace jammap::analysis
