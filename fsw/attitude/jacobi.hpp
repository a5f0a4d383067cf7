// Cyclic Jacobi eigen-decomposition of a small symmetric matrix, bounded.
// Internal to the attitude unit (the 4 x 4 Davenport matrix, the 3 x 3
// information matrix).
#pragma once

#include "fsw/core/status.hpp"
#include "fsw/core/types.hpp"

namespace gpsatt::attitude {

constexpr int kMaxJacobiSweeps = 30;  // 4 x 4 converges in about 6

// On return a holds the eigenvalues on its diagonal (the off-diagonal norm
// below 1e-17 of the matrix norm) and v the eigenvectors as columns:
// a_in = v diag(a) v^T, unsorted. Status::NotConverged after kMaxJacobiSweeps sweeps.
// *sweeps_used (if not null) is the number of sweeps run.
template <int N>
[[nodiscard]] Status jacobi_eigen(Mat<N, N>* a, Mat<N, N>* v, int* sweeps_used);

}  // namespace gpsatt::attitude
