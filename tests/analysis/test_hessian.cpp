// The stiffness matrix of jamana hessian: a two-sphere contact with eigenvalues
// worked out by hand; the matrix against central finite differences of the engine's
// own pair kernels on a small frictional packing; Spectra against a dense solver and
// the sign of the modes of that packing; the command line.
#include <gtest/gtest.h>

#include <limits>
#include <sys/wait.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../unit/test_support.h"
#include "hessian.h"
#include "pair_forces.h"
#include "run_file.h"
#include "scene_json.h"

using namespace jammap;
using namespace jammap::analysis;

namespace {

StiffnessLaw law_of(const ContactSpec& c) {
  StiffnessLaw law;
  law.k_n = c.k_n;
  law.k_t = c.kt_over_kn * c.k_n;
  law.mu = c.mu;
  return law;
}

std::vector<double> dense_eigenvalues(const Eigen::SparseMatrix<double>& k) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(Eigen::MatrixXd(k), Eigen::EigenvaluesOnly);
  const Eigen::VectorXd& v = solver.eigenvalues();
  return {v.data(), v.data() + v.size()};
}

// ---- two spheres ------------------------------------------------------------
//
// Two free grains touching along z with overlap δ: n = ẑ, d = 1 − δ, f = k_n δ, R = ½.
// 12 dof. The normal relative motion has λ = 2 k_n; the centre-of-mass motion along
// n and the two twists about n are zero modes. For each tangential direction t, with
// a, b = Δx_i·t, Δx_j·t and α, β = θ_i·w, θ_j·w (w = t × n):
//   E = −½ (f/d)(a − b)² + ½ k_t (a − b + R(α + β))².
// In p = (a − b)/√2, r = (α + β)/√2: E = (k_t − f/d) p² + 2 k_t R p r + k_t R² r², so
// K = 2 [[k_t − f/d, k_t R], [k_t R, k_t R²]] with eigenvalues
//   λ± = T ± sqrt(T² + 4 (f/d) k_t R²),  T = k_t (1 + R²) − f/d;
// a + b and α − β are zero modes. λ− < 0: a compressed free pair rolls off itself.
// Without the spring (drop) the sector has −2f/d and three zeros.
struct TwoSpheres {
  StateRecord state;
  std::vector<ContactRecord> contacts;
};

TwoSpheres two_spheres(double delta, double ft_over_limit, const StiffnessLaw& law) {
  TwoSpheres t;
  t.state.box = {10, 10, 10};
  t.state.position = {{5, 5, 5 + 0.5 * (1 - delta)}, {5, 5, 5 - 0.5 * (1 - delta)}};
  ContactRecord c;
  c.pair = {0, 1};
  c.normal_force = {0, 0, law.k_n * delta};
  c.tangential_force = {ft_over_limit * law.mu * law.k_n * delta, 0, 0};
  t.contacts = {c};
  return t;
}

TEST(Hessian, TwoSpheresHaveTheAnalyticEigenvalues) {
  const StiffnessLaw law = law_of(jammap::testing::paper_contact(0.5));
  const double delta = 1e-2, d = 1 - delta, f = law.k_n * delta, r = 0.5, kt = law.k_t;
  const double trace = kt * (1 + r * r) - f / d, root = std::sqrt(trace * trace + 4 * (f / d) * kt * r * r);
  // Below the Coulomb limit: keep and drop agree.
  const TwoSpheres pair = two_spheres(delta, 0.5, law);
  HessianSettings settings;
  settings.rattler_min_contacts = 1;
  const StiffnessNetwork net = stiffness_network(pair.state, pair.contacts, law, settings);
  ASSERT_EQ(net.dof, 12u);
  EXPECT_EQ(net.at_coulomb_limit, 0u);
  std::vector<double> expected = {trace - root, trace - root, 0,           0, 0, 0, 0, 0, 0,
                                  2 * law.k_n,  trace + root, trace + root};
  std::sort(expected.begin(), expected.end());
  for (const CoulombTreatment t : {CoulombTreatment::keep, CoulombTreatment::drop}) {
    const std::vector<double> got = dense_eigenvalues(stiffness_matrix(net, law, t));
    ASSERT_EQ(got.size(), expected.size());
    // Round-off of a dense solver: ~1e-15 of the largest eigenvalue (4e5); 1e-9 of it.
    for (std::size_t m = 0; m < got.size(); ++m) EXPECT_NEAR(got[m], expected[m], 1e-9 * 2 * law.k_n) << m;
  }
  EXPECT_LT(trace - root, -0.9 * 2 * (f / d) * kt * r * r / trace);  // the negative mode is there, ≈ −2f R²k_t/(dT)

  // At the Coulomb limit: drop loses the spring.
  const TwoSpheres sliding = two_spheres(delta, 1.0, law);
  const StiffnessNetwork sn = stiffness_network(sliding.state, sliding.contacts, law, settings);
  EXPECT_EQ(sn.at_coulomb_limit, 1u);
  std::vector<double> dropped = {-2 * f / d, -2 * f / d, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2 * law.k_n};
  std::sort(dropped.begin(), dropped.end());
  const std::vector<double> got = dense_eigenvalues(stiffness_matrix(sn, law, CoulombTreatment::drop));
  for (std::size_t m = 0; m < got.size(); ++m) EXPECT_NEAR(got[m], dropped[m], 1e-9 * 2 * law.k_n) << m;
  const std::vector<double> kept = dense_eigenvalues(stiffness_matrix(sn, law, CoulombTreatment::keep));
  for (std::size_t m = 0; m < kept.size(); ++m) EXPECT_NEAR(kept[m], expected[m], 1e-9 * 2 * law.k_n) << m;
}

