// The simulator's own physical constants, each with its source. Written here
// on purpose rather than shared with the flight code: the simulator is the
// independent truth the flight module is measured against.
#pragma once

namespace gpsatt::sim::k {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kDeg = kPi / 180.0;  // rad per degree

// IS-GPS-200 (20.3.3.4.3, Table 20-IV): speed of light, Earth rotation rate
// and the WGS 84 gravitational parameter used by the user algorithm. The
// truth orbits use the same mu so that a broadcast set with delta_n = 0 is
// exactly the truth's mean motion.
constexpr double kSpeedOfLight = 2.99792458e8;          // m/s
constexpr double kEarthRotationRate = 7.2921151467e-5;  // rad/s
constexpr double kMu = 3.986005e14;                     // m^3/s^2
constexpr double kGpsPi = 3.1415926535898;              // IS-GPS-200's pi (semicircles)

// IS-GPS-200 3.3.1.1: L1 = 154 x 10.23 MHz.
constexpr double kL1Frequency = 1575.42e6;                      // Hz
constexpr double kL1Wavelength = kSpeedOfLight / kL1Frequency;  // m

// WGS 84 semi-major axis (NIMA TR8350.2): the spherical Earth of the
// occultation test.
constexpr double kEarthRadius = 6378137.0;  // m

constexpr double kSecondsPerWeek = 604800.0;

}  // namespace gpsatt::sim::k
