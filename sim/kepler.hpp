// Keplerian two-body propagation in the inertial frame.
#pragma once

#include <Eigen/Dense>

namespace gpsatt::sim {

// Classical elements at the scenario epoch (t = 0), inertial frame, SI units.
struct KeplerElements {
  double a = 0.0;     // semi-major axis, m
  double e = 0.0;     // eccentricity, [0, 1)
  double i = 0.0;     // inclination, rad
  double raan = 0.0;  // right ascension of the ascending node, rad
  double argp = 0.0;  // argument of perigee, rad
  double m0 = 0.0;    // mean anomaly at t = 0, rad
};

struct OrbitState {
  Eigen::Vector3d r = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  // m/s
};

// The eccentric anomaly E with E - e sin E = m, for 0 <= e < 1, to machine
// precision (Newton's method safeguarded by a bracket, at most 100 steps).
double solveKepler(double m, double e);

// Angle wrapped to [-pi, pi).
double wrapPi(double x);

double meanMotion(double a, double mu);
double trueToMeanAnomaly(double nu, double e);
double eccentricToTrueAnomaly(double ecc_anomaly, double e);

// The state t seconds after the epoch.
OrbitState propagate(const KeplerElements& el, double mu, double t);

}  // namespace gpsatt::sim
