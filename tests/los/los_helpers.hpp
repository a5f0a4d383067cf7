// The LOS tests' shared geometry: a direction and its exact single
// differences (with the line biases).
#pragma once

#include "fsw/core/constants.hpp"
#include "fsw/los/los.hpp"

#include <cmath>

namespace gpsatt::los::test {

// Body LOS at azimuth az and elevation el above the antenna plane.
inline Vec3 los_at(double az, double el) {
  return Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
}

// The geometric single differences of u, with the line biases, in cycles.
inline PerBaseline exact_sd(const ArrayParams& p, const Vec3& u) {
  PerBaseline sd{};
  for (std::size_t i = 0; i < 3; ++i) {
    sd[i] = p.baselines_m[i].dot(u) / constants::kL1Wavelength + p.line_bias_cycles[i];
  }
  return sd;
}

}  // namespace gpsatt::los::test