TEST(Hessian, GrainBetweenPlateSpheresCouplesToThePlate) {
  // One grain on a bottom-plate sphere, a top-plate sphere on it, all along z:
  // 6 + 2 dof. Rolling without slip on both plate spheres, Δx = a, θ_y = a/R,
  // plate X = 2a, strains neither spring: E = −½(f/d)(a² + (a − X)²) = −(f/d) a²,
  // the buckling of a compressed column. The twist about z is the one zero mode.
  const StiffnessLaw law = law_of(jammap::testing::paper_contact(0.5));
  const double delta = 1e-4, f_over_d = law.k_n * delta / (1 - delta), r = 0.5;
  StateRecord s;
  s.box = {10, 10, 3};
  s.position = {{5, 5, 1.5}};
  s.bottom_plate = {{5, 5, 1.5 - (1 - delta)}};
  s.top_plate_reference = {{3, 5, 1.5 + (1 - delta)}};
  s.top.frac = {2, 0};  // the plate sphere sits at x = 5 after the plate's displacement
  std::vector<ContactRecord> contacts(2);
  contacts[0].pair = {0, 1};
  contacts[0].normal_force = {0, 0, law.k_n * delta};
  contacts[1].pair = {2, 0};  // plate sphere first: forces act on it
  contacts[1].normal_force = {0, 0, law.k_n * delta};
  const StiffnessNetwork net = stiffness_network(s, contacts, law, {});
  ASSERT_EQ(net.dof, 8u);
  ASSERT_EQ(net.contacts.size(), 2u);
  EXPECT_EQ(net.contacts[1].j, StiffnessContact::kTop);
  EXPECT_NEAR(net.contacts[1].n[2], -1, 1e-12);  // from the plate sphere (above) to the grain
  const Eigen::MatrixXd k(stiffness_matrix(net, law, CoulombTreatment::keep));
  EXPECT_NEAR((k - k.transpose()).norm(), 0, 1e-12 * k.norm());
  // Plate x against grain x: −(k_t − f/d), through the top contact only.
  EXPECT_NEAR(k(6, 0), -(law.k_t - f_over_d), 1e-9 * law.k_n);
  EXPECT_NEAR(k(6, 6), law.k_t - f_over_d, 1e-9 * law.k_n);
  Eigen::VectorXd rolling = Eigen::VectorXd::Zero(8);
  rolling[0] = 1;      // grain x
  rolling[4] = 1 / r;  // θ_y
  rolling[6] = 2;      // plate x
  EXPECT_NEAR(rolling.dot(k * rolling), -2 * f_over_d, 1e-9 * law.k_n);
  const std::vector<double> ev = dense_eigenvalues(stiffness_matrix(net, law, CoulombTreatment::keep));
  EXPECT_LT(ev[0], 0);
  EXPECT_LT(ev[1], 0);                    // x and y
  EXPECT_GE(ev[0], -3 * f_over_d);        // the geometric terms alone give at least −2.62 f/d
  EXPECT_NEAR(ev[2], 0, 1e-9 * law.k_n);  // the twist
  EXPECT_GT(ev[3], 1e-3 * law.k_n);
}

