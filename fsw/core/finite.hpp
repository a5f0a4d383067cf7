// Finiteness checks on flight inputs.
//
// Component by component: Eigen's allFinite() computes x - x, which raises
// FE_INVALID on an infinity (and the test runner fails a test that does).
#pragma once

#include "fsw/core/types.hpp"

#include <cmath>

namespace gpsatt {

inline bool finite3(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// Finite and within [lo, hi].
inline bool finite_in(double v, double lo, double hi) {
  return std::isfinite(v) && v >= lo && v <= hi;
}

}  // namespace gpsatt
