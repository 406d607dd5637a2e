// The contact network of one snapshot: coordination with and without rattlers,
// the normal-force distribution, fabric tensors of all and of the strongest
// contacts, and whether the strong network spans the gap (docs/physics.md §6.1).
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <vector>

#include "state_record.h"

namespace jammap::analysis {

struct ContactSettings {
  // A grain with fewer load-bearing contacts is a rattler. With friction two
  // contacts can hold a sphere (forces along the chord, inside both cones);
  // without friction it needs d + 1 = 4. 0 means: choose by μ.
  int rattler_min_contacts = 0;
  double strong_fraction = 0.10;  // the strongest share of contacts by |F_n| (the paper's 10 %)
  int histogram_bins = 20;        // force histogram over f/<f> in [0, histogram_max)
  double histogram_max = 5.0;
};

struct Fabric {
  std::array<double, 9> tensor{};       // <n n>, row-major; trace 1
  std::array<double, 3> eigenvalues{};  // descending
  std::array<double, 3> principal{};    // eigenvector of the largest eigenvalue
  double anisotropy = 0;                // largest minus smallest eigenvalue: 0 isotropic, 1 all aligned
  std::size_t contacts = 0;
};

struct ContactAnalysis {
  std::size_t grains = 0, contacts = 0;
  int rattler_min_contacts = 0;
  double z_all = 0;  // contacts per grain, grain-grain counted twice, plates once
  double z_without_rattlers = 0;
  std::size_t rattlers = 0, removal_rounds = 0;
  double mean_force = 0, force_std = 0, max_force = 0;  // |F_n|, m D/τ²
  std::vector<double> histogram;                        // probability density of f/<f>
  double histogram_bin_width = 0;
  Fabric fabric_all, fabric_strong;
  double strong_threshold = 0;  // |F_n| at or above which a contact is strong
  bool strong_percolates = false;
  double largest_strong_cluster = 0;  // fraction of grains in the largest strong cluster
  nlohmann::json to_json() const;
};

// The rattler criterion in use: `setting` if > 0, else 2 with friction and 4 without.
int rattler_min_contacts(int setting, double mu);

// Grains with fewer than `min_contacts` contacts, removed iteratively (removing one
// can leave a neighbour under-coordinated). Plates always remain.
struct Rattlers {
  std::vector<char> is_rattler;  // per grain
  std::size_t count = 0, removal_rounds = 0;
};
Rattlers find_rattlers(std::size_t grains, const std::vector<ContactRecord>& contacts, int min_contacts);

// `mu` chooses the rattler criterion when settings.rattler_min_contacts is 0.
ContactAnalysis analyse_contacts(const StateRecord& state, const std::vector<ContactRecord>& contacts, double mu,
                                 const ContactSettings& settings);

}  // namespace jammap::analysis
