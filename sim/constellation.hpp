// The GPS constellations: the thesis's 24 ideal slots and a real YUMA almanac.
#pragma once

#include <string>
#include <vector>

#include "sim/kepler.hpp"
#include "sim/time_frames.hpp"

namespace gpsatt::sim {

struct GpsSatellite {
  int prn = 0;
  KeplerElements elements;  // inertial, at the scenario epoch
};

// The thesis's constellation (docs/method.md section 8): six circular planes at
// RAAN 60, 120, ..., 360 deg, inclination 55 deg, a = 26 560 km, four slots a
// plane. PRN = 4 (plane - 1) + slot, plane 1..6, slot 1..4.
std::vector<GpsSatellite> thesisConstellation();

// The argument of latitude (deg) at t = 0 of slot 1..4 in plane 1..6.
double thesisSlotArgumentOfLatitudeDeg(int slot, int plane);

// Reads a YUMA almanac and converts each healthy satellite to inertial
// elements at the scenario epoch (two-body: the almanac's rate of right
// ascension is not applied). The almanac's 10-bit week is resolved to the
// full week nearest the epoch. Throws std::runtime_error("LINE: message").
std::vector<GpsSatellite> loadYuma(const std::string& path, const GpsTime& epoch);

}  // namespace gpsatt::sim
