#include "sim/time_frames.hpp"

#include <cmath>

#include "sim/constants.hpp"

namespace gpsatt::sim {

GpsTime addSeconds(const GpsTime& epoch, double t) {
  double tow = epoch.tow + t;
  const double weeks = std::floor(tow / k::kSecondsPerWeek);
  tow -= weeks * k::kSecondsPerWeek;
  GpsTime out;
  out.week = epoch.week + static_cast<int>(weeks);
  out.tow = tow;
  if (out.tow >= k::kSecondsPerWeek) {  // rounding at the very end of a week
    out.tow -= k::kSecondsPerWeek;
    out.week += 1;
  }
  return out;
}

double secondsBetween(const GpsTime& from, const GpsTime& to) {
  return static_cast<double>(to.week - from.week) * k::kSecondsPerWeek + (to.tow - from.tow);
}

Eigen::Matrix3d r3(double x) {
  const double c = std::cos(x);
  const double s = std::sin(x);
  Eigen::Matrix3d m;
  m << c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0;
  return m;
}

Eigen::Matrix3d inertialToEcef(double t) {
  return r3(k::kEarthRotationRate * t);
}

Eigen::Vector3d ecefPosition(const Eigen::Vector3d& r_inertial, double t) {
  return inertialToEcef(t) * r_inertial;
}

Eigen::Vector3d ecefVelocity(const Eigen::Vector3d& r_inertial, const Eigen::Vector3d& v_inertial,
                             double t) {
  const Eigen::Vector3d w(0.0, 0.0, k::kEarthRotationRate);
  return inertialToEcef(t) * (v_inertial - w.cross(r_inertial));
}

}  // namespace gpsatt::sim