// ---- a small frictional packing ---------------------------------------------

// A quick frictionless packing, then friction on and a shear stress, relaxed with
// drag so that the springs are loaded and the state is near mechanical equilibrium.
struct FrictionalPacking {
  ContactSpec spec;
  Scene scene;
  SimulationState sim;
  StateRecord record;
  std::vector<ContactRecord> contacts;
  double kinetic_energy = 0;
};

FrictionalPacking make_frictional_packing(bool bidisperse) {
  {
    FrictionalPacking f;
    f.spec = jammap::testing::paper_contact(0.05);  // low μ: some contacts slide
    f.scene.system.box = {4, 4, 3};
    f.scene.system.phi = 0.64;
    if (bidisperse) {  // 50:50 at ratio 1.4 (docs/scene.md, "Grain sizes")
      f.scene.system.box = {5, 5, 3.5};
      f.scene.system.size_distribution = SizeDistribution::bidisperse;
      f.scene.system.phi = 0.66;
    }
    f.scene.prepare.t_grow = 1;
    f.scene.prepare.t_relax_max = 1;
    f.scene.contact = f.spec;
    const StateRecord packing = prepare_packing(f.scene).state;
    // No spatial reordering: the finite differences below index the stored system, and the
    // Hessian is built from the record in original ids; with reordering off they coincide.
    SimulationSettings settings = jammap::testing::shear_settings(f.spec, 2.0, 1e-4, 20);
    settings.reorder_every = 0;
    Simulation sim(System::from_record(packing), settings);
    for (int step = 0; step < 20000; ++step) sim.step();
    sim.measure(&f.contacts);  // also leaves every spring projected, u = −F_t/k_t
    f.kinetic_energy = sim.kinetic_energy();
    f.sim = sim.state();
    f.record = sim.system().to_record(sim.step_count(), sim.time());
    return f;
  }
}

const FrictionalPacking& frictional_packing(bool bidisperse = false) {
  static const FrictionalPacking mono = make_frictional_packing(false);
  if (!bidisperse) return mono;
  static const FrictionalPacking bi = make_frictional_packing(true);
  return bi;
}

// Generalised forces (force and torque per grain of the network, then the force on
// the top plate in x, y) of the engine's pair kernels after a quasi-static increment
// q from the packing: positions move by Δx, the plate by (X, Y), and the springs
// advance as in one engine step of length 1 with velocities Δx, θ, (X, Y): projected
// onto the new tangent plane plus the tangential contact-point displacement.
// Static law: no dashpots; an unreachable Coulomb cap, so every spring is kept.
template <class Law>
Eigen::VectorXd engine_forces(const Law& law, const FrictionalPacking& p, const StiffnessNetwork& net,
                              const Eigen::VectorXd& q) {
  const System& s = p.sim.system;
  std::vector<Vec3> position = s.position, velocity(s.n_grains), omega(s.n_grains);
  for (std::size_t g = 0; g < s.n_grains; ++g) {
    const std::int64_t f = net.first_dof[g];
    if (f < 0) continue;
    velocity[g] = {q[f], q[f + 1], q[f + 2]};
    omega[g] = {q[f + 3], q[f + 4], q[f + 5]};
    position[g] += velocity[g];
  }
  Kinematics k{velocity.data(), omega.data(), {}};
  if (net.plate_dof >= 0) {
    k.plate_velocity = {q[net.plate_dof], q[net.plate_dof + 1], 0};
    for (std::size_t t = s.top_begin(); t < s.top_begin() + s.n_top; ++t) position[t] += k.plate_velocity;
  }
  NeighbourLists lists = p.sim.lists;  // the springs of the packing, fresh for each increment
  const double rg = 0.5 * s.grain_diameter, rp = 0.5 * s.plate_diameter;
  PairGeometry gg{s.grain_diameter, 0.5, rg, rg}, gp{rg + rp, 1, rg, rp};
  std::vector<Vec3> force(s.n_grains), torque(s.n_grains);
  Vec3 on_partner[3];
  // One "thread" that owns every grain: no halo.
  const auto all = std::numeric_limits<std::uint32_t>::max();
  IndexScratch touching;
  auto add = [&](auto sized) {
    constexpr bool z = decltype(sized)::value;
    add_pair_forces<Partner::grain, false, Law, false, z>(law, lists.grain_grain, 0, lists.grain_grain.pairs.size(),
                                                          position.data(), k, gg, 1.0, force.data(), torque.data(),
                                                          on_partner[0], nullptr, all, nullptr, touching);
    add_pair_forces<Partner::fixed_plate, false, Law, false, z>(law, lists.grain_bottom, 0,
                                                                lists.grain_bottom.pairs.size(), position.data(), k, gp,
                                                                1.0, force.data(), torque.data(), on_partner[1],
                                                                nullptr, all, nullptr, touching);
    add_pair_forces<Partner::moving_plate, false, Law, false, z>(law, lists.grain_top, 0, lists.grain_top.pairs.size(),
                                                                 position.data(), k, gp, 1.0, force.data(),
                                                                 torque.data(), on_partner[2], nullptr, all, nullptr,
                                                                 touching);
  };
  if (s.sized()) {  // each pair's radii (the dashpots are off: the masses do not matter)
    for (PairGeometry* g : {&gg, &gp}) {
      g->size = s.size.data();
      g->mass = s.mass.data();
      g->scale_i = 0.5 * s.grain_diameter;
      g->scale_j = 0.5;
    }
    gg.scale_j = 0.5 * s.grain_diameter;
    add(std::true_type{});
  } else {
    add(std::false_type{});
  }
  Eigen::VectorXd out = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(net.dof));
  for (std::size_t g = 0; g < s.n_grains; ++g) {
    const std::int64_t f = net.first_dof[g];
    if (f < 0) continue;
    out.segment<6>(f) << force[g].x, force[g].y, force[g].z, torque[g].x, torque[g].y, torque[g].z;
  }
  if (net.plate_dof >= 0) out.segment<2>(net.plate_dof) << on_partner[2].x, on_partner[2].y;
  return out;
}

