#include "sim/legendre.hpp"

#include <cmath>

namespace gpsatt::sim {

NormalizedLegendre::NormalizedLegendre(int max_degree)
    : nmax_(max_degree),
      p_(static_cast<std::size_t>(index(max_degree, max_degree) + 1), 0.0),
      a_(p_.size(), 0.0),
      b_(p_.size(), 0.0) {
  for (int m = 0; m <= nmax_; ++m) {
    for (int n = m + 2; n <= nmax_; ++n) {
      const double nn = n, mm = m;
      const auto i = static_cast<std::size_t>(index(n, m));
      a_[i] = std::sqrt((2.0 * nn - 1.0) * (2.0 * nn + 1.0) / ((nn - mm) * (nn + mm)));
      b_[i] = std::sqrt((2.0 * nn + 1.0) * (nn + mm - 1.0) * (nn - mm - 1.0) /
                        ((nn - mm) * (nn + mm) * (2.0 * nn - 3.0)));
    }
  }
}

void NormalizedLegendre::evaluate(double theta) {
  const double t = std::cos(theta);
  const double u = std::sin(theta);
  p_[0] = 1.0;
  // Sectoral terms: Pbar_11 = sqrt(3) u, Pbar_mm = sqrt((2m+1)/(2m)) u Pbar_{m-1,m-1}.
  for (int m = 1; m <= nmax_; ++m) {
    const double f = (m == 1) ? std::sqrt(3.0) : std::sqrt((2.0 * m + 1.0) / (2.0 * m));
    p_[static_cast<std::size_t>(index(m, m))] =
        f * u * p_[static_cast<std::size_t>(index(m - 1, m - 1))];
  }
  for (int m = 0; m <= nmax_; ++m) {
    if (m + 1 <= nmax_) {
      p_[static_cast<std::size_t>(index(m + 1, m))] =
          std::sqrt(2.0 * m + 3.0) * t * p_[static_cast<std::size_t>(index(m, m))];
    }
    for (int n = m + 2; n <= nmax_; ++n) {
      const auto i = static_cast<std::size_t>(index(n, m));
      p_[i] = a_[i] * t * p_[static_cast<std::size_t>(index(n - 1, m))] -
              b_[i] * p_[static_cast<std::size_t>(index(n - 2, m))];
    }
  }
}

}  // namespace gpsatt::sim
