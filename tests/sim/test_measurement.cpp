#include "sim/measurement.hpp"

#include <cmath>

#include "CppUTest/TestHarness.h"

using namespace gpsatt::sim;

namespace {
const double kLambda = 299792458.0 / 1575.42e6;  // L1, m

ArrayGeometry squareArray() {
  ArrayGeometry g;
  g.baselines = {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(1, 1, 0)};
  g.baseline_error = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  return g;
}
}  // namespace

TEST_GROUP(Measurement){};

TEST(Measurement, WithoutNoiseAndMultipathTheSingleDifferencesAreTheGeometricTerm) {
  const ArrayGeometry g = squareArray();
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d u =
        Eigen::Vector3d(std::cos(0.3 * i), std::sin(0.7 * i), 1.0).normalized();
    const SingleDifferences sd = singleDifferences(g, u, {0, 0, 0, 0}, {0, 0, 0, 0});
    DOUBLES_EQUAL(u.x() / kLambda, sd.sd_cycles[0], 1e-12);
    DOUBLES_EQUAL(u.y() / kLambda, sd.sd_cycles[1], 1e-12);
    DOUBLES_EQUAL((u.x() + u.y()) / kLambda, sd.sd_cycles[2], 1e-12);
    DOUBLES_EQUAL(0.0, sd.multipath_cycles[0], 0.0);
  }
}

TEST(Measurement, BaselineErrorLineBiasMultipathAndNoiseEnterAsTheModelSays) {
  ArrayGeometry g = squareArray();
  g.baseline_error[1] = Eigen::Vector3d(0.0, 0.002, 0.001);
  g.line_bias_cycles = {0.1, -0.2, 0.3};
  const Eigen::Vector3d u = Eigen::Vector3d(0.2, 0.3, 0.9).normalized();
  const std::array<double, 4> mp{0.004, -0.001, 0.002, 0.003};
  const std::array<double, 4> noise{0.0005, 0.0001, -0.0002, 0.0};
  const SingleDifferences sd = singleDifferences(g, u, mp, noise);
  const double geo2 = (1.002 * u.y() + 0.001 * u.z()) / kLambda;
  DOUBLES_EQUAL(geo2 + -0.2 + (0.002 - 0.004) / kLambda + (-0.0002 - 0.0005) / kLambda,
                sd.sd_cycles[1], 1e-12);
  // The three single differences share the master's noise and multipath.
  DOUBLES_EQUAL((-0.001 - 0.004) / kLambda, sd.multipath_cycles[0], 1e-15);
  DOUBLES_EQUAL((0.003 - 0.004) / kLambda, sd.multipath_cycles[2], 1e-15);
  DOUBLES_EQUAL(
      (u.x() + u.y()) / kLambda + 0.3 + (0.003 - 0.004) / kLambda + (0.0 - 0.0005) / kLambda,
      sd.sd_cycles[2], 1e-12);
}
