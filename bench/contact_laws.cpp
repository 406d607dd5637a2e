// Cost per particle-step of each contact law on the same dense sheared slab,
// side by side: shows that a frictionless scene pays nothing for friction.
//
//   build/bench/bench_contact_laws [phi] [steps] [repetitions]
//
// One packing is prepared (16x16x8, frictionless inflation) and then sheared at
// sigma = 0.5 with each law from the same state, alternating the laws in every
// repetition so that machine noise hits all of them alike. Particles counted:
// grains + plate spheres (as in bench/RESULTS.md).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "contact_law.h"
#include "prepare.h"
#include "protocol.h"
#include "simulation.h"

using namespace jammap;

namespace {

struct LawCase {
  const char* name;
  ContactSpec contact;
};

double seconds_for(const StateRecord& start, const ContactSpec& c, int steps) {
  SimulationSettings settings;
  settings.law = make_contact_law(c);
  settings.dt = 1e-4;
  settings.applied_stress = make_stress_protocol(ConstantStress{0.5});
  Simulation sim(System::from_record(start), settings);
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) sim.step();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const double phi = argc > 1 ? std::atof(argv[1]) : 0.64;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 5000;
  const int reps = argc > 3 ? std::atoi(argv[3]) : 5;

  Scene scene;
  scene.system.phi = phi;
  scene.system.seed = 1;
  const PreparedState prepared = prepare_packing(scene);
  const double particles = static_cast<double>(prepared.state.position.size() + prepared.state.bottom_plate.size() +
                                               prepared.state.top_plate_reference.size());

  std::vector<LawCase> cases;
  ContactSpec c;
  c.mu = 0;
  cases.push_back({"frictionless", c});
  c.mu = 0.8;
  cases.push_back({"frictional (cap total, project)", c});
  c.rotation = SpringRotation::project_rescale;
  cases.push_back({"frictional (cap total, project+rescale)", c});
  c.rotation = SpringRotation::project;
  c.cap = CoulombCap::elastic;
  cases.push_back({"frictional (cap elastic, project)", c});
  c.cap = CoulombCap::total;
  c.gamma_t = 25;
  cases.push_back({"frictional (cap total, project, gamma_t = 25)", c});

  std::vector<std::vector<double>> times(cases.size());
  for (int r = 0; r < reps; ++r)
    for (std::size_t k = 0; k < cases.size(); ++k)
      times[k].push_back(seconds_for(prepared.state, cases[k].contact, steps));

  std::printf("# contact-law cost, 16x16x8 slab, phi = %.3f, %zu grains + %zu plate spheres, sigma = 0.5,\n", phi,
              prepared.state.position.size(),
              prepared.state.bottom_plate.size() + prepared.state.top_plate_reference.size());
  std::printf("# %d steps x %d repetitions (median), dt = 1e-4, one thread, Z_prep = %.2f\n", steps, reps,
              prepared.summary.mean_contact_number);
  std::printf("%-48s %14s %18s %10s\n", "law", "ns/particle-step", "particle-steps/s", "vs frictionless");
  const double base = median(times[0]);
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const double t = median(times[k]);
    std::printf("%-48s %14.2f %18.3e %10.2f\n", cases[k].name, 1e9 * t / (particles * steps), particles * steps / t,
                t / base);
  }
  return 0;
}
