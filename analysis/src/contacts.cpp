#include "contacts.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_matrix.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace jammap::analysis {
namespace {

// Particle ids follow the run-file convention: grains, bottom plate, top plate, fixed grains.
struct Particles {
  const StateRecord& s;
  std::size_t n, nb;
  bool is_grain(std::int64_t id) const { return static_cast<std::size_t>(id) < n; }
  bool is_bottom(std::int64_t id) const { return !is_grain(id) && static_cast<std::size_t>(id) < n + nb; }
  Triple position(std::int64_t id) const {
    const auto k = static_cast<std::size_t>(id);
    if (k < n) return s.position[k];
    if (k < n + nb) return s.bottom_plate[k - n];
    if (const std::size_t nt = s.top_plate_reference.size(); k >= n + nb + nt) return s.fixed_grains[k - n - nb - nt];
    Triple p = s.top_plate_reference[k - n - nb];
    p[0] += s.top.unwrapped(0, s.box);
    p[1] += s.top.unwrapped(1, s.box);
    return p;
  }
};

// Unit vector from j to i, periodic in x and y (minimum image).
Triple branch_direction(const Particles& p, const ContactRecord& c) {
  const Triple ri = p.position(c.pair[0]), rj = p.position(c.pair[1]);
  Triple d{};
  for (int a = 0; a < 3; ++a) {
    d[a] = ri[a] - rj[a];
    if (a < 2) d[a] -= p.s.box[a] * std::round(d[a] / p.s.box[a]);
  }
  const double norm = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (norm > 0)
    for (double& x : d) x /= norm;
  return d;
}

double magnitude(const Triple& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

Fabric fabric_of(const std::vector<Triple>& directions) {
  Fabric f;
  f.contacts = directions.size();
  if (directions.empty()) return f;
  for (const Triple& n : directions) {
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) f.tensor[3 * a + b] += n[a] * n[b];
    }
  }
  for (double& x : f.tensor) x /= static_cast<double>(directions.size());
  gsl_matrix* m = gsl_matrix_alloc(3, 3);
  gsl_matrix* vectors = gsl_matrix_alloc(3, 3);
  gsl_vector* values = gsl_vector_alloc(3);
  gsl_eigen_symmv_workspace* work = gsl_eigen_symmv_alloc(3);
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) gsl_matrix_set(m, a, b, f.tensor[3 * a + b]);
  }
  gsl_eigen_symmv(m, values, vectors, work);
  gsl_eigen_symmv_sort(values, vectors, GSL_EIGEN_SORT_VAL_DESC);
  for (int a = 0; a < 3; ++a) {
    f.eigenvalues[a] = gsl_vector_get(values, a);
    f.principal[a] = gsl_matrix_get(vectors, a, 0);
  }
  // A sign convention so the direction is reproducible: largest component positive.
  const auto largest = std::max_element(f.principal.begin(), f.principal.end(),
                                        [](double a, double b) { return std::abs(a) < std::abs(b); });
  if (*largest < 0)
    for (double& x : f.principal) x = -x;
  f.anisotropy = f.eigenvalues[0] - f.eigenvalues[2];
  gsl_eigen_symmv_free(work);
  gsl_vector_free(values);
  gsl_matrix_free(vectors);
  gsl_matrix_free(m);
  return f;
}

struct DisjointSets {
  std::vector<std::size_t> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void join(std::size_t a, std::size_t b) { parent[find(a)] = find(b); }
};

nlohmann::json fabric_json(const Fabric& f) {
  return {{"tensor", f.tensor},
          {"eigenvalues", f.eigenvalues},
          {"principal_direction", f.principal},
          {"anisotropy", f.anisotropy},
          {"contacts", f.contacts}};
}

// Contacts per grain among the grains that are not rattlers: a grain-grain contact
// counts for both grains, a plate contact for its grain. Ids >= grains are plates.
std::vector<int> coordination(std::size_t grains, const std::vector<ContactRecord>& contacts,
                              const std::vector<char>& rattler) {
  auto is_grain = [&](std::int64_t id) { return static_cast<std::size_t>(id) < grains; };
  std::vector<int> degree(grains, 0);
  for (const ContactRecord& c : contacts) {
    for (const std::int64_t id : c.pair) {
      const std::int64_t other = id == c.pair[0] ? c.pair[1] : c.pair[0];
      if (!is_grain(id) || rattler[static_cast<std::size_t>(id)]) continue;
      if (is_grain(other) && rattler[static_cast<std::size_t>(other)]) continue;
      ++degree[static_cast<std::size_t>(id)];
    }
  }
  return degree;
}

}  // namespace

int rattler_min_contacts(int setting, double mu) { return setting > 0 ? setting : (mu > 0 ? 2 : 4); }

Rattlers find_rattlers(std::size_t grains, const std::vector<ContactRecord>& contacts, int min_contacts) {
  Rattlers r;
  r.is_rattler.assign(grains, 0);
  // Removing a rattler can leave a neighbour under-coordinated: repeat until stable.
  for (bool changed = true; changed;) {
    changed = false;
    const std::vector<int> degree = coordination(grains, contacts, r.is_rattler);
    for (std::size_t i = 0; i < grains; ++i) {
      if (!r.is_rattler[i] && degree[i] < min_contacts) {
        r.is_rattler[i] = 1;
        changed = true;
      }
    }
    if (changed) ++r.removal_rounds;
  }
  r.count = static_cast<std::size_t>(std::count(r.is_rattler.begin(), r.is_rattler.end(), 1));
  return r;
}

