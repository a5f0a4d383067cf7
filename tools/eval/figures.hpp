// The performance figures of docs/method.md section 7, as pure functions.
// Independent of fsw/: this is the check on the flight code, so it shares
// none of its math. Units: radians in, radians out (the report converts).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <vector>

namespace gpsatt::eval {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToArcmin = 10800.0 / kPi;

// Mean misalignment (eq. 5.4) and mean distortion (eq. 5.5 as restated in
// method.md section 7) of a sample of LOS pairs, body frame, radians.
struct FieldFigures {
  Eigen::Vector3d misalignment = Eigen::Vector3d::Zero();  // dtheta_bar
  Eigen::Vector3d distortion = Eigen::Vector3d::Zero();    // sqrt(diag Psi)
  std::size_t samples = 0;
};

// u_true[p] = A_true s, u_hat[p] the processed LOS; du = u_hat - u_true.
//   dtheta_bar = < I - u u^T >^-1 < u x du >        (u = u_true)
//   r_p = u x du - (I - u u^T) dtheta_bar,  Psi = < r r^T >,  D = sqrt(diag Psi)
// < > is the plain mean over the sample (1/N). Returns nothing when the
// sample is empty or its directions do not span the field (< I - u u^T >
// not invertible: all LOS parallel).
std::optional<FieldFigures> field_figures(const std::vector<Eigen::Vector3d>& u_true,
                                          const std::vector<Eigen::Vector3d>& u_hat);

// Angle between two directions (need not be unit), in [0, pi]; atan2 form,
// accurate for small angles.
double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

// Attitude error: the rotation angle of A_hat A_true^T, in [0, pi], with
// A = R(q) (scalar-first quaternions, Eigen's toRotationMatrix; need not be
// normalised, must be non-zero).
double attitude_error_angle(const Eigen::Quaterniond& q_hat, const Eigen::Quaterniond& q_true);
// The rotation vector (angle times axis, body frame) of A_hat A_true^T.
Eigen::Vector3d attitude_error_vector(const Eigen::Quaterniond& q_hat,
                                      const Eigen::Quaterniond& q_true);

// Azimuthal stereographic projection (method.md eq. 5.6) of a unit vector.
Eigen::Vector2d stereographic(const Eigen::Vector3d& u);

// Percentile p in [0, 1] with linear interpolation between order statistics:
// sorted x_0 <= ... <= x_{n-1}, h = (n - 1) p, i = floor(h),
// value = x_i + (h - i) (x_{i+1} - x_i) (x_{n-1} when i = n - 1).
// (numpy's default "linear" method.) Nothing for an empty sample.
std::optional<double> percentile(std::vector<double> values, double p);

struct Distribution {
  double p50 = 0.0, p80 = 0.0, p95 = 0.0;
  double rms = 0.0;  // sqrt(mean x^2)
  double mean = 0.0;
  double max = 0.0;
  std::size_t count = 0;
};
std::optional<Distribution> distribution(const std::vector<double>& values);

struct MeanStd {
  double mean = 0.0;
  double std = 0.0;  // population standard deviation, sqrt(mean (x - mean)^2)
  std::size_t count = 0;
};
std::optional<MeanStd> mean_std(const std::vector<double>& values);

}  // namespace gpsatt::eval
