#include "fsw/core/types.hpp"
#include "tests/support/assert_capture.hpp"

#include <cmath>

#include "CppUTest/TestHarness.h"

using gpsatt::Mat3;
using gpsatt::Quat;
using gpsatt::Vec3;

TEST_GROUP(Types){};

TEST(Types, QuaternionIsScalarFirstHamiltonAndMapsReferenceToBody) {
  // A 90 degree rotation about z: q = (cos 45, 0, 0, sin 45).
  const double h = std::sqrt(0.5);
  const Quat q(h, 0.0, 0.0, h);
  DOUBLES_EQUAL(h, q.w(), 0.0);
  const Mat3 a = q.toRotationMatrix();
  const Vec3 u = a * Vec3(1.0, 0.0, 0.0);
  DOUBLES_EQUAL(0.0, u.x(), 1e-15);
  DOUBLES_EQUAL(1.0, u.y(), 1e-15);
  DOUBLES_EQUAL(0.0, u.z(), 1e-15);
}

TEST(Types, FixedSizeTypesHaveNoHeapStorage) {
  CHECK(sizeof(Vec3) == 3 * sizeof(double));
  CHECK(sizeof(Mat3) == 9 * sizeof(double));
  CHECK(sizeof(Quat) == 4 * sizeof(double));
}

TEST(Types, EigenOutOfRangeIndexTripsTheProjectHook) {
  gpsatt::test::AssertCapture capture;
  // The map views three of four doubles, so the out-of-range read below stays
  // inside real storage after the recording handler returns.
  double storage[4] = {0.0, 0.0, 0.0, 0.0};
  Eigen::Map<Vec3> v(storage);
  volatile Eigen::Index i = 3;
  (void)v(i);  // out of range: Eigen's own check reaches GPSATT_ASSERT
  UNSIGNED_LONGS_EQUAL(1, capture.failures());
}
