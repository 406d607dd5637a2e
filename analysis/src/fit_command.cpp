// jamana fit TABLE.csv --law residual_strain|residual_strain_log|jam_time|jam_time_censored [--bootstrap N] [--seed S]
// jam_time_censored: single runs (columns phi, t_jam, observed_until; t_jam empty when
// the run did not jam; the outcomes CSV of `jamana phase` qualifies), censored likelihood.
// TABLE: a header naming columns phi, value and error, optionally seed. With a
// seed column, rows are single runs: points are per-φ means with errors sqrt(SEM² + mean(error²)/n),
// and the bootstrap resamples seeds within each φ. Without it, the bootstrap is
// parametric (value + error × normal deviate).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "command_line.h"
#include "commands.h"
#include "censored_fit.h"
#include "fit.h"
#include "input_error.h"
#include "run_inputs.h"

namespace jammap::analysis {
namespace {

struct Row {
  double phi = 0, value = 0, error = 0;
  bool has_error = false;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) {
    cell.erase(0, cell.find_first_not_of(" \t\r"));
    cell.erase(cell.find_last_not_of(" \t\r") + 1);
    cells.push_back(cell);
  }
  return cells;
}

// Rows grouped by φ (one group per row without seeds).
std::vector<std::vector<Row>> read_table(const std::string& path, bool& per_seed) {
  std::ifstream in = open_text_input(path, "a CSV table with columns phi,value,error");
  std::string line;
  std::vector<std::string> header;
  while (header.empty() && std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') header = split(line);
  }
  auto column = [&](const std::string& name) -> long {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : it - header.begin();
  };
  const long phi = column("phi"), value = column("value"), error = column("error"), seed = column("seed");
  if (phi < 0 || value < 0 || (error < 0 && seed < 0)) {
    throw InputError(path + ": expected a header with columns phi, value and error (or seed)");
  }
  per_seed = seed >= 0;
  std::map<double, std::vector<Row>> by_phi;
  std::vector<std::vector<Row>> single;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    const auto cells = split(line);
    auto number_at = [&](long k) {
      try {
        std::size_t used = 0;
        const double x = std::stod(cells.at(static_cast<std::size_t>(k)), &used);
        if (used == cells[static_cast<std::size_t>(k)].size() && std::isfinite(x)) return x;
      } catch (const std::exception&) {
      }
      throw InputError(path + ": line " + std::to_string(number) + ": expected a number in column " +
                       header[static_cast<std::size_t>(k)]);
    };
    Row r;
    r.phi = number_at(phi);
    r.value = number_at(value);
    if (error >= 0) r.error = number_at(error), r.has_error = true;
    // A point without a positive error cannot be weighted: the table is bad, not the fit.
    if (r.has_error && !(r.error > 0) && !per_seed)
      throw InputError(path + ": line " + std::to_string(number) + ": expected error > 0, got " + cells[error]);
    if (per_seed)
      by_phi[r.phi].push_back(r);
    else
      single.push_back({r});
  }
  if (per_seed)
    for (auto& [key, rows] : by_phi) single.push_back(rows);
  if (single.empty()) throw InputError(path + ": no data rows (expected at least 4 points)");
  return single;
}

// One point per group: the mean and its standard error over seeds, or the row itself.
std::vector<FitPoint> points_of(const std::vector<std::vector<Row>>& groups, bool per_seed) {
  std::vector<FitPoint> points;
  for (const auto& rows : groups) {
    if (!per_seed) {
      points.push_back({rows[0].phi, rows[0].value, rows[0].error});
      continue;
    }
    double mean = 0;
    for (const Row& r : rows) mean += r.value;
    mean /= static_cast<double>(rows.size());
    double var = 0;
    for (const Row& r : rows) var += (r.value - mean) * (r.value - mean);
    const double n = static_cast<double>(rows.size());
    // The scatter over seeds (SEM) and the runs' own errors (each run's measurement error,
    // e.g. the residual strain's resolution floor) both count: sqrt(SEM² + mean(error²)/n),
    // as jammap.stats.combine in the tables. With the SEM alone, seeds that agree by chance
    // (the zeros above φ_j3, equal to 1e-9) got errors far below what a run can resolve.
    const double sem2 = rows.size() > 1 ? var / (n - 1) / n : 0;
    double own2 = 0;
    for (const Row& r : rows) own2 += r.has_error ? r.error * r.error : 0;
    own2 /= n;
    const double error = std::sqrt(sem2 + own2 / n);
    points.push_back({rows[0].phi, mean, error});
  }
  return points;
}

