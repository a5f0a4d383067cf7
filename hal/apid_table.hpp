// Per-APID properties of the ICD (section 2), internal to hal/.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/packets.hpp"

namespace gpsatt::hal::detail {

struct ApidInfo {
  Apid apid;
  bool telecommand;        // packet type bit 1
  std::uint16_t min_user;  // user data bytes
  std::uint16_t max_user;
  bool strict_time;  // time tag strictly increasing (else non-decreasing)
  const char* name;
};

constexpr std::size_t kMeasurementFixed = 2;
constexpr std::size_t kLosFixed = 1;

constexpr ApidInfo kApids[kApidCount] = {
    {Apid::Measurement, false, 2, 2 + 12 * 60, true, "measurement"},
    {Apid::Navigation, false, 49, 49, true, "navigation"},
    {Apid::Ephemeris, false, 133, 133, true, "ephemeris"},
    {Apid::AttitudeReference, true, 32, 32, true, "attitude-reference"},
    {Apid::Telecommand, true, 12, 12, false, "telecommand"},
    {Apid::TmAttitude, false, 84, 84, true, "tm-attitude"},
    {Apid::TmLos, false, 1, 1 + 12 * 50, true, "tm-los"},
    {Apid::TmCalibration, false, 24, 24, true, "tm-calibration"},
    {Apid::TmEvent, false, 36, 36, false, "tm-event"},
    {Apid::TmHealth, false, 64, 64, true, "tm-health"},
};

// Index into kApids of a raw APID, or kApidCount if unknown.
constexpr std::size_t find_apid(std::uint16_t raw) {
  for (std::size_t i = 0; i < kApidCount; ++i) {  // bounded by kApidCount
    if (static_cast<std::uint16_t>(kApids[i].apid) == raw) {
      return i;
    }
  }
  return kApidCount;
}

}  // namespace gpsatt::hal::detail
