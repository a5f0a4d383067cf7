#include "fsw/core/static_vector.hpp"
#include "tests/support/assert_capture.hpp"

#include "CppUTest/TestHarness.h"

using gpsatt::StaticVector;
using gpsatt::Status;

TEST_GROUP(StaticVector){};

TEST(StaticVector, StartsEmptyWithItsCapacity) {
  StaticVector<int, 3> v;
  CHECK_TRUE(v.empty());
  UNSIGNED_LONGS_EQUAL(0, v.size());
  const std::size_t cap = StaticVector<int, 3>::capacity();
  UNSIGNED_LONGS_EQUAL(3, cap);
}

TEST(StaticVector, RefusesPushBeyondCapacityAndKeepsContents) {
  StaticVector<int, 2> v;
  CHECK(v.push_back(1) == Status::Ok);
  CHECK(v.push_back(2) == Status::Ok);
  CHECK_TRUE(v.full());
  CHECK(v.push_back(3) == Status::Full);
  UNSIGNED_LONGS_EQUAL(2, v.size());
  LONGS_EQUAL(1, v[0]);
  LONGS_EQUAL(2, v[1]);
}

TEST(StaticVector, PopBackOnEmptyReportsEmpty) {
  StaticVector<int, 2> v;
  CHECK(v.pop_back() == Status::Empty);
  CHECK(v.push_back(5) == Status::Ok);
  CHECK(v.pop_back() == Status::Ok);
  CHECK_TRUE(v.empty());
}

TEST(StaticVector, EraseKeepsOrderAndRejectsBadIndex) {
  StaticVector<int, 4> v;
  for (int i = 0; i < 4; ++i) {
    CHECK(v.push_back(i * 10) == Status::Ok);
  }
  CHECK(v.erase(1) == Status::Ok);
  UNSIGNED_LONGS_EQUAL(3, v.size());
  LONGS_EQUAL(0, v[0]);
  LONGS_EQUAL(20, v[1]);
  LONGS_EQUAL(30, v[2]);
  CHECK(v.erase(3) == Status::OutOfRange);
}

TEST(StaticVector, IteratesOverExactlyItsElements) {
  StaticVector<int, 8> v;
  CHECK(v.push_back(3) == Status::Ok);
  CHECK(v.push_back(4) == Status::Ok);
  int sum = 0;
  for (int x : v) {
    sum += x;
  }
  LONGS_EQUAL(7, sum);
}

TEST(StaticVector, IndexPastSizeTripsTheAssertionHook) {
  gpsatt::test::AssertCapture capture;
  StaticVector<int, 4> v;
  CHECK(v.push_back(1) == Status::Ok);
  (void)v[1];  // past size: an invariant broken by the caller
  UNSIGNED_LONGS_EQUAL(1, capture.failures());
}
