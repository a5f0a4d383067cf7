// The tests' own IS-GPS-200 user algorithm (Table 20-IV), written from the
// specification independently of sim/ and of the flight code: it checks that
// the simulator's broadcast sets reproduce its truth orbits.
#pragma once

#include <cmath>

#include <Eigen/Dense>

#include "sim/broadcast_ephemeris.hpp"

namespace gpsatt::simtest {

// ECEF position (m) at GPS time (week, tow) from a broadcast set.
inline Eigen::Vector3d isgps200Position(const sim::BroadcastEphemeris& eph, int week, double tow) {
  const double mu = 3.986005e14;           // IS-GPS-200 WGS 84 value
  const double omega_e = 7.2921151467e-5;  // rad/s
  const double a = eph.sqrt_a * eph.sqrt_a;
  const double n0 = std::sqrt(mu / (a * a * a));
  double tk = (week - eph.week) * 604800.0 + (tow - eph.toe);
  const double n = n0 + eph.delta_n;
  const double mk = eph.m0 + n * tk;
  double ek = mk;
  for (int i = 0; i < 50; ++i) {  // Newton
    const double d = (ek - eph.e * std::sin(ek) - mk) / (1.0 - eph.e * std::cos(ek));
    ek -= d;
    if (std::fabs(d) < 1e-15)
      break;
  }
  const double nu = std::atan2(std::sqrt(1.0 - eph.e * eph.e) * std::sin(ek), std::cos(ek) - eph.e);
  const double phi = nu + eph.omega;
  const double du = eph.cus * std::sin(2.0 * phi) + eph.cuc * std::cos(2.0 * phi);
  const double dr = eph.crs * std::sin(2.0 * phi) + eph.crc * std::cos(2.0 * phi);
  const double di = eph.cis * std::sin(2.0 * phi) + eph.cic * std::cos(2.0 * phi);
  const double u = phi + du;
  const double r = a * (1.0 - eph.e * std::cos(ek)) + dr;
  const double i = eph.i0 + di + eph.idot * tk;
  const double xp = r * std::cos(u);
  const double yp = r * std::sin(u);
  const double om = eph.omega0 + (eph.omega_dot - omega_e) * tk - omega_e * eph.toe;
  return Eigen::Vector3d(xp * std::cos(om) - yp * std::cos(i) * std::sin(om),
                         xp * std::sin(om) + yp * std::cos(i) * std::cos(om), yp * std::sin(i));
}

}  // namespace gpsatt::simtest
