#include "tools/eval/figures.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace gpsatt::eval {

std::optional<FieldFigures> field_figures(const std::vector<Eigen::Vector3d>& u_true,
                                          const std::vector<Eigen::Vector3d>& u_hat) {
  const std::size_t n = std::min(u_true.size(), u_hat.size());
  if (n == 0)
    return std::nullopt;
  const double inv_n = 1.0 / static_cast<double>(n);

  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (std::size_t p = 0; p < n; ++p) {
    const Eigen::Vector3d& u = u_true[p];
    const Eigen::Vector3d du = u_hat[p] - u;
    m += (Eigen::Matrix3d::Identity() - u * u.transpose()) * inv_n;
    b += u.cross(du) * inv_n;
  }
  // < I - u u^T > is symmetric, positive semi-definite, singular only when
  // every LOS is parallel; refuse a condition worse than 1e-9.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
  const double lo = eig.eigenvalues()(0);
  const double hi = eig.eigenvalues()(2);
  if (!(hi > 0.0) || !(lo > 1e-9 * hi))
    return std::nullopt;

  FieldFigures f;
  f.samples = n;
  f.misalignment = m.ldlt().solve(b);
  Eigen::Vector3d psi_diag = Eigen::Vector3d::Zero();
  for (std::size_t p = 0; p < n; ++p) {
    const Eigen::Vector3d& u = u_true[p];
    const Eigen::Vector3d du = u_hat[p] - u;
    const Eigen::Vector3d r =
        u.cross(du) - (Eigen::Matrix3d::Identity() - u * u.transpose()) * f.misalignment;
    psi_diag += r.cwiseProduct(r) * inv_n;
  }
  f.distortion = psi_diag.cwiseSqrt();
  return f;
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

namespace {
Eigen::Quaterniond error_quaternion(const Eigen::Quaterniond& q_hat,
                                    const Eigen::Quaterniond& q_true) {
  // R(q_hat) R(q_true)^T = R(q_hat q_true*), Hamilton product.
  Eigen::Quaterniond e = q_hat.normalized() * q_true.normalized().conjugate();
  if (e.w() < 0.0)
    e.coeffs() = -e.coeffs();  // the shorter of the two equal rotations
  return e;
}
}  // namespace

double attitude_error_angle(const Eigen::Quaterniond& q_hat, const Eigen::Quaterniond& q_true) {
  const Eigen::Quaterniond e = error_quaternion(q_hat, q_true);
  return 2.0 * std::atan2(e.vec().norm(), e.w());
}

Eigen::Vector3d attitude_error_vector(const Eigen::Quaterniond& q_hat,
                                      const Eigen::Quaterniond& q_true) {
  const Eigen::Quaterniond e = error_quaternion(q_hat, q_true);
  const double s = e.vec().norm();
  if (s == 0.0)
    return Eigen::Vector3d::Zero();
  return e.vec() * (2.0 * std::atan2(s, e.w()) / s);
}

Eigen::Vector2d stereographic(const Eigen::Vector3d& u) {
  return Eigen::Vector2d(u.x(), u.y()) * (2.0 / (1.0 + u.z()));
}

std::optional<double> percentile(std::vector<double> values, double p) {
  if (values.empty())
    return std::nullopt;
  std::sort(values.begin(), values.end());
  const double pc = std::clamp(p, 0.0, 1.0);
  const double h = static_cast<double>(values.size() - 1) * pc;
  const std::size_t i = static_cast<std::size_t>(std::floor(h));
  if (i + 1 >= values.size())
    return values.back();
  return values[i] + (h - static_cast<double>(i)) * (values[i + 1] - values[i]);
}

std::optional<Distribution> distribution(const std::vector<double>& values) {
  if (values.empty())
    return std::nullopt;
  Distribution d;
  d.count = values.size();
  d.max = values.front();
  d.p50 = *percentile(values, 0.50);
  d.p80 = *percentile(values, 0.80);
  d.p95 = *percentile(values, 0.95);
  double sum = 0.0;
  double sum2 = 0.0;
  for (double v : values) {
    sum += v;
    sum2 += v * v;
    d.max = std::max(d.max, v);
  }
  d.mean = sum / static_cast<double>(values.size());
  d.rms = std::sqrt(sum2 / static_cast<double>(values.size()));
  return d;
}

std::optional<MeanStd> mean_std(const std::vector<double>& values) {
  if (values.empty())
    return std::nullopt;
  MeanStd m;
  m.count = values.size();
  double sum = 0.0;
  for (double v : values)
    sum += v;
  m.mean = sum / static_cast<double>(values.size());
  double var = 0.0;
  for (double v : values)
    var += (v - m.mean) * (v - m.mean);
  m.std = std::sqrt(var / static_cast<double>(values.size()));
  return m;
}

}  // namespace gpsatt::eval
