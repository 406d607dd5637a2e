#include "hessian.h"

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/MatOp/SparseSymShiftSolve.h>
#include <Spectra/SymEigsShiftSolver.h>
#include <Spectra/SymEigsSolver.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "contacts.h"

namespace jammap::analysis {
namespace {

using Matrix3 = Eigen::Matrix3d;
using Vector3 = Eigen::Vector3d;
using Local = Eigen::Matrix<double, 12, 12>;
using Triplets = std::vector<Eigen::Triplet<double>>;

Vector3 vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

// [a]×: the matrix of v ↦ a × v.
Matrix3 cross_matrix(const Vector3& a) {
  Matrix3 m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

// Global indices of a contact's local coordinates (Δx_i, θ_i, Δx_j, θ_j); −1 = fixed.
std::array<std::int64_t, 12> local_dofs(const StiffnessNetwork& net, const StiffnessContact& c) {
  std::array<std::int64_t, 12> idx;
  idx.fill(-1);
  for (int a = 0; a < net.dof_per_grain; ++a) idx[a] = net.first_dof[static_cast<std::size_t>(c.i)] + a;
  if (c.j >= 0) {
    for (int a = 0; a < net.dof_per_grain; ++a) idx[6 + a] = net.first_dof[static_cast<std::size_t>(c.j)] + a;
  } else if (c.j == StiffnessContact::kTop && net.plate_dof >= 0) {
    idx[6] = net.plate_dof;  // the plate moves in x and y; z fixed, no rotation
    idx[7] = net.plate_dof + 1;
  }
  return idx;
}

void scatter(const Local& local, const std::array<std::int64_t, 12>& idx, Triplets& out) {
  for (int a = 0; a < 12; ++a) {
    if (idx[a] < 0) continue;
    for (int b = 0; b < 12; ++b) {
      if (idx[b] < 0 || local(a, b) == 0) continue;
      out.emplace_back(static_cast<int>(idx[a]), static_cast<int>(idx[b]), local(a, b));
    }
  }
}

// Δu = G q with q = (Δx_i, θ_i, Δx_j, θ_j).
Eigen::Matrix<double, 3, 12> relative_displacement() {
  Eigen::Matrix<double, 3, 12> g = Eigen::Matrix<double, 3, 12>::Zero();
  g.block<3, 3>(0, 0) = Matrix3::Identity();
  g.block<3, 3>(0, 6) = -Matrix3::Identity();
  return g;
}

Eigen::SparseMatrix<double> assemble(std::size_t dof, const Triplets& t) {
  Eigen::SparseMatrix<double> k(static_cast<Eigen::Index>(dof), static_cast<Eigen::Index>(dof));
  k.setFromTriplets(t.begin(), t.end());  // duplicates are summed
  return k;
}

std::size_t count_negative_pivots(const Eigen::SparseMatrix<double>& k, double shift) {
  Eigen::SparseMatrix<double> id(k.rows(), k.cols());
  id.setIdentity();
  const Eigen::SparseMatrix<double> m = k - shift * id;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(m);
  if (ldlt.info() != Eigen::Success) throw std::runtime_error("LDLT factorisation of K - shift I failed");
  const Eigen::VectorXd d = ldlt.vectorD();
  return static_cast<std::size_t>((d.array() < 0).count());
}

}  // namespace

StiffnessNetwork stiffness_network(const StateRecord& state, const std::vector<ContactRecord>& contacts,
                                   const StiffnessLaw& law, const HessianSettings& settings) {
  StiffnessNetwork net;
  const std::size_t n = state.position.size(), nb = state.bottom_plate.size();
  net.grains = n;
  net.rattler_min_contacts = rattler_min_contacts(settings.rattler_min_contacts, law.mu);
  const Rattlers rattlers = find_rattlers(n, contacts, net.rattler_min_contacts);
  net.rattlers = rattlers.count;
  net.removal_rounds = rattlers.removal_rounds;
  // Without springs nothing couples to rotations: they are left out, not 3N zero modes.
  net.dof_per_grain = law.k_t > 0 ? 6 : 3;
  net.first_dof.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (rattlers.is_rattler[i]) continue;
    net.first_dof[i] = static_cast<std::int64_t>(net.dof);
    net.dof += static_cast<std::size_t>(net.dof_per_grain);
  }
  if (!state.top_plate_reference.empty()) {
    net.plate_dof = static_cast<std::int64_t>(net.dof);
    net.dof += 2;
  }

