#include "collision.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "input_error.h"

namespace jammap::analysis {
namespace {

double dot(const Triple& a, const Triple& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Triple minus(const Triple& a, const Triple& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

double pair_energy(const StateRecord& s, std::size_t a, std::size_t b, double inertia) {
  return 0.5 * (dot(s.velocity[a], s.velocity[a]) + dot(s.velocity[b], s.velocity[b])) +
         0.5 * inertia * (dot(s.angular_velocity[a], s.angular_velocity[a]) + dot(s.angular_velocity[b], s.angular_velocity[b]));
}

void summarise(const std::vector<double>& v, double& mean, double& lo, double& hi) {
  mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  lo = *std::min_element(v.begin(), v.end());
  hi = *std::max_element(v.begin(), v.end());
}

}  // namespace

CollisionResult analyse_collisions(const StateRecord& before, const StateRecord& after, std::size_t open_contacts,
                                   double inertia) {
  const std::size_t n = before.position.size();
  if (n == 0 || n % 2 != 0 || after.position.size() != n) {
    throw InputError("expected an even number of grains (pairs 2p, 2p+1) in both snapshots, got " + std::to_string(n));
  }
  if (before.velocity.size() != n || after.velocity.size() != n || before.angular_velocity.size() != n ||
      after.angular_velocity.size() != n) {
    throw InputError("snapshots lack velocities or angular velocities");
  }
  if (open_contacts > 0) {
    throw InputError(std::to_string(open_contacts) + " contacts still open at the last snapshot: run longer");
  }
  CollisionResult r;
  r.pairs = n / 2;
  for (std::size_t p = 0; p < r.pairs; ++p) {
    const std::size_t a = 2 * p, b = 2 * p + 1;
    Triple d = minus(before.position[b], before.position[a]);
    const double length = std::sqrt(dot(d, d));
    for (double& x : d) x /= length;
    const double approach = dot(minus(before.velocity[b], before.velocity[a]), d);
    if (!(approach < 0)) throw InputError("pair " + std::to_string(p) + " does not approach at the start");
    const double recede = dot(minus(after.velocity[b], after.velocity[a]), d);
    r.restitution.push_back(-recede / approach);
    r.energy_ratio.push_back(pair_energy(after, a, b, inertia) / pair_energy(before, a, b, inertia));
  }
  summarise(r.restitution, r.restitution_mean, r.restitution_min, r.restitution_max);
  summarise(r.energy_ratio, r.energy_ratio_mean, r.energy_ratio_min, r.energy_ratio_max);
  return r;
}

nlohmann::json CollisionResult::to_json() const {
  return {{"pairs", pairs},
          {"restitution", restitution},
          {"restitution_mean", restitution_mean},
          {"restitution_min", restitution_min},
          {"restitution_max", restitution_max},
          {"energy_ratio", energy_ratio},
          {"energy_ratio_mean", energy_ratio_mean},
          {"energy_ratio_min", energy_ratio_min},
          {"energy_ratio_max", energy_ratio_max}};
}

}  // namespace jammap::analysis
