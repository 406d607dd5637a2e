#include "force_balance.h"

#include <algorithm>
#include <cmath>

namespace jammap::analysis {

ForceBalance force_balance(std::size_t n_grains, const std::vector<ContactRecord>& contacts) {
  std::vector<Triple> net(n_grains, Triple{0, 0, 0});
  std::vector<int> count(n_grains, 0);
  double sum_normal = 0;
  for (const ContactRecord& c : contacts) {
    Triple f{};
    for (int a = 0; a < 3; ++a) f[a] = c.normal_force[a] + c.tangential_force[a];
    sum_normal += std::sqrt(c.normal_force[0] * c.normal_force[0] + c.normal_force[1] * c.normal_force[1] +
                            c.normal_force[2] * c.normal_force[2]);
    const auto i = static_cast<std::size_t>(c.pair[0]), j = static_cast<std::size_t>(c.pair[1]);
    if (i < n_grains) {
      for (int a = 0; a < 3; ++a) net[i][a] += f[a];
      ++count[i];
    }
    if (j < n_grains) {  // equal and opposite on the partner grain
      for (int a = 0; a < 3; ++a) net[j][a] -= f[a];
      ++count[j];
    }
  }
  ForceBalance b;
  if (contacts.empty()) return b;
  const double mean_normal = sum_normal / static_cast<double>(contacts.size());
  double sum = 0;
  for (std::size_t i = 0; i < n_grains; ++i) {
    if (count[i] < 2) continue;
    const double r = std::sqrt(net[i][0] * net[i][0] + net[i][1] * net[i][1] + net[i][2] * net[i][2]) / mean_normal;
    sum += r;
    b.max_relative = std::max(b.max_relative, r);
    ++b.grains;
  }
  if (b.grains > 0) b.mean_relative = sum / static_cast<double>(b.grains);
  return b;
}

nlohmann::json ForceBalance::to_json() const {
  return {{"grains", grains}, {"mean_relative", mean_relative}, {"max_relative", max_relative}};
}

}  // namespace jammap::analysis
