#include "fsw/attitude/jacobi.hpp"

#include <cmath>

namespace gpsatt::attitude {

namespace {

// An off-diagonal element below this fraction of the norm is set to zero:
// it keeps the rotation's tau finite and ends the iteration.
constexpr double kNegligible = 1e-20;
// Converged when the off-diagonal norm is below this fraction of the norm.
constexpr double kTolerance = 1e-17;

template <int N>
double off_diagonal_norm2(const Mat<N, N>& a) {
  double s = 0.0;
  for (int p = 0; p < N; ++p) {
    for (int q = 0; q < N; ++q) {
      if (p != q) {
        s += a(p, q) * a(p, q);
      }
    }
  }
  return s;
}

// One Jacobi rotation in the (p, q) plane that zeroes a(p, q).
template <int N>
void rotate(Mat<N, N>* a_ptr, Mat<N, N>* v_ptr, int p, int q) {
  Mat<N, N>& a = *a_ptr;
  Mat<N, N>& v = *v_ptr;
  const double apq = a(p, q);
  const double tau = (a(q, q) - a(p, p)) / (2.0 * apq);
  const double t = (tau >= 0.0 ? 1.0 : -1.0) / (std::fabs(tau) + std::sqrt(1.0 + tau * tau));
  const double c = 1.0 / std::sqrt(1.0 + t * t);
  const double s = t * c;
  for (int k = 0; k < N; ++k) {  // a <- a J (columns p and q)
    const double akp = a(k, p);
    const double akq = a(k, q);
    a(k, p) = c * akp - s * akq;
    a(k, q) = s * akp + c * akq;
  }
  for (int k = 0; k < N; ++k) {  // a <- J^T a (rows p and q)
    const double apk = a(p, k);
    const double aqk = a(q, k);
    a(p, k) = c * apk - s * aqk;
    a(q, k) = s * apk + c * aqk;
  }
  a(p, q) = 0.0;
  a(q, p) = 0.0;
  for (int k = 0; k < N; ++k) {  // v <- v J
    const double vkp = v(k, p);
    const double vkq = v(k, q);
    v(k, p) = c * vkp - s * vkq;
    v(k, q) = s * vkp + c * vkq;
  }
}

}  // namespace

template <int N>
Status jacobi_eigen(Mat<N, N>* a_ptr, Mat<N, N>* v_ptr, int* sweeps_used) {
  if (a_ptr == nullptr || v_ptr == nullptr) {
    return Status::InvalidArgument;
  }
  Mat<N, N>& a = *a_ptr;
  v_ptr->setIdentity();
  const double norm2 = a.squaredNorm();
  if (sweeps_used != nullptr) {
    *sweeps_used = 0;
  }
  if (!(norm2 > 0.0)) {
    return std::isfinite(norm2) ? Status::Ok : Status::NotFinite;  // zero: diagonal already
  }
  if (!std::isfinite(norm2)) {
    return Status::NotFinite;
  }
  const double negligible = kNegligible * std::sqrt(norm2);
  for (int sweep = 0; sweep < kMaxJacobiSweeps; ++sweep) {
    if (off_diagonal_norm2(a) <= kTolerance * kTolerance * norm2) {
      return Status::Ok;
    }
    if (sweeps_used != nullptr) {
      *sweeps_used = sweep + 1;
    }
    for (int p = 0; p < N - 1; ++p) {
      for (int q = p + 1; q < N; ++q) {
        if (std::fabs(a(p, q)) <= negligible) {
          a(p, q) = 0.0;
          a(q, p) = 0.0;
        } else {
          rotate<N>(a_ptr, v_ptr, p, q);
        }
      }
    }
  }
  return off_diagonal_norm2(a) <= kTolerance * kTolerance * norm2 ? Status::Ok
                                                                  : Status::NotConverged;
}

template Status jacobi_eigen<3>(Mat<3, 3>*, Mat<3, 3>*, int*);
template Status jacobi_eigen<4>(Mat<4, 4>*, Mat<4, 4>*, int*);

}  // namespace gpsatt::attitude