  const auto is_grain = [&](std::int64_t id) { return id >= 0 && static_cast<std::size_t>(id) < n; };
  const auto position = [&](std::int64_t id) -> Vector3 {
    const auto k = static_cast<std::size_t>(id);
    if (k < n) return vec(state.position[k]);
    if (k < n + nb) return vec(state.bottom_plate[k - n]);
    Vector3 p = vec(state.top_plate_reference[k - n - nb]);
    p.x() += state.top.unwrapped(0, state.box);
    p.y() += state.top.unwrapped(1, state.box);
    return p;
  };
  for (const ContactRecord& r : contacts) {
    std::int64_t a = r.pair[0], b = r.pair[1];
    double sign = 1;  // recorded forces act on pair[0]
    if (!is_grain(a)) {
      std::swap(a, b);
      sign = -1;
    }
    if (!is_grain(a)) continue;  // plate-plate: not a contact of the matrix
    if (rattlers.is_rattler[static_cast<std::size_t>(a)]) continue;
    if (is_grain(b) && rattlers.is_rattler[static_cast<std::size_t>(b)]) continue;
    StiffnessContact c;
    c.i = a;
    const bool plate = !is_grain(b);
    c.j = !plate ? b : (static_cast<std::size_t>(b) < n + nb ? StiffnessContact::kBottom : StiffnessContact::kTop);
    Vector3 d = position(a) - position(b);
    for (int x = 0; x < 2; ++x) d[x] -= state.box[x] * std::round(d[x] / state.box[x]);
    c.distance = d.norm();
    const Vector3 nrm = d / c.distance;
    c.n = {nrm.x(), nrm.y(), nrm.z()};
    // Sized grains (state.diameter): each grain's own radius, the engine's lever arm.
    const bool sized = !state.diameter.empty();
    const auto grain_radius = [&](std::int64_t id) {
      return sized ? 0.5 * state.diameter[static_cast<std::size_t>(id)] : law.grain_radius;
    };
    c.radius_i = grain_radius(a);
    c.radius_j = plate ? law.plate_radius : grain_radius(b);
    c.fn = law.k_n * (c.radius_i + c.radius_j - c.distance);
    for (int x = 0; x < 3; ++x) c.ft[x] = sign * r.tangential_force[x];
    const double fn_cap = law.cap_on_total ? vec(r.normal_force).norm() : c.fn;
    c.coulomb_ratio = law.mu > 0 && fn_cap > 0 ? vec(c.ft).norm() / (law.mu * fn_cap) : 0.0;
    c.at_coulomb_limit = law.mu > 0 && c.coulomb_ratio >= 1 - settings.coulomb_tolerance;
    if (c.at_coulomb_limit) ++net.at_coulomb_limit;
    net.contacts.push_back(c);
  }
  return net;
}

Eigen::SparseMatrix<double> stiffness_matrix(const StiffnessNetwork& net, const StiffnessLaw& law,
                                             CoulombTreatment coulomb) {
  const Eigen::Matrix<double, 3, 12> g = relative_displacement();
  Triplets triplets;
  triplets.reserve(net.contacts.size() * 144);
  for (const StiffnessContact& c : net.contacts) {
    const Vector3 n = vec(c.n);
    const Matrix3 nn = n * n.transpose(), p = Matrix3::Identity() - nn;
    // Normal spring and the prestress (geometric) term: ½ Δuᵀ A Δu.
    const Matrix3 a = law.k_n * nn - (c.fn / c.distance) * p;
    // s = L q = PΔu + R_i n×θ_i + R_j n×θ_j.
    Eigen::Matrix<double, 3, 12> l;
    l << p, c.radius_i * cross_matrix(n), -p, c.radius_j * cross_matrix(n);
    const bool spring = !(coulomb == CoulombTreatment::drop && c.at_coulomb_limit);
    const double kt = spring ? law.k_t : 0.0;
    const Local local = g.transpose() * a * g + kt * l.transpose() * l;
    scatter(local, local_dofs(net, c), triplets);
  }
  return assemble(net.dof, triplets);
}

Eigen::SparseMatrix<double> tangential_frame_rotation(const StiffnessNetwork& net) {
  const Eigen::Matrix<double, 3, 12> g = relative_displacement();
  Triplets triplets;
  for (const StiffnessContact& c : net.contacts) {
    const Vector3 n = vec(c.n), ft = vec(c.ft);
    const Matrix3 p = Matrix3::Identity() - n * n.transpose();
    // The spring follows n: ΔF_i = −(n F_tᵀ/d) Δu; τ = −R n × F_t turns with n:
    // Δτ_i = (R_i/d) [F_t]× PΔu, likewise for j; ΔF_j = −ΔF_i.
    Eigen::Matrix<double, 12, 3> response;
    const Matrix3 force = -(n * ft.transpose()) / c.distance;
    const Matrix3 torque = cross_matrix(ft) * p / c.distance;
    response << force, c.radius_i * torque, -force, c.radius_j * torque;
    const Local local = -response * g;  // stiffness = −∂(generalised force)/∂q
    scatter(local, local_dofs(net, c), triplets);
  }
  return assemble(net.dof, triplets);
}

nlohmann::json Spectrum::to_json() const {
  return {{"lowest_eigenvalues", lowest},
          {"largest_magnitude", largest},
          {"zero_tolerance_absolute", tolerance},
          {"negative", negative},
          {"zero", zero},
          {"positive", positive},
          {"solver", solver},
          {"counts_from", counts_from},
          {"lowest_consistent_with_counts", lowest_consistent_with_counts},
          {"shift", shift},
          {"shift_moves", shift_moves}};
}

Spectrum lowest_modes(const Eigen::SparseMatrix<double>& k, const SpectrumSettings& settings) {
  Spectrum out;
  const Eigen::Index n = k.rows();
  if (n == 0) throw std::runtime_error("the matrix has no degrees of freedom");
  const Eigen::Index modes = std::clamp<Eigen::Index>(settings.modes, 1, n);
  if (settings.dense || modes >= n || n < 20) {
    const Eigen::MatrixXd full(k);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(full, Eigen::EigenvaluesOnly);
    if (solver.info() != Eigen::Success) throw std::runtime_error("dense eigensolver failed");
    const Eigen::VectorXd& values = solver.eigenvalues();  // ascending
    out.largest = std::max(std::abs(values[0]), std::abs(values[n - 1]));
    out.tolerance = settings.zero_tolerance * out.largest;
    for (Eigen::Index m = 0; m < n; ++m) {
      if (m < modes) out.lowest.push_back(values[m]);
      if (values[m] < -out.tolerance)
        ++out.negative;
      else if (values[m] <= out.tolerance)
        ++out.zero;
      else
        ++out.positive;
    }
    out.solver = settings.dense ? "dense (Eigen SelfAdjointEigenSolver)"
                                : "dense (Eigen SelfAdjointEigenSolver; matrix too small for Lanczos)";
    out.counts_from = "full spectrum";
    return out;
  }

  // λ_max in magnitude: sets the scale of the tolerance and the shift.
  {
    Spectra::SparseSymMatProd<double> op(k);
    Spectra::SymEigsSolver<Spectra::SparseSymMatProd<double>> eigs(op, 1, std::min<Eigen::Index>(n, 20));
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestMagn, 1000, 1e-8);
    if (eigs.info() != Spectra::CompInfo::Successful)
      throw std::runtime_error("Lanczos for the largest eigenvalue did not converge");
    out.largest = std::abs(eigs.eigenvalues()[0]);
  }
  out.tolerance = settings.zero_tolerance * out.largest;