template <class Law>
Eigen::MatrixXd finite_difference_stiffness(const Law& law, const FrictionalPacking& p, const StiffnessNetwork& net,
                                            double h) {
  const auto n = static_cast<Eigen::Index>(net.dof);
  Eigen::MatrixXd k(n, n);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  for (Eigen::Index c = 0; c < n; ++c) {
    q[c] = h;
    const Eigen::VectorXd plus = engine_forces(law, p, net, q);
    q[c] = -h;
    const Eigen::VectorXd minus = engine_forces(law, p, net, q);
    q[c] = 0;
    k.col(c) = -(plus - minus) / (2 * h);
  }
  return k;
}

template <SpringRotation Rotation>
ContactLaw<CoulombSpring<CoulombCap::total, Rotation>> static_law(const ContactSpec& c) {
  ContactLaw<CoulombSpring<CoulombCap::total, Rotation>> law;
  law.normal = {c.k_n, 0.0};
  law.tangential.k_t = c.kt_over_kn * c.k_n;
  law.tangential.gamma_t = 0;
  law.tangential.mu = 1e12;
  return law;
}

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

void check_against_finite_differences(const FrictionalPacking& p) {
  const StiffnessLaw law = law_of(p.spec);
  HessianSettings settings;
  settings.rattler_min_contacts = 1;  // keep every contact the engine sees (isolated grains have none)
  const StiffnessNetwork net = stiffness_network(p.record, p.contacts, law, settings);
  ASSERT_EQ(net.contacts.size(), p.contacts.size());
  ASSERT_GT(net.contacts.size(), 100u);
  double min_overlap = 1, max_ft = 0, max_fn = 0;
  std::size_t plate_contacts = 0;
  for (const StiffnessContact& c : net.contacts) {
    min_overlap = std::min(min_overlap, c.fn / law.k_n);
    max_ft = std::max(max_ft, std::hypot(c.ft[0], c.ft[1], c.ft[2]));
    max_fn = std::max(max_fn, c.fn);
    plate_contacts += c.j < 0;
  }
  ASSERT_GT(plate_contacts, 0u);
  ASSERT_GT(max_ft, 1e-3 * max_fn) << "springs must be loaded for the test to see their terms";
  // Central differences: truncation ~h² relative; round-off ~1e-15 D in positions
  // turns into ~k_n·1e-15/h. h well inside the smallest overlap keeps every contact.
  const double h = std::min(1e-6, 1e-2 * min_overlap);
  ASSERT_GT(h, 1e-8) << "an overlap too small for the finite-difference step";
  const Eigen::MatrixXd energy(stiffness_matrix(net, law, CoulombTreatment::keep));
  const Eigen::MatrixXd engine = energy + Eigen::MatrixXd(tangential_frame_rotation(net));
  const double scale = max_abs(engine);
  for (const bool rescale : {false, true}) {
    const Eigen::MatrixXd fd =
        rescale ? finite_difference_stiffness(static_law<SpringRotation::project_rescale>(p.spec), p, net, h)
                : finite_difference_stiffness(static_law<SpringRotation::project>(p.spec), p, net, h);
    // The engine's linear response is the energy's Hessian plus the frame-rotation terms.
    EXPECT_LT(max_abs(fd - engine) / scale, 1e-6) << "rescale " << rescale;
    // ... and the comparison resolves those terms: without them it is far off.
    EXPECT_GT(max_abs(fd - energy), 100 * max_abs(fd - engine)) << "rescale " << rescale;
    std::printf(
        "FD: %zu dof, %zu contacts, min overlap %.3g, max |F_t|/max f_n %.3g, rel. error %.3g, "
        "without frame rotation %.3g\n",
        net.dof, net.contacts.size(), min_overlap, max_ft / max_fn, max_abs(fd - engine) / scale,
        max_abs(fd - energy) / scale);
  }
  // The symmetric part: K itself is symmetric, the engine's response is not.
  EXPECT_LT(max_abs(energy - energy.transpose()), 1e-12 * scale);
}