// Per-run table → censored <t_jam> law (censored_fit.h).
int censored_fit_command(const CommandLine& cli) {
  const std::string& path = cli.positional()[0];
  std::ifstream in = open_text_input(path, "a CSV with columns phi, t_jam, observed_until");
  std::string line;
  std::vector<std::string> header;
  while (header.empty() && std::getline(in, line))
    if (!line.empty() && line[0] != '#') header = split(line);
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw InputError(path + ": no column " + name + " (expected phi, t_jam, observed_until)");
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t phi = column("phi"), t_jam = column("t_jam"), until = column("observed_until");
  std::vector<JamTimeRun> runs;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    auto cells = split(line);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    auto value = [&](std::size_t k) {
      try {
        std::size_t used = 0;
        const double x = std::stod(cells.at(k), &used);
        if (used == cells[k].size() && std::isfinite(x)) return x;
      } catch (const std::exception&) {
      }
      throw InputError(path + ": line " + std::to_string(number) + ": expected a number in column " + header[k]);
    };
    const bool jammed = t_jam < cells.size() && !cells[t_jam].empty();
    const double time = jammed ? value(t_jam) : value(until);
    if (!(time > 0))
      throw InputError(path + ": line " + std::to_string(number) + ": expected " + (jammed ? "t_jam" : "observed_until") +
                       " > 0, got " + cells[jammed ? t_jam : until]);
    runs.push_back({value(phi), time, jammed});
  }
  if (runs.empty()) throw InputError(path + ": no data rows (expected one row per run)");
  const JamTimeFit fit = fit_jam_time_censored(runs);
  nlohmann::json out = fit.to_json();
  out["file"] = path;
  out["law"] = "jam_time_censored";
  std::ostringstream human;
  human << path << ": jam_time_censored fit ";
  if (fit.ok)
    human << "A = " << fit.A << " +- " << fit.se_A << "  phi_j1 = " << fit.phi_j1 << " +- " << fit.se_phi_j1
          << "  nu = " << fit.nu << " +- " << fit.se_nu << "\n";
  else
    human << "FAILED: " << fit.failure << "\n";
  emit(cli, out, human.str());
  return fit.ok ? 0 : 1;
}

}  // namespace

