#include "fsw/core/assert.hpp"
#include "tests/support/assert_capture.hpp"

#include <cstring>

#include "CppUTest/TestHarness.h"

TEST_GROUP(AssertHook){};

TEST(AssertHook, PassingCheckCallsNoHandler) {
  gpsatt::test::AssertCapture capture;
  GPSATT_ASSERT(1 + 1 == 2);
  UNSIGNED_LONGS_EQUAL(0, capture.failures());
}

TEST(AssertHook, FailingCheckReachesTheInstalledHandlerWithItsExpression) {
  gpsatt::test::AssertCapture capture;
  const unsigned long before = gpsatt::core::assert_failure_count();
  GPSATT_ASSERT(2 < 1);
  UNSIGNED_LONGS_EQUAL(1, capture.failures());
  UNSIGNED_LONGS_EQUAL(before + 1, gpsatt::core::assert_failure_count());
  STRCMP_EQUAL("2 < 1", capture.last_expression());
}