TEST(Hessian, MatchesFiniteDifferencesOfTheEngineForces) { check_against_finite_differences(frictional_packing()); }

// Bidisperse: each grain's radius in the overlap and the lever arms (state.diameter).
TEST(Hessian, MatchesFiniteDifferencesOfTheEngineForcesBidisperse) {
  const FrictionalPacking& p = frictional_packing(true);
  ASSERT_FALSE(p.record.diameter.empty());
  std::size_t mixed = 0;
  for (const ContactRecord& c : p.contacts)
    mixed += c.pair[1] < static_cast<std::int64_t>(p.record.diameter.size()) &&
             p.record.diameter[static_cast<std::size_t>(c.pair[0])] != p.record.diameter[static_cast<std::size_t>(c.pair[1])];
  ASSERT_GT(mixed, 10u);
  check_against_finite_differences(p);
  // With the monodisperse radii the same network is far off the engine.
  StateRecord mono = p.record;
  mono.diameter.clear();
  const StiffnessLaw law = law_of(p.spec);
  HessianSettings settings;
  settings.rattler_min_contacts = 1;
  const StiffnessNetwork wrong = stiffness_network(mono, p.contacts, law, settings);
  const StiffnessNetwork right = stiffness_network(p.record, p.contacts, law, settings);
  const Eigen::MatrixXd a(stiffness_matrix(right, law, CoulombTreatment::keep));
  const Eigen::MatrixXd b(stiffness_matrix(wrong, law, CoulombTreatment::keep));
  EXPECT_GT(max_abs(a - b), 1e-2 * max_abs(a));
}

