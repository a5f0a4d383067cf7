// The multipath of one antenna: a fixed function of the direction in the
// antenna frame (colatitude theta from boresight +z, azimuth phi from +x),
//   f(theta, phi) = sum_{n=1..N} sum_{m=0..n} Pbar_nm(cos theta) (C_nm cos m phi + S_nm sin m phi),
// metres of carrier path. The coefficients are drawn from a seeded normal
// spectrum with variance 1/(2n+1) per coefficient (every degree then carries
// the same power), then scaled so that the RMS of f over the visible cap
// (theta <= 75 deg) is the configured value. Degree 0 is left out: a
// constant phase is a line bias, configured separately.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "sim/legendre.hpp"

namespace gpsatt::sim {

constexpr double kMultipathCapColatitudeDeg = 75.0;

class MultipathField {
 public:
  // rms_m = 0 gives a field that is zero everywhere.
  MultipathField(int degree, double rms_m, std::uint64_t seed);

  // f at the unit direction u (antenna frame), metres.
  double operator()(const Eigen::Vector3d& u) const;
  double at(double theta, double phi) const;

  // RMS over the cap theta <= cap, by Gauss-Legendre quadrature in cos theta
  // and a uniform azimuth grid (exact for the series' degree).
  double capRms(double cap_colatitude_rad) const;

  int degree() const { return degree_; }
  double coefficientC(int n, int m) const { return c_[NormalizedLegendre::index(n, m)]; }
  double coefficientS(int n, int m) const { return s_[NormalizedLegendre::index(n, m)]; }

 private:
  int degree_;
  std::vector<double> c_;
  std::vector<double> s_;
  mutable NormalizedLegendre legendre_;
};

// Gauss-Legendre nodes and weights on [lo, hi], n points.
void gaussLegendre(int n, double lo, double hi, std::vector<double>& x, std::vector<double>& w);

}  // namespace gpsatt::sim
