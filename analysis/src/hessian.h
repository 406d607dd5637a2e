// The stiffness matrix (Hessian) of a jammed state with rotations and tangential
// springs, after Somfai et al. (PRE 75, 020301, 2007); docs/physics.md §6.3.
//
// Degrees of freedom: 3 translations and 3 rotations per grain that is not a rattler
// (translations only without tangential springs), then the top plate's x and y (it moves rigidly at fixed height). The
// bottom plate is fixed. Per contact, with Δu = Δx_i − Δx_j, n from j to i, d the centre distance, P = 1 − n nᵀ and
// lever arms R_i, R_j (the engine's: radii at contact distance),
//
//   E_c = ½ k_n (n·Δu)² − ½ (f_n/d) |PΔu|² + ½ k_t |s|²,   s = PΔu − (R_i θ_i + R_j θ_j) × n,
//
// f_n = k_n δ the elastic normal force. Plate spheres do not rotate (θ_j = 0) and move
// with the plate (top) or not at all (bottom). The applied stress is a constant force
// on the plate: it adds nothing to the Hessian. docs/analysis.md has the derivation.
#pragma once

#include <Eigen/SparseCore>
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "state_record.h"

namespace jammap::analysis {

// The contact law's static stiffnesses, from the run's scene.
struct StiffnessLaw {
  double k_n = 2e5;
  double k_t = 2e5 * 2.0 / 7.0;
  double mu = 0.8;
  bool cap_on_total = true;  // the engine's Coulomb cap: total |F_n| (true) or k_n δ
  double grain_radius = 0.5, plate_radius = 0.5;  // grain_radius: monodisperse states only (else state.diameter)
};

// Contacts at the Coulomb limit either keep their tangential spring or lose it.
enum class CoulombTreatment { keep, drop };

struct HessianSettings {
  int rattler_min_contacts = 0;     // 0: as `jamana contacts` (2 with friction, 4 without)
  double coulomb_tolerance = 1e-6;  // at the limit if |F_t| ≥ (1 − tol) μ F_n
};

// One contact in the matrix. Partner index: a grain id, or kBottom / kTop.
struct StiffnessContact {
  static constexpr std::int64_t kBottom = -1, kTop = -2;
  std::int64_t i = 0, j = 0;
  std::array<double, 3> n{};   // unit vector from j to i
  double distance = 1;         // centre distance d
  double fn = 0;               // elastic normal force k_n δ
  std::array<double, 3> ft{};  // tangential force on i, as recorded
  double radius_i = 0.5, radius_j = 0.5;
  double coulomb_ratio = 0;  // |F_t| / (μ F_n), F_n as the engine caps it; 0 without friction
  bool at_coulomb_limit = false;
};

// The contact network reduced to the degrees of freedom of the matrix.
struct StiffnessNetwork {
  int dof_per_grain = 6;                // 3 translations + 3 rotations; 3 when k_t = 0 (no rotations)
  std::vector<std::int64_t> first_dof;  // per grain: its first dof (x, y, z[, θx, θy, θz]), −1 for a rattler
  std::int64_t plate_dof = -1;          // the top plate's x (y follows), −1 without a top plate
  std::size_t dof = 0;
  std::vector<StiffnessContact> contacts;  // those between non-rattlers (and plates)
  std::size_t grains = 0, rattlers = 0, removal_rounds = 0, at_coulomb_limit = 0;
  int rattler_min_contacts = 0;
};

StiffnessNetwork stiffness_network(const StateRecord& state, const std::vector<ContactRecord>& contacts,
                                   const StiffnessLaw& law, const HessianSettings& settings);

// The symmetric stiffness matrix K (full storage, both triangles).
Eigen::SparseMatrix<double> stiffness_matrix(const StiffnessNetwork& net, const StiffnessLaw& law,
                                             CoulombTreatment coulomb);

// What the engine's linear response adds to K: the engine turns the stored spring
// (hence F_t) with the contact normal, which gives terms of order |F_t|/d that are not
// the Hessian of any energy (not symmetric). −∂(forces, torques)/∂(x, θ) of the
// engine for a quasi-static increment of a state with springs below the limit is
// K + tangential_frame_rotation(net). Not part of the Hessian; used by the tests and
// for the size of what the energy leaves out.
Eigen::SparseMatrix<double> tangential_frame_rotation(const StiffnessNetwork& net);

struct SpectrumSettings {
  int modes = 20;                 // lowest eigenvalues to report
  double zero_tolerance = 1e-10;  // |λ| ≤ tol·λ_max is a zero mode
  double shift = -1e-6;           // shift-invert shift, relative to λ_max
  bool dense = false;             // all eigenvalues by a dense solver instead of Lanczos
};

struct Spectrum {
  std::vector<double> lowest;  // ascending
  double largest = 0;          // λ_max
  double tolerance = 0;        // absolute: zero_tolerance · λ_max
  std::size_t negative = 0, zero = 0, positive = 0;
  std::string solver, counts_from;
  // Lanczos only: the negative/zero counts among `lowest` agree with the inertia. A
  // degenerate cluster (many exact zero modes) can be resolved only partly by Lanczos;
  // then this is false and `lowest` skips members of the cluster.
  bool lowest_consistent_with_counts = true;
  double shift = 0;     // absolute shift of the shift-invert (Lanczos only)
  int shift_moves = 0;  // times the shift was moved down past negative eigenvalues
  nlohmann::json to_json() const;
};

// Lowest modes by shift-invert Lanczos (Spectra) or, when settings.dense, by a dense
// solver. Counts come from Sylvester's inertia of LDLᵀ factorisations of K ± tol·I
// (the whole spectrum, not only the lowest modes) or from the dense spectrum.
// Throws std::runtime_error if a solver fails.
Spectrum lowest_modes(const Eigen::SparseMatrix<double>& k, const SpectrumSettings& settings);

}  // namespace jammap::analysis
