// GPS time and the inertial / ECEF relation of the simulation.
//
// Convention (sim/README.md, docs/conventions.md): the inertial frame's axes
// coincide with ECEF at the scenario epoch (start_gps_week,
// start_gps_seconds); after t seconds, r_ecef = R3(omegaE t) r_inertial, with
// R3(x) the passive rotation about z by x and omegaE IS-GPS-200's rate.
#pragma once

#include <Eigen/Dense>

namespace gpsatt::sim {

struct GpsTime {
  int week = 0;      // full GPS week number (no 1024 roll-over)
  double tow = 0.0;  // seconds of week, [0, 604800)
};

// t seconds after `epoch`, normalised to [0, 604800) seconds of week.
GpsTime addSeconds(const GpsTime& epoch, double t);

// Seconds from `from` to `to`.
double secondsBetween(const GpsTime& from, const GpsTime& to);

// Passive rotation about z by angle x: the coordinates of a fixed vector in
// axes turned by +x.
Eigen::Matrix3d r3(double x);

// The rotation taking inertial coordinates to ECEF at t seconds after the epoch.
Eigen::Matrix3d inertialToEcef(double t);

// ECEF position and velocity from the inertial state at t seconds after the epoch.
Eigen::Vector3d ecefPosition(const Eigen::Vector3d& r_inertial, double t);
Eigen::Vector3d ecefVelocity(const Eigen::Vector3d& r_inertial, const Eigen::Vector3d& v_inertial,
                             double t);

}  // namespace gpsatt::sim