TEST(Hessian, JammedPackingSpectraAgreesWithDenseAndKeepHasNoUnstableMode) {
  const FrictionalPacking& p = frictional_packing();
  const StiffnessLaw law = law_of(p.spec);
  // A relaxed state keeps the contacts that slid just inside the cone; count those
  // within half of the limit as "at the limit" so that drop differs from keep.
  HessianSettings settings;
  settings.coulomb_tolerance = 0.5;
  const StiffnessNetwork net = stiffness_network(p.record, p.contacts, law, settings);
  ASSERT_GT(net.dof, 100u);
  ASSERT_GT(net.at_coulomb_limit, 0u);
  double max_ratio = 0;
  for (const StiffnessContact& c : net.contacts) max_ratio = std::max(max_ratio, c.coulomb_ratio);
  std::printf("max |F_t|/(mu F_n) = %.4g\n", max_ratio);
  SpectrumSettings lanczos;
  lanczos.modes = 12;
  SpectrumSettings dense = lanczos;
  dense.dense = true;
  std::vector<Spectrum> results;
  for (const CoulombTreatment t : {CoulombTreatment::keep, CoulombTreatment::drop}) {
    const Eigen::SparseMatrix<double> k = stiffness_matrix(net, law, t);
    const Spectrum a = lowest_modes(k, lanczos), b = lowest_modes(k, dense);
    ASSERT_EQ(a.lowest.size(), b.lowest.size());
    EXPECT_NEAR(a.largest, b.largest, 1e-6 * b.largest);
    EXPECT_EQ(a.negative, b.negative);
    EXPECT_EQ(a.zero, b.zero);
    EXPECT_EQ(a.positive, b.positive);
    // Lanczos resolves a degenerate cluster of zero modes only partly, and says so; the
    // negative modes below it (the shift is moved under the spectrum) it must find.
    EXPECT_TRUE(a.lowest_consistent_with_counts || b.zero > 1);
    if (t == CoulombTreatment::keep) {
      EXPECT_TRUE(a.lowest_consistent_with_counts);
    }
    const std::size_t comparable =
        a.lowest_consistent_with_counts ? a.lowest.size() : std::min(a.negative, a.lowest.size());
    for (std::size_t m = 0; m < comparable; ++m) {
      // Both solvers resolve eigenvalues to ~1e-13 λ_max; 1e-10 λ_max is the zero tolerance.
      EXPECT_NEAR(a.lowest[m], b.lowest[m], 1e-11 * b.largest) << m;
    }
    std::printf(
        "%s: %zu dof, %zu contacts (%zu at the limit), %zu rattlers; %zu negative, %zu zero, %zu positive; "
        "lowest %.4g %.4g %.4g, tol %.3g, KE %.3g\n",
        t == CoulombTreatment::keep ? "keep" : "drop", net.dof, net.contacts.size(), net.at_coulomb_limit, net.rattlers,
        b.negative, b.zero, b.positive, b.lowest[0], b.lowest[1], b.lowest[2], b.tolerance, p.kinetic_energy);
    if (t == CoulombTreatment::keep) {
      EXPECT_EQ(b.negative, 0u);
    }
    results.push_back(b);
  }
  // Dropping springs removes a positive semi-definite part: no eigenvalue rises (Weyl),
  // and here the softest one falls.
  for (std::size_t m = 0; m < results[0].lowest.size(); ++m) {
    EXPECT_LE(results[1].lowest[m], results[0].lowest[m] + results[0].tolerance) << m;
  }
  EXPECT_LT(results[1].lowest[0], 0.99 * results[0].lowest[0]);
}

TEST(Hessian, CountsSeeADegenerateNullSpaceThatLanczosMaySplit) {
  // The packing's K with 30 decoupled dof appended: an exactly degenerate cluster at
  // 0, which a Krylov method resolves only partly. The inertia counts must find all
  // 30; the consistency flag must say whether the Lanczos list agrees with them.
  const FrictionalPacking& p = frictional_packing();
  const StiffnessLaw law = law_of(p.spec);
  const StiffnessNetwork net = stiffness_network(p.record, p.contacts, law, {});
  const Eigen::SparseMatrix<double> k0 = stiffness_matrix(net, law, CoulombTreatment::keep);
  Eigen::SparseMatrix<double> k(k0.rows() + 30, k0.cols() + 30);
  std::vector<Eigen::Triplet<double>> t;
  for (int c = 0; c < k0.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(k0, c); it; ++it) t.emplace_back(it.row(), it.col(), it.value());
  k.setFromTriplets(t.begin(), t.end());
  SpectrumSettings lanczos;
  lanczos.modes = 12;
  SpectrumSettings dense = lanczos;
  dense.dense = true;
  const Spectrum a = lowest_modes(k, lanczos), b = lowest_modes(k, dense);
  EXPECT_EQ(b.zero, 30u);
  EXPECT_EQ(a.zero, b.zero);
  EXPECT_EQ(a.negative, b.negative);
  EXPECT_EQ(a.positive, b.positive);
  std::size_t listed_zero = 0;
  for (const double v : a.lowest) listed_zero += std::abs(v) <= a.tolerance;
  EXPECT_EQ(a.lowest_consistent_with_counts, listed_zero == a.lowest.size());
  std::printf("degenerate cluster: Lanczos listed %zu of the 12 lowest (all zero) as zero\n", listed_zero);
}

