#include "fsw/attitude/attitude.hpp"

#include "fsw/core/finite.hpp"

#include "fsw/attitude/jacobi.hpp"

#include <cmath>

namespace gpsatt::attitude {

namespace {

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

// Attitude profile matrix B = sum w u s^T and information matrix
// F = sum w (I - u u^T).
void accumulate(const LosPair* pairs, std::size_t n, Mat3* b, Mat3* f, double* w_sum) {
  b->setZero();
  f->setZero();
  *w_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 u = pairs[i].body.normalized();
    const Vec3 s = pairs[i].ref.normalized();
    const double w = pairs[i].weight;
    *b += w * u * s.transpose();
    *f += w * (Mat3::Identity() - u * u.transpose());
    *w_sum += w;
  }
}

// Geometry figure and F^-1 from F's eigen-decomposition; Singular when the
// LOS are collinear (F loses rank along the common direction).
Status information(const Mat3& f, double* geometry, Mat3* f_inv) {
  Mat3 f_eig = f;
  Mat3 f_vec;
  if (jacobi_eigen<3>(&f_eig, &f_vec, nullptr) != Status::Ok) {
    return Status::NotConverged;
  }
  const Vec3 lambda = f_eig.diagonal();
  const double f_max = lambda.maxCoeff();
  const double f_min = lambda.minCoeff();
  if (!(f_max > 0.0) || f_min <= kMinGeometry * f_max) {
    return Status::Singular;
  }
  *geometry = f_min / f_max;
  const Vec3 inv_lambda(1.0 / lambda(0), 1.0 / lambda(1), 1.0 / lambda(2));
  *f_inv = f_vec * inv_lambda.asDiagonal() * f_vec.transpose();
  return Status::Ok;
}

// Davenport's K for the Hamilton quaternion x = (v, w) of A = R(q):
// tr(A B^T) = x^T K x with K = [[B + B^T - tr(B) I, -z], [-z^T, tr(B)]],
// z = (B23 - B32, B31 - B13, B12 - B21). The optimum is K's dominant
// eigenvector.
Status davenport(const Mat3& b, Quat* q, double* lambda_max, double* lambda_second, int* sweeps) {
  const double sigma = b.trace();
  const Vec3 z(b(1, 2) - b(2, 1), b(2, 0) - b(0, 2), b(0, 1) - b(1, 0));
  Mat4 k;
  k.topLeftCorner<3, 3>() = b + b.transpose() - sigma * Mat3::Identity();
  k.topRightCorner<3, 1>() = -z;
  k.bottomLeftCorner<1, 3>() = -z.transpose();
  k(3, 3) = sigma;
  Mat4 k_vec;
  if (jacobi_eigen<4>(&k, &k_vec, sweeps) != Status::Ok) {
    return Status::NotConverged;
  }
  int best = 0;
  for (int i = 1; i < 4; ++i) {
    if (k(i, i) > k(best, best)) {
      best = i;
    }
  }
  int second = best == 0 ? 1 : 0;
  for (int i = 0; i < 4; ++i) {
    if (i != best && k(i, i) > k(second, second)) {
      second = i;
    }
  }
  Vec4 x = k_vec.col(best);
  x.normalize();
  if (x(3) < 0.0) {
    x = -x;
  }
  *q = Quat(x(3), x(0), x(1), x(2));
  *lambda_max = k(best, best);
  *lambda_second = k(second, second);
  return Status::Ok;
}

double loss_of(const LosPair* pairs, std::size_t n, const Mat3& a) {
  double loss = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    loss += pairs[i].weight *
            (pairs[i].body.normalized() - a * pairs[i].ref.normalized()).squaredNorm();
  }
  return loss;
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
  Mat3 b;
  Mat3 f;
  double w_sum = 0.0;
  accumulate(pairs, n, &b, &f, &w_sum);
  double geometry = 0.0;
  Mat3 f_inv;
  const Status info = information(f, &geometry, &f_inv);
  if (info != Status::Ok) {
    return info;
  }
  Quat q;
  double lambda_max = 0.0;
  double lambda_second = 0.0;
  int sweeps = 0;
  const Status eig = davenport(b, &q, &lambda_max, &lambda_second, &sweeps);
  if (eig != Status::Ok) {
    return eig;
  }
  out->q = q;
  out->a = q.toRotationMatrix();
  out->loss = loss_of(pairs, n, out->a);
  out->lambda_max = lambda_max;
  out->eigen_gap = (lambda_max - lambda_second) / w_sum;
  out->geometry = geometry;
  out->covariance = los_sigma_rad * los_sigma_rad * f_inv;
  out->n_used = n;
  out->sweeps = sweeps;
  return Status::Ok;
}

}  // namespace gpsatt::attitude