  // Counts over the whole spectrum by Sylvester's law of inertia: the negative
  // pivots of LDLᵀ(K − tI) are the eigenvalues below t.
  const std::size_t below_minus = count_negative_pivots(k, -out.tolerance);
  const std::size_t below_plus = count_negative_pivots(k, out.tolerance);
  out.negative = below_minus;
  out.zero = below_plus - below_minus;
  out.positive = static_cast<std::size_t>(n) - below_plus;
  out.counts_from = "inertia of LDLT(K -+ tolerance I)";

  // The lowest modes: shift-invert Lanczos about a shift below the whole spectrum, so
  // that the eigenvalues nearest the shift are the lowest ones. Without negative
  // modes a small negative shift does (K − σI is then regular even with zero modes);
  // with some, the shift moves down by factors of 10 until the inertia says that no
  // eigenvalue lies below it.
  double shift = settings.shift * out.largest;
  out.shift_moves = 0;
  if (out.negative > 0) {
    while (count_negative_pivots(k, shift) > 0 && shift > -10 * out.largest) {
      shift *= 10;
      ++out.shift_moves;
    }
  }
  out.shift = shift;
  Spectra::SparseSymShiftSolve<double> op(k);
  const Eigen::Index ncv = std::min<Eigen::Index>(n, std::max<Eigen::Index>(2 * modes + 1, 40));
  Spectra::SymEigsShiftSolver<Spectra::SparseSymShiftSolve<double>> eigs(op, modes, ncv, shift);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, 10000, 1e-10, Spectra::SortRule::SmallestAlge);
  if (eigs.info() != Spectra::CompInfo::Successful) throw std::runtime_error("shift-invert Lanczos did not converge");
  const Eigen::VectorXd values = eigs.eigenvalues();
  out.lowest.assign(values.data(), values.data() + values.size());
  std::sort(out.lowest.begin(), out.lowest.end());
  out.solver = "Spectra SymEigsShiftSolver (shift-invert Lanczos)";
  std::size_t found_negative = 0, found_zero = 0;
  bool found_positive = false;
  for (const double v : out.lowest) {
    if (v < -out.tolerance)
      ++found_negative;
    else if (v <= out.tolerance)
      ++found_zero;
    else
      found_positive = true;
  }
  out.lowest_consistent_with_counts = found_negative <= out.negative && found_zero <= out.zero &&
                                      (!found_positive || (found_negative == out.negative && found_zero == out.zero));
  return out;
}

}  // namespace jammap::analysis