nlohmann::json ContactAnalysis::to_json() const {
  return {{"grains", grains},
          {"contacts", contacts},
          {"z_all", z_all},
          {"z_without_rattlers", z_without_rattlers},
          {"rattlers", rattlers},
          {"rattler_min_contacts", rattler_min_contacts},
          {"rattler_removal_rounds", removal_rounds},
          {"normal_force",
           {{"mean", mean_force},
            {"std", force_std},
            {"max", max_force},
            {"histogram_of_f_over_mean", histogram},
            {"bin_width", histogram_bin_width}}},
          {"fabric_all", fabric_json(fabric_all)},
          {"fabric_strong", fabric_json(fabric_strong)},
          {"strong_threshold", strong_threshold},
          {"strong_percolates", strong_percolates},
          {"largest_strong_cluster_fraction", largest_strong_cluster}};
}

ContactAnalysis analyse_contacts(const StateRecord& state, const std::vector<ContactRecord>& contacts, double mu,
                                 const ContactSettings& settings) {
  ContactAnalysis out;
  const Particles p{state, state.position.size(), state.bottom_plate.size()};
  const std::size_t n = p.n;
  out.grains = n;
  out.contacts = contacts.size();
  out.rattler_min_contacts = rattler_min_contacts(settings.rattler_min_contacts, mu);

  std::vector<char> none(n, 0);
  const std::vector<int> initial = coordination(n, contacts, none);
  out.z_all = n ? std::accumulate(initial.begin(), initial.end(), 0.0) / static_cast<double>(n) : 0;
  const Rattlers r = find_rattlers(n, contacts, out.rattler_min_contacts);
  out.rattlers = r.count;
  out.removal_rounds = r.removal_rounds;
  const std::vector<int> final_degree = coordination(n, contacts, r.is_rattler);
  const std::size_t kept = n - out.rattlers;
  out.z_without_rattlers =
      kept ? std::accumulate(final_degree.begin(), final_degree.end(), 0.0) / static_cast<double>(kept) : 0;

  // Normal-force distribution.
  std::vector<double> force(contacts.size());
  for (std::size_t c = 0; c < contacts.size(); ++c) force[c] = magnitude(contacts[c].normal_force);
  if (!force.empty()) {
    out.mean_force = std::accumulate(force.begin(), force.end(), 0.0) / static_cast<double>(force.size());
    double var = 0;
    for (const double f : force) var += (f - out.mean_force) * (f - out.mean_force);
    out.force_std = std::sqrt(var / static_cast<double>(force.size()));
    out.max_force = *std::max_element(force.begin(), force.end());
  }
  out.histogram.assign(static_cast<std::size_t>(std::max(settings.histogram_bins, 1)), 0.0);
  out.histogram_bin_width = settings.histogram_max / static_cast<double>(out.histogram.size());
  if (out.mean_force > 0) {
    for (const double f : force) {
      const auto bin = static_cast<std::size_t>(f / out.mean_force / out.histogram_bin_width);
      if (bin < out.histogram.size()) out.histogram[bin] += 1;
    }
    for (double& h : out.histogram) h /= static_cast<double>(force.size()) * out.histogram_bin_width;
  }

  // Fabric of all contacts and of the strongest fraction.
  std::vector<Triple> directions(contacts.size());
  for (std::size_t c = 0; c < contacts.size(); ++c) directions[c] = branch_direction(p, contacts[c]);
  out.fabric_all = fabric_of(directions);
  std::vector<std::size_t> order(contacts.size());
  std::iota(order.begin(), order.end(), 0);
  // Ties broken by index so that the strong set is reproducible.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return force[a] > force[b]; });
  const auto strong_count =
      static_cast<std::size_t>(std::ceil(settings.strong_fraction * static_cast<double>(contacts.size()) - 1e-9));
  std::vector<Triple> strong_directions;
  // Grains, then the bottom and top plates as one node each, then the fixed grains as a
  // third (they are not a plate: a path through them does not span the gap).
  DisjointSets clusters(n + 3);
  const std::size_t fixed_begin = n + p.nb + p.s.top_plate_reference.size();
  auto node = [&](std::int64_t id) {
    if (static_cast<std::size_t>(id) >= fixed_begin) return n + 2;
    return p.is_grain(id) ? static_cast<std::size_t>(id) : p.is_bottom(id) ? n : n + 1;
  };
  for (std::size_t k = 0; k < strong_count && k < order.size(); ++k) {
    const ContactRecord& c = contacts[order[k]];
    strong_directions.push_back(directions[order[k]]);
    clusters.join(node(c.pair[0]), node(c.pair[1]));
    out.strong_threshold = force[order[k]];
  }
  out.fabric_strong = fabric_of(strong_directions);
  out.strong_percolates = clusters.find(n) == clusters.find(n + 1);
  std::vector<std::size_t> size(n + 3, 0);
  for (std::size_t i = 0; i < n; ++i) ++size[clusters.find(i)];
  if (n)
    out.largest_strong_cluster =
        static_cast<double>(*std::max_element(size.begin(), size.end())) / static_cast<double>(n);
  return out;
}

}  // namespace jammap::analysis
