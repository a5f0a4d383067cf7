#include "hal/clock.hpp"

namespace gpsatt::hal {

double seconds_between(const GpsTime& a, const GpsTime& b) {
  const double weeks = static_cast<double>(static_cast<int>(b.week) - static_cast<int>(a.week));
  // Signed nanosecond difference within a week fits an int64 exactly.
  const std::int64_t dns =
      static_cast<std::int64_t>(b.tow_ns) - static_cast<std::int64_t>(a.tow_ns);
  return weeks * 604800.0 + static_cast<double>(dns) * 1e-9;
}

}  // namespace gpsatt::hal
