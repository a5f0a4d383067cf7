#include "fsw/attitude/attitude.hpp"

#include "fsw/attitude/jacobi.hpp"

#include <cmath>

namespace gpsatt::attitude {

namespace {

bool finite3(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

bool is_unit(const Vec3& v) {
  return finite3(v) && std::fabs(v.norm() - 1.0) <= kUnitTolerance;
}

Status check_inputs(const LosPair* pairs, std::size_t n, double sigma) {
  if (n > cap::kMaxChannels) {
    return Status::OutOfRange;
  }
  if (n < 2) {
    return Status::NotReady;
  }
  if (pairs == nullptr || !std::isfinite(sigma) || sigma < 0.0) {
    return Status::InvalidArgument;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double w = pairs[i].weight;
    if (!is_unit(pairs[i].body) || !is_unit(pairs[i].ref) || !std::isfinite(w) || w <= 0.0) {
      return Status::InvalidArgument;
    }
  }
  return Status::Ok;
}

}  // namespace

Status solve_wahba(const LosPair* pairs, std::size_t n, double los_sigma_rad,
                   AttitudeSolution* out) {
  if (out == nullptr) {
    return Status::InvalidArgument;
  }
  const Status input = check_inputs(pairs, n, los_sigma_rad);
  if (input != Status::Ok) {
    return input;
  }

  // Attitude profile matrix and information matrix.
  Mat3 b = Mat3::Zero();
  Mat3 f = Mat3::Zero();
  double w_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 u = pairs[i].body.normalized();
    const Vec3 s = pairs[i].ref.normalized();
    const double w = pairs[i].weight;
    b += w * u * s.transpose();
    f += w * (Mat3::Identity() - u * u.transpose());
    w_sum += w;
  }

  // Collinearity: F loses rank along the common direction.
  Mat3 f_eig = f;
  Mat3 f_vec;
  if (jacobi_eigen<3>(&f_eig, &f_vec, nullptr) != Status::Ok) {
    return Status::NotConverged;
  }
  const Vec3 f_lambda = f_eig.diagonal();
  const double f_max = f_lambda.maxCoeff();
  const double f_min = f_lambda.minCoeff();
  if (!(f_max > 0.0) || f_min <= kMinGeometry * f_max) {
    return Status::Singular;
  }

  // Davenport's K for the Hamilton quaternion x = (v, w) of A = R(q):
  // tr(A B^T) = x^T K x with K = [[B + B^T - tr(B) I, -z], [-z^T, tr(B)]],
  // z = (B23 - B32, B31 - B13, B12 - B21).
  const double sigma = b.trace();
  const Vec3 z(b(1, 2) - b(2, 1), b(2, 0) - b(0, 2), b(0, 1) - b(1, 0));
  Mat4 k;
  k.topLeftCorner<3, 3>() = b + b.transpose() - sigma * Mat3::Identity();
  k.topRightCorner<3, 1>() = -z;
  k.bottomLeftCorner<1, 3>() = -z.transpose();
  k(3, 3) = sigma;

  Mat4 k_eig = k;
  Mat4 k_vec;
  int sweeps = 0;
  if (jacobi_eigen<4>(&k_eig, &k_vec, &sweeps) != Status::Ok) {
    return Status::NotConverged;
  }
  int best = 0;
  for (int i = 1; i < 4; ++i) {
    if (k_eig(i, i) > k_eig(best, best)) {
      best = i;
    }
  }
  double second = -1e300;
  for (int i = 0; i < 4; ++i) {
    if (i != best && k_eig(i, i) > second) {
      second = k_eig(i, i);
    }
  }
  Vec4 x = k_vec.col(best);
  x.normalize();
  if (x(3) < 0.0) {
    x = -x;
  }
  const Quat q(x(3), x(0), x(1), x(2));
  const Mat3 a = q.toRotationMatrix();

  double loss = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    loss += pairs[i].weight * (pairs[i].body.normalized() - a * pairs[i].ref.normalized())
                                  .squaredNorm();
  }

  // Covariance of the small body-frame rotation error: sigma^2 F^-1, from F's
  // eigen-decomposition (F is symmetric positive definite here).
  const Vec3 inv_lambda(1.0 / f_lambda(0), 1.0 / f_lambda(1), 1.0 / f_lambda(2));
  const Mat3 f_inv = f_vec * inv_lambda.asDiagonal() * f_vec.transpose();

  out->q = q;
  out->a = a;
  out->loss = loss;
  out->lambda_max = k_eig(best, best);
  out->eigen_gap = (k_eig(best, best) - second) / w_sum;
  out->geometry = f_min / f_max;
  out->covariance = los_sigma_rad * los_sigma_rad * f_inv;
  out->n_used = n;
  out->sweeps = sweeps;
  return Status::Ok;
}

}  // namespace gpsatt::attitude
