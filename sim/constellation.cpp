#include "sim/constellation.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "sim/constants.hpp"

namespace gpsatt::sim {

namespace {

// docs/method.md section 8: argument of latitude (deg), [slot][plane].
constexpr double kSlotTable[4][6] = {
    {75.0, 250.0, 210.0, 305.0, 5.0, 45.0},
    {330.0, 300.0, 180.0, 70.0, 95.0, 165.0},
    {180.0, 95.0, 150.0, 210.0, 225.0, 270.0},
    {210.0, 10.0, 55.0, 330.0, 140.0, 300.0},
};
constexpr double kThesisSemiMajorAxis = 26560.0e3;  // m
constexpr double kThesisInclinationDeg = 55.0;

// Blanks, CR and the DOS end-of-file mark (0x1a) some almanac files end with.
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\x1a");
  if (b == std::string::npos) {
    return "";
  }
  const auto e = s.find_last_not_of(" \t\r\x1a");
  return s.substr(b, e - b + 1);
}

struct YumaRecord {
  std::map<std::string, double> fields;
  int line = 0;
};

double field(const YumaRecord& r, const std::string& name) {
  const auto it = r.fields.find(name);
  if (it == r.fields.end()) {
    throw std::runtime_error(std::to_string(r.line) + ": almanac record lacks '" + name + "'");
  }
  return it->second;
}

}  // namespace

double thesisSlotArgumentOfLatitudeDeg(int slot, int plane) {
  return kSlotTable[slot - 1][plane - 1];
}

std::vector<GpsSatellite> thesisConstellation() {
  std::vector<GpsSatellite> sats;
  for (int plane = 1; plane <= 6; ++plane) {
    for (int slot = 1; slot <= 4; ++slot) {
      GpsSatellite s;
      s.prn = 4 * (plane - 1) + slot;
      s.elements.a = kThesisSemiMajorAxis;
      s.elements.e = 0.0;
      s.elements.i = kThesisInclinationDeg * k::kDeg;
      s.elements.raan = wrapPi(60.0 * plane * k::kDeg);
      s.elements.argp = 0.0;
      s.elements.m0 = wrapPi(thesisSlotArgumentOfLatitudeDeg(slot, plane) * k::kDeg);
      sats.push_back(s);
    }
  }
  return sats;
}

std::vector<GpsSatellite> loadYuma(const std::string& path, const GpsTime& epoch) {
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error("0: cannot open almanac '" + path + "'");
  }
  std::vector<YumaRecord> records;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string t = trim(line);
    if (t.empty()) {
      continue;
    }
    if (t.rfind("****", 0) == 0) {
      records.emplace_back();
      records.back().line = lineno;
      continue;
    }
    const auto colon = t.find(':');
    if (colon == std::string::npos || records.empty()) {
      throw std::runtime_error(std::to_string(lineno) + ": not a YUMA almanac line");
    }
    const std::string key = trim(t.substr(0, colon));
    const std::string val = trim(t.substr(colon + 1));
    std::istringstream vs(val);
    double v = 0.0;
    if (!(vs >> v)) {
      throw std::runtime_error(std::to_string(lineno) + ": bad number for '" + key + "'");
    }
    records.back().fields[key] = v;
  }
  std::vector<GpsSatellite> sats;
  for (const auto& r : records) {
    if (field(r, "Health") != 0.0) {
      continue;
    }
    GpsSatellite s;
    s.prn = static_cast<int>(field(r, "ID"));
    const double sqrt_a = field(r, "SQRT(A)  (m 1/2)");
    s.elements.a = sqrt_a * sqrt_a;
    s.elements.e = field(r, "Eccentricity");
    s.elements.i = field(r, "Orbital Inclination(rad)");
    s.elements.argp = field(r, "Argument of Perigee(rad)");
    if (!(s.elements.e >= 0.0 && s.elements.e < 1.0) || !(s.elements.a > k::kEarthRadius)) {
      throw std::runtime_error(std::to_string(r.line) + ": implausible orbit in almanac record");
    }
    // Full week nearest the epoch with the almanac's week modulo 1024.
    const int wk10 = static_cast<int>(field(r, "week"));
    int week = epoch.week - ((epoch.week - wk10) % 1024 + 1024) % 1024;
    if (epoch.week - week > 512) {
      week += 1024;
    }
    const double toa = field(r, "Time of Applicability(s)");
    // Time of the scenario epoch after the almanac's reference time.
    const double dt = static_cast<double>(epoch.week - week) * k::kSecondsPerWeek + epoch.tow - toa;
    // IS-GPS-200 almanac: the ECEF node longitude at GPS time t (seconds into
    // the almanac's week) is OMEGA0 + OMEGAdot (t - toa) - omegaE t. At the
    // epoch the inertial axes are ECEF, so that is the inertial RAAN.
    const double t_in_week = dt + toa;
    s.elements.raan =
        wrapPi(field(r, "Right Ascen at Week(rad)") + field(r, "Rate of Right Ascen(r/s)") * dt -
               k::kEarthRotationRate * t_in_week);
    s.elements.m0 = wrapPi(field(r, "Mean Anom(rad)") + meanMotion(s.elements.a, k::kMu) * dt);
    sats.push_back(s);
  }
  if (sats.empty()) {
    throw std::runtime_error("0: almanac '" + path + "' holds no healthy satellite");
  }
  return sats;
}

}  // namespace gpsatt::sim
