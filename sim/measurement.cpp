#include "sim/measurement.hpp"

#include "sim/constants.hpp"

namespace gpsatt::sim {

SingleDifferences singleDifferences(const ArrayGeometry& array, const Eigen::Vector3d& u_antenna,
                                    const std::array<double, 4>& multipath_m,
                                    const std::array<double, 4>& noise_m) {
  SingleDifferences out;
  for (std::size_t i = 0; i < 3; ++i) {
    const double geo =
        (array.baselines[i] + array.baseline_error[i]).dot(u_antenna) / k::kL1Wavelength;
    const double mp = (multipath_m[i + 1] - multipath_m[0]) / k::kL1Wavelength;
    const double noise = (noise_m[i + 1] - noise_m[0]) / k::kL1Wavelength;
    out.geometric_cycles[i] = geo;
    out.multipath_cycles[i] = mp;
    out.sd_cycles[i] = geo + array.line_bias_cycles[i] + mp + noise;
  }
  return out;
}

}  // namespace gpsatt::sim
