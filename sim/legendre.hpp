// Fully normalised associated Legendre functions (geodesy's 4-pi
// normalisation, no Condon-Shortley phase):
//   Pbar_nm(x) = sqrt((2 - delta_m0) (2n + 1) (n - m)! / (n + m)!) P_nm(x),
// so that the mean over the sphere of (Pbar_nm(cos theta) cos m phi)^2 is 1.
// Computed by the standard stable forward column recursion (sectoral seeds,
// then increasing degree at fixed order), a loop, not a recursive call.
#pragma once

#include <vector>

namespace gpsatt::sim {

class NormalizedLegendre {
 public:
  explicit NormalizedLegendre(int max_degree);

  int maxDegree() const { return nmax_; }

  // Evaluates every Pbar_nm(cos theta), 0 <= m <= n <= max_degree.
  void evaluate(double theta);

  double value(int n, int m) const { return p_[index(n, m)]; }

  static int index(int n, int m) { return n * (n + 1) / 2 + m; }

 private:
  int nmax_;
  std::vector<double> p_;
  std::vector<double> a_;  // recursion coefficients, per (n, m)
  std::vector<double> b_;
};

}  // namespace gpsatt::sim
