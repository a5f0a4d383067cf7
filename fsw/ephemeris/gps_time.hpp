// GPS time inside the flight module: GPS week and seconds of week.
//
// Two fields rather than one double of continuous seconds: at week 1134 a
// continuous count is about 6.9e8 s, where a double resolves only 1.2e-7 s
// (half a millimetre of GPS satellite motion). Differences of nearby times
// are formed from the two fields separately, exactly.
#pragma once

#include "fsw/core/constants.hpp"

#include <cstdint>

namespace gpsatt::ephemeris {

struct GpsTime {
  std::int32_t week = 0;  // full GPS week number (not modulo 1024)
  double sow = 0.0;       // seconds of week, s, [0, 604800)
};

// later - earlier, s.
inline double seconds_between(const GpsTime& later, const GpsTime& earlier) {
  return static_cast<double>(later.week - earlier.week) * constants::kSecondsPerWeek +
         (later.sow - earlier.sow);
}

}  // namespace gpsatt::ephemeris
