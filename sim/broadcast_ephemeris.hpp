// The broadcast ephemeris the receiver relays: an IS-GPS-200 Keplerian set
// (subframes 2 and 3) consistent with the truth orbit.
#pragma once

#include "sim/constellation.hpp"
#include "sim/time_frames.hpp"

namespace gpsatt::sim {

// Angles in radians here (the ICD's encoding, semicircles or radians, is the
// packet writer's business). Harmonic corrections are zero: the truth is
// two-body. Clock terms are zero (the single differences do not see them).
struct BroadcastEphemeris {
  int prn = 0;
  int week = 0;         // full GPS week of toe
  double toe = 0.0;     // s of week
  double sqrt_a = 0.0;  // m^0.5
  double e = 0.0;
  double i0 = 0.0;         // rad
  double omega0 = 0.0;     // rad, longitude of the node at the weekly epoch
  double omega = 0.0;      // rad, argument of perigee
  double m0 = 0.0;         // rad, mean anomaly at toe
  double delta_n = 0.0;    // rad/s
  double omega_dot = 0.0;  // rad/s
  double idot = 0.0;       // rad/s
  double cuc = 0.0, cus = 0.0, crc = 0.0, crs = 0.0, cic = 0.0, cis = 0.0;  // rad, m
  double toc = 0.0, af0 = 0.0, af1 = 0.0, af2 = 0.0;
  int iode = 0;  // issue of data, counts the sets sent for this PRN (mod 256)
};

// The set with reference time toe = `t_toe` seconds after the scenario epoch.
// In IS-GPS-200's user algorithm, Omega_k = OMEGA0 + (OMEGAdot - omegaE) tk -
// omegaE toe is the ECEF node longitude; with the convention of
// time_frames.hpp that must equal raan - omegaE (t - epoch), which fixes
// OMEGA0 = raan - omegaE ((week_toe - week_epoch) 604800 - tow_epoch).
BroadcastEphemeris makeBroadcastEphemeris(const GpsSatellite& sat, const GpsTime& epoch,
                                          double t_toe, int iode);

}  // namespace gpsatt::sim
