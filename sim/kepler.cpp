#include "sim/kepler.hpp"

#include <cmath>

#include "sim/constants.hpp"

namespace gpsatt::sim {

double wrapPi(double x) {
  double y = std::fmod(x + k::kPi, k::kTwoPi);
  if (y < 0.0) {
    y += k::kTwoPi;
  }
  return y - k::kPi;
}

double solveKepler(double m, double e) {
  // f(E) = E - e sin E - M is increasing; with M in [-pi, pi) the root lies
  // in [M - e, M + e] (|E - M| = e |sin E| <= e).
  const double mr = wrapPi(m);
  double lo = mr - e;
  double hi = mr + e;
  double ecc = (e < 0.8) ? mr : (mr >= 0.0 ? k::kPi : -k::kPi);
  if (ecc < lo || ecc > hi) {
    ecc = 0.5 * (lo + hi);
  }
  for (int it = 0; it < 100; ++it) {
    const double f = ecc - e * std::sin(ecc) - mr;
    if (f > 0.0) {
      hi = ecc;
    } else {
      lo = ecc;
    }
    const double fp = 1.0 - e * std::cos(ecc);
    double next = ecc - f / fp;
    if (!(next > lo && next < hi)) {
      next = 0.5 * (lo + hi);  // Newton left the bracket: bisect
    }
    const double step = next - ecc;
    ecc = next;
    if (std::fabs(step) <= 2e-16 * (1.0 + std::fabs(ecc))) {
      break;
    }
  }
  // Back to the caller's revolution.
  return ecc + (m - mr);
}

double meanMotion(double a, double mu) {
  return std::sqrt(mu / (a * a * a));
}

double eccentricToTrueAnomaly(double ecc_anomaly, double e) {
  const double s = std::sqrt(1.0 - e * e) * std::sin(ecc_anomaly);
  const double c = std::cos(ecc_anomaly) - e;
  return std::atan2(s, c);
}

double trueToMeanAnomaly(double nu, double e) {
  const double ecc = std::atan2(std::sqrt(1.0 - e * e) * std::sin(nu), e + std::cos(nu));
  return ecc - e * std::sin(ecc);
}

OrbitState propagate(const KeplerElements& el, double mu, double t) {
  const double n = meanMotion(el.a, mu);
  const double m = el.m0 + n * t;
  const double ecc = solveKepler(m, el.e);
  const double ce = std::cos(ecc);
  const double se = std::sin(ecc);
  const double sq = std::sqrt(1.0 - el.e * el.e);
  // Perifocal position and velocity.
  const double xp = el.a * (ce - el.e);
  const double yp = el.a * sq * se;
  const double edot = n / (1.0 - el.e * ce);
  const double vxp = -el.a * se * edot;
  const double vyp = el.a * sq * ce * edot;
  const double cw = std::cos(el.argp), sw = std::sin(el.argp);
  const double co = std::cos(el.raan), so = std::sin(el.raan);
  const double ci = std::cos(el.i), si = std::sin(el.i);
  // Columns: unit vectors of the perifocal x (perigee) and y axes, inertial.
  const Eigen::Vector3d p(co * cw - so * sw * ci, so * cw + co * sw * ci, sw * si);
  const Eigen::Vector3d q(-co * sw - so * cw * ci, -so * sw + co * cw * ci, cw * si);
  OrbitState s;
  s.r = xp * p + yp * q;
  s.v = vxp * p + vyp * q;
  return s;
}

}  // namespace gpsatt::sim
