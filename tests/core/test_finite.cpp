#include "fsw/core/finite.hpp"

#include <limits>

#include "CppUTest/TestHarness.h"

using gpsatt::Vec3;

TEST_GROUP(Finite){};

TEST(Finite, InfinityAndNanAreNotFiniteAndRaiseNoFloatingPointException) {
  // The IEEE-754 plugin fails this test if the check itself raised FE_INVALID.
  const double inf = std::numeric_limits<double>::infinity();
  CHECK_FALSE(gpsatt::finite3(Vec3(inf, 0.0, 0.0)));
  CHECK_FALSE(gpsatt::finite3(Vec3(0.0, std::numeric_limits<double>::quiet_NaN(), 0.0)));
  CHECK_TRUE(gpsatt::finite3(Vec3(1.0, -2.0, 3.0)));
}

TEST(Finite, FiniteInChecksBothEndsInclusive) {
  CHECK_TRUE(gpsatt::finite_in(1.0, 1.0, 2.0));
  CHECK_TRUE(gpsatt::finite_in(2.0, 1.0, 2.0));
  CHECK_FALSE(gpsatt::finite_in(2.5, 1.0, 2.0));
  CHECK_FALSE(gpsatt::finite_in(std::numeric_limits<double>::infinity(), 0.0, 1e300));
}
