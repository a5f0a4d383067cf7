// Attitude from LOS pairs: Wahba's problem (method.md eq. 3.10) solved
// exactly by Davenport's q-method, with its quality figures.
#pragma once

#include "fsw/core/capacities.hpp"
#include "fsw/core/status.hpp"
#include "fsw/core/types.hpp"

#include <cstddef>

namespace gpsatt::attitude {

// One observation: the same direction in the body and the reference frame.
struct LosPair {
  Vec3 body = Vec3::UnitZ();  // u, unit, body frame
  Vec3 ref = Vec3::UnitZ();   // s, unit, reference (inertial) frame
  double weight = 1.0;        // > 0; relative, 1/sigma_i^2 up to a common factor
};

// Smallest eigenvalue of the information matrix F = sum w_i (I - u_i u_i^T)
// over its largest, below which the LOS are taken as collinear (two LOS:
// (1 - cos a)/2, about 4 arc-seconds of separation).
constexpr double kMinGeometry = 1e-10;
// Unit vectors are checked to this tolerance on their norm.
constexpr double kUnitTolerance = 1e-6;

struct AttitudeSolution {
  Quat q = Quat::Identity();       // A = R(q) maps reference to body; w >= 0
  Mat3 a = Mat3::Identity();       // the same attitude matrix
  double loss = 0.0;               // sum w_i |u_i - A s_i|^2 (eq. 3.10, weighted)
  double lambda_max = 0.0;         // Davenport's largest eigenvalue (<= sum w)
  double eigen_gap = 0.0;          // (lambda_1 - lambda_2) / sum w: 0 = ambiguous
  double geometry = 0.0;           // lambda_min(F) / lambda_max(F), F as above: 0 = collinear
  Mat3 covariance = Mat3::Zero();  // rad^2, body frame: sigma^2 F^-1 (see README)
  std::size_t n_used = 0;
  int sweeps = 0;  // Jacobi sweeps on K
};

// Solves for the attitude from n pairs (n <= cap::kMaxChannels).
// los_sigma_rad is the angular noise (per axis, perpendicular to the LOS) of a
// LOS of weight 1, used only for the covariance.
// Status: NotReady for n < 2 (no solution), OutOfRange for n over capacity,
// InvalidArgument for a non-unit vector, a weight not finite and > 0 or a
// sigma not finite and >= 0, Singular for collinear LOS, NotConverged if the
// eigen-iteration limit is reached. *out is written only on Ok.
[[nodiscard]] Status solve_wahba(const LosPair* pairs, std::size_t n, double los_sigma_rad,
                                 AttitudeSolution* out);

}  // namespace gpsatt::attitude