int fit_command(const std::vector<std::string>& args) {
  const CommandLine cli(args, {{"bootstrap", 200}, {"seed", 1}}, {{"law", ""}});
  if (cli.positional().size() != 1) throw UsageError("fit: expected one CSV table");
  if (cli.text("law") == "jam_time_censored") return censored_fit_command(cli);
  const auto law = fit_law_from_name(cli.text("law"));
  if (!law)
    throw UsageError("--law: expected residual_strain, residual_strain_log, jam_time or jam_time_censored, got \"" +
                     cli.text("law") + "\"");
  const auto replicas = static_cast<int>(cli.number("bootstrap"));
  if (replicas < 0) throw UsageError("--bootstrap: expected >= 0");
  const std::string& path = cli.positional()[0];
  bool per_seed = false;
  const auto groups = read_table(path, per_seed);
  const std::vector<FitPoint> points = points_of(groups, per_seed);
  // Tables that cannot be fitted at all are bad input (exit 2, one line); a fit that finds
  // no power law in good data is a negative answer (exit 1, the JSON says why).
  if (points.size() <= 3)
    throw InputError(path + ": " + std::to_string(points.size()) +
                     (per_seed ? " phi values" : " rows") + " (expected at least 4 points for the 3 parameters)");
  for (const FitPoint& pt : points)
    if (!(pt.error > 0)) {
      std::ostringstream phi;
      phi << pt.phi;
      throw InputError(path + ": phi " + phi.str() +
                       " has no error estimate (expected two or more seeds with different values, or an error column > 0)");
    }
  const FitResult best = fit_law(*law, points);

  nlohmann::json out = best.to_json();
  out["file"] = path;
  out["law"] = fit_law_name(*law);
  out["model"] = *law == FitLaw::ResidualStrain ? "eps_r = a (phi_j3 - phi)^b for phi < phi_j3, 0 above"
                 : *law == FitLaw::ResidualStrainLog
                     ? "ln eps_r = ln a + b ln(phi_j3 - phi), fitted to the points more than 2 errors above zero, "
                       "each weighted by (value/error)^2"
                     : "t_jam = A (phi - phi_j1)^(-nu) for phi > phi_j1";
  out["points"] = points.size();
  out["errors_are"] = "standard errors from the inverse of J^T W J with W = 1/error^2 (not rescaled by chi2/dof)";
  // Bootstrap: the spread of refitted parameters, a check on the linearised errors.
  if (best.ok && replicas > 0) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(cli.number("seed")));
    std::normal_distribution<double> gauss(0, 1);
    std::vector<std::vector<double>> samples(best.values.size());
    int failed = 0;
    for (int r = 0; r < replicas; ++r) {
      std::vector<FitPoint> resampled;
      if (per_seed) {
        std::vector<std::vector<Row>> drawn;
        for (const auto& rows : groups) {
          std::uniform_int_distribution<std::size_t> pick(0, rows.size() - 1);
          std::vector<Row> copy;
          for (std::size_t k = 0; k < rows.size(); ++k) copy.push_back(rows[pick(rng)]);
          drawn.push_back(copy);
        }
        resampled = points_of(drawn, true);
      } else {
        resampled = points;
        for (FitPoint& pt : resampled) pt.value += pt.error * gauss(rng);
      }
      const FitResult refit = fit_law(*law, resampled);
      if (!refit.ok) {
        ++failed;
        continue;
      }
      for (std::size_t i = 0; i < refit.values.size(); ++i) samples[i].push_back(refit.values[i]);
    }
    nlohmann::json boot{
        {"replicas", replicas},
        {"failed", failed},
        {"kind", per_seed ? "resampling seeds within each phi" : "parametric (value + error * N(0,1))"}};
    for (std::size_t i = 0; i < samples.size(); ++i) {
      auto& s = samples[i];
      if (s.size() < 2) continue;
      std::sort(s.begin(), s.end());
      double mean = 0;
      for (const double v : s) mean += v;
      mean /= static_cast<double>(s.size());
      double var = 0;
      for (const double v : s) var += (v - mean) * (v - mean);
      auto quantile = [&](double q) { return s[static_cast<std::size_t>(q * static_cast<double>(s.size() - 1))]; };
      boot[best.names[i]] = {{"std", std::sqrt(var / static_cast<double>(s.size() - 1))},
                             {"p16", quantile(0.16)},
                             {"p84", quantile(0.84)}};
    }
    out["bootstrap"] = boot;
  }
  std::ostringstream human;
  human << path << ": " << fit_law_name(*law) << " fit ";
  if (best.ok) {
    for (std::size_t i = 0; i < best.names.size(); ++i) {
      human << best.names[i] << " = " << best.values[i] << " +- " << best.errors[i] << "  ";
    }
    human << "chi2/dof = " << (best.dof > 0 ? best.chi2 / best.dof : 0.0) << "\n";
  } else {
    human << "FAILED: " << best.failure << "\n";
  }
  emit(cli, out, human.str());
  return best.ok ? 0 : 1;
}

}  // namespace jammap::analysis