TEST(Hessian, WithoutSpringsOnlyTranslationsAreDegreesOfFreedom) {
  const FrictionalPacking& p = frictional_packing();
  StiffnessLaw law = law_of(p.spec);
  law.mu = 0;
  law.k_t = 0;
  const StiffnessNetwork net = stiffness_network(p.record, p.contacts, law, {});  // rattlers: < 4 contacts
  EXPECT_EQ(net.dof_per_grain, 3);
  EXPECT_EQ(net.dof, 3 * (net.grains - net.rattlers) + 2);
  const Eigen::SparseMatrix<double> k = stiffness_matrix(net, law, CoulombTreatment::keep);
  SpectrumSettings dense;
  dense.dense = true;
  const Spectrum b = lowest_modes(k, dense);
  std::printf("frictionless K of the frictional state: %zu dof, %zu contacts, %zu negative, %zu zero, %zu positive\n",
              net.dof, net.contacts.size(), b.negative, b.zero, b.positive);
  EXPECT_EQ(b.negative + b.zero + b.positive, net.dof);
  // Without springs K = sum over contacts of k_n n n^T (rank one each) minus the stress
  // terms (f_n/r) P (negative semi-definite): adding a negative semi-definite part never
  // adds a positive eigenvalue, so at most one positive mode per contact (Maxwell).
  EXPECT_LE(b.positive, net.contacts.size());
  // A state that friction holds has fewer contacts than frictionless rigidity needs
  // (Z < 6): unstable or floppy modes must appear once the springs are gone.
  EXPECT_GT(b.negative + b.zero, 0u);
}

// ---- the command line ---------------------------------------------------------

int run_jamana(const std::string& arguments, std::string* err = nullptr) {
  const std::string err_file = (std::filesystem::temp_directory_path() / "jamana_hessian_err").string();
  const int status = std::system((std::string(JAMANA_EXE) + " " + arguments + " >/dev/null 2>" + err_file).c_str());
  if (err) {
    std::ifstream in(err_file);
    err->assign(std::istreambuf_iterator<char>(in), {});
  }
  std::filesystem::remove(err_file);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(Hessian, CommandReportsBothTreatmentsOfTheRunFile) {
  const FrictionalPacking& p = frictional_packing();
  const auto dir = std::filesystem::temp_directory_path() / "jamana_hessian_cli";
  std::filesystem::create_directories(dir);
  const std::string run = (dir / "run.h5").string(), out = (dir / "out.json").string();
  {
    RunFileWriter writer(run, "run");
    writer.write_parameters(scene_to_json(p.scene), p.scene.system.seed);
    writer.write_plates(p.record);
    writer.append_snapshot(p.record, p.contacts);
    writer.commit();
  }
  ASSERT_EQ(run_jamana("hessian " + run + " --modes 6 -o " + out), 0);
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  const StiffnessNetwork net = stiffness_network(p.record, p.contacts, law_of(p.spec), {});
  EXPECT_EQ(j.at("dof").get<std::size_t>(), net.dof);
  EXPECT_EQ(j.at("rattlers").get<std::size_t>(), net.rattlers);
  EXPECT_EQ(j.at("contacts_used").get<std::size_t>(), net.contacts.size());
  ASSERT_EQ(j.at("treatments").size(), 2u);
  EXPECT_EQ(j["treatments"][0]["coulomb"], "keep");
  EXPECT_EQ(j["treatments"][1]["coulomb"], "drop");
  SpectrumSettings six;
  six.modes = 6;
  const Spectrum s = lowest_modes(stiffness_matrix(net, law_of(p.spec), CoulombTreatment::keep), six);
  const auto lowest = j["treatments"][0]["lowest_eigenvalues"].get<std::vector<double>>();
  ASSERT_EQ(lowest.size(), 6u);
  for (std::size_t m = 0; m < 6; ++m) EXPECT_NEAR(lowest[m], s.lowest[m], 1e-11 * s.largest);
  EXPECT_EQ(j["treatments"][0]["negative"].get<std::size_t>(), s.negative);

  std::string err;
  EXPECT_EQ(run_jamana("hessian " + run + " --coulomb sometimes", &err), 2);
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find("--coulomb"), std::string::npos) << err;
  EXPECT_EQ(run_jamana("hessian " + run + " --modes 0", &err), 2);
  EXPECT_NE(err.find("--modes"), std::string::npos) << err;
  std::filesystem::remove_all(dir);
}

}  // namespace
