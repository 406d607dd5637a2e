// The response of a jammed state to a rotating perturbation (docs/physics.md §6.2, the
// paper's Figs. 4–6): the applied stress is (σ + δσ cos θ, δσ sin θ), θ turning from
// 0 at t_hold over `period`. δr(θ) is the top plate's displacement from the position
// it has under σ alone, so a linear, isotropic, elastic response is a circle of radius
// δσ l_z / G centred on δr = 0, and restored flow is an open path.
#pragma once

#include <array>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace jammap::analysis {

// protocol.type "rotate" as stored in the run's scene (docs/scene.md).
struct RotateProtocol {
  double sigma = 0;        // σ, m/(D τ²)
  double delta_sigma = 0;  // δσ
  double t_hold = 0;       // τ: θ = 0 until then
  double period = 0;       // τ per turn
  double turns = 1;
  double t_on = 0;  // τ: δσ fully on from here (t_settle + t_ramp), <= t_hold
};

// Where δr = 0 is: the plate position under σ alone.
enum class ResponseReference {
  center,  // centre of the least-squares fit r(θ) = r₀ + A (cos θ, sin θ) + v θ/2π (default)
  start,   // the plate position at t = 0 (valid only if the run starts settled under σ)
};

// Defaults are argued in docs/analysis.md; all are flags of `jamana response`.
struct ResponseOptions {
  ResponseReference reference = ResponseReference::center;
  double gap_tolerance = 0.1;       // closed iff every turn's gap < this × ⟨|δr|⟩
  double min_rows_per_turn = 64;    // series rows per turn below this: refuse the run
  std::size_t points_per_turn = 256;  // output path samples per turn
  // τ: 0 = raw path. Otherwise the path is the fit plus its residual low-passed by a
  // triangular kernel of this half-width in time (two passes of a moving average this
  // long), which removes plate ringing of period ≲ smooth/2 while keeping the slow
  // anisotropy. Rows at constant stress before t_hold (after t_on) and after the turns
  // extend the kernel past the path's ends; where they do not reach, a local linear
  // fit keeps the end points unbiased (noisier, though: see smooth_support).
  double smooth = 0;

  nlohmann::json to_json() const;
};

struct ResponseResult {
  RotateProtocol protocol;
  double gap_between_plates = 0;  // l_z, D
  int complete_turns = 0;         // turns analysed (whole turns inside the series)
  bool protocol_complete = false;  // the series reaches t_hold + turns·period
  double rows_per_turn = 0;
  ResponseReference reference = ResponseReference::center;
  std::array<double, 2> reference_position{0, 0};  // r₀, D (run-file plate coordinates)
  std::array<double, 2> start_position{0, 0};      // r(t = 0)
  std::array<double, 2> fit_center{0, 0};          // r₀ of the least-squares fit
  double start_offset = 0;  // |r(0) − fit centre| / ⟨|δr|⟩: ≫ 0 when the run did not start settled under σ

  double mean_radius = 0;  // ⟨|δr|⟩_θ over the complete turns, D
  double max_abs_xi = 0;   // max_θ |ξ(θ)|
  double rms_xi = 0;       // sqrt⟨ξ²⟩_θ

  std::vector<double> gaps;  // per turn: |r(2π(k+1)) − r(2πk)| / ⟨|δr|⟩
  double max_gap = 0;
  bool closed = false;
  std::array<double, 2> drift_per_turn{0, 0};  // v of the fit, D per turn
  // With smooth > 0: how much of the kernel's half-width had data beyond the start and
  // the end of the path (1 = all; less and the end points, hence the gaps, are noisier).
  std::array<double, 2> smooth_support{0, 0};
  double residual_rms = 0;  // rms distance (raw path) of the path from the fit / ⟨|δr|⟩: ringing and nonlinearity

  // Linear fit r − r₀ = A (cos θ, sin θ): an ellipse with semi-axes the singular values of A.
  std::array<double, 4> compliance_matrix{0, 0, 0, 0};  // A / δσ, row-major, D per unit stress
  double semi_major = 0, semi_minor = 0;  // D
  double major_axis_angle = 0;            // rad, direction of the major axis in (−π/2, π/2]
  double phase_lag = 0;                   // rad: the response direction trails θ by this (rotation part of A)

  double strain = 0;          // ε = ⟨|δr|⟩ / l_z
  double modulus = 0;         // G = δσ / ε
  double modulus_spread = 0;  // standard deviation over θ of δσ l_z / |δr(θ)|
  std::vector<double> modulus_per_turn;
  double modulus_turn_spread = 0;  // standard deviation of modulus_per_turn (0 for one turn)

  // The path, decimated to points_per_turn per turn, linearly interpolated in time.
  std::vector<double> theta, dx, dy, xi;

  nlohmann::json to_json() const;
};

// time: τ, increasing; position: unwrapped top-plate displacement, D; gap: l_z, D.
// Throws InputError (without a file name) when the series cannot answer: less than one
// complete turn, fewer than min_rows_per_turn rows per turn, or no displacement.
ResponseResult analyse_response(const std::vector<double>& time, const std::vector<std::array<double, 2>>& position,
                                const RotateProtocol& protocol, double gap, const ResponseOptions& options);

std::string reference_name(ResponseReference reference);

}  // namespace jammap::analysis
