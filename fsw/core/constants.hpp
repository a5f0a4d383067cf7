// Physical constants and fixed design values of the flight module.
//
// Sources: IS-GPS-200 (speed of light, L1 carrier, WGS 84 Earth rotation
// rate and gravitational parameter, the pi used by the user algorithm).
#pragma once

namespace gpsatt::constants {

// IS-GPS-200, 20.3.4.3 and Table 20-IV.
constexpr double kSpeedOfLight = 2.99792458e8;                  // m/s
constexpr double kL1Frequency = 1575.42e6;                      // Hz (154 x 10.23 MHz)
constexpr double kL1Wavelength = kSpeedOfLight / kL1Frequency;  // m, 0.190293672798...
constexpr double kEarthRotationRate = 7.2921151467e-5;          // rad/s, WGS 84 value in IS-GPS-200
constexpr double kEarthGM = 3.986005e14;    // m^3/s^2, WGS 84 value in IS-GPS-200
constexpr double kGpsPi = 3.1415926535898;  // the user algorithm's pi, IS-GPS-200

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kArcminToRad = kDegToRad / 60.0;
constexpr double kSecondsPerWeek = 604800.0;

// The antenna array's elevation mask above the antenna plane (a design value).
constexpr double kMaskAngleDeg = 15.0;
constexpr double kMaskAngle = kMaskAngleDeg * kDegToRad;  // rad

}  // namespace gpsatt::constants
