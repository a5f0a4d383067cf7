#include "sim/multipath.hpp"

#include <cmath>

#include "sim/constants.hpp"
#include "sim/rng.hpp"

namespace gpsatt::sim {

void gaussLegendre(int n, double lo, double hi, std::vector<double>& x, std::vector<double>& w) {
  x.assign(static_cast<std::size_t>(n), 0.0);
  w.assign(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    // Newton on P_n from the Chebyshev-like first guess.
    double z = std::cos(k::kPi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = z;
      for (int j = 2; j <= n; ++j) {
        const double p2 = ((2.0 * j - 1.0) * z * p1 - (j - 1.0) * p0) / j;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1.0);
      const double step = p1 / dp;
      z -= step;
      if (std::fabs(step) < 1e-16) {
        break;
      }
    }
    const double half = 0.5 * (hi - lo);
    x[static_cast<std::size_t>(i)] = 0.5 * (hi + lo) + half * z;
    w[static_cast<std::size_t>(i)] = half * 2.0 / ((1.0 - z * z) * dp * dp);
  }
}

MultipathField::MultipathField(int degree, double rms_m, std::uint64_t seed)
    : degree_(degree),
      c_(static_cast<std::size_t>(NormalizedLegendre::index(degree, degree) + 1), 0.0),
      s_(c_.size(), 0.0),
      legendre_(degree) {
  if (!(rms_m > 0.0)) {
    return;
  }
  Rng rng(seed);
  for (int n = 1; n <= degree_; ++n) {
    const double sigma = 1.0 / std::sqrt(2.0 * n + 1.0);
    for (int m = 0; m <= n; ++m) {
      const auto i = static_cast<std::size_t>(NormalizedLegendre::index(n, m));
      c_[i] = sigma * rng.normal();
      s_[i] = (m == 0) ? 0.0 : sigma * rng.normal();
    }
  }
  const double raw = capRms(kMultipathCapColatitudeDeg * k::kDeg);
  if (raw > 0.0) {
    const double scale = rms_m / raw;
    for (std::size_t i = 0; i < c_.size(); ++i) {
      c_[i] *= scale;
      s_[i] *= scale;
    }
  }
}

double MultipathField::at(double theta, double phi) const {
  legendre_.evaluate(theta);
  double f = 0.0;
  for (int m = 0; m <= degree_; ++m) {
    const double cm = std::cos(m * phi);
    const double sm = std::sin(m * phi);
    for (int n = (m == 0 ? 1 : m); n <= degree_; ++n) {
      const auto i = static_cast<std::size_t>(NormalizedLegendre::index(n, m));
      f += legendre_.value(n, m) * (c_[i] * cm + s_[i] * sm);
    }
  }
  return f;
}

double MultipathField::operator()(const Eigen::Vector3d& u) const {
  const double rho = std::hypot(u.x(), u.y());
  const double theta = std::atan2(rho, u.z());
  const double phi = (rho > 0.0) ? std::atan2(u.y(), u.x()) : 0.0;
  return at(theta, phi);
}

double MultipathField::capRms(double cap_colatitude_rad) const {
  const int nx = degree_ + 8;        // f^2 is a polynomial of degree <= 2N in cos theta per order
  const int nphi = 2 * degree_ + 2;  // exact for trigonometric products up to order 2N
  std::vector<double> x, w;
  gaussLegendre(nx, std::cos(cap_colatitude_rad), 1.0, x, w);
  double sum = 0.0, wsum = 0.0;
  for (int i = 0; i < nx; ++i) {
    const double theta = std::acos(x[static_cast<std::size_t>(i)]);
    for (int j = 0; j < nphi; ++j) {
      const double phi = k::kTwoPi * j / nphi;
      const double f = at(theta, phi);
      sum += w[static_cast<std::size_t>(i)] * f * f;
      wsum += w[static_cast<std::size_t>(i)];
    }
  }
  return std::sqrt(sum / wsum);
}

}  // namespace gpsatt::sim
