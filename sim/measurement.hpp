// The receiver's single differences, per channel and baseline, in cycles
// (docs/method.md eq. 3.4 with the ambiguity resolved):
//   sd_i = (a_i + da_i) . u_ant / lambda + d_i + (f_i(u_ant) - f_0(u_ant)) / lambda
//          + (n_i - n_0) / lambda
// with u_ant the true LOS in the antenna frame, f_k antenna k's multipath and
// n_k its white phase noise (metres), antenna 0 the master.
#pragma once

#include <array>

#include <Eigen/Dense>

namespace gpsatt::sim {

struct ArrayGeometry {
  std::array<Eigen::Vector3d, 3> baselines;       // a_i, antenna frame, m
  std::array<Eigen::Vector3d, 3> baseline_error;  // da_i, m
  std::array<double, 3> line_bias_cycles{};       // d_i
};

struct SingleDifferences {
  std::array<double, 3> sd_cycles{};
  std::array<double, 3> multipath_cycles{};  // the multipath part of sd
  std::array<double, 3> geometric_cycles{};  // (a_i + da_i) . u / lambda
};

// multipath_m[k], noise_m[k]: antenna k's multipath and noise at this LOS, m.
SingleDifferences singleDifferences(const ArrayGeometry& array, const Eigen::Vector3d& u_antenna,
                                    const std::array<double, 4>& multipath_m,
                                    const std::array<double, 4>& noise_m);

}  // namespace gpsatt::sim
