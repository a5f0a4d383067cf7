#include "fsw/core/ring_buffer.hpp"
#include "tests/support/assert_capture.hpp"

#include "CppUTest/TestHarness.h"

using gpsatt::RingBuffer;
using gpsatt::Status;

TEST_GROUP(RingBuffer){};

TEST(RingBuffer, IsFirstInFirstOut) {
  RingBuffer<int, 3> r;
  CHECK(r.push(1) == Status::Ok);
  CHECK(r.push(2) == Status::Ok);
  int out = 0;
  CHECK(r.pop(&out) == Status::Ok);
  LONGS_EQUAL(1, out);
  CHECK(r.pop(&out) == Status::Ok);
  LONGS_EQUAL(2, out);
  CHECK(r.pop(&out) == Status::Empty);
}

TEST(RingBuffer, PushRefusesWhenFull) {
  RingBuffer<int, 2> r;
  CHECK(r.push(1) == Status::Ok);
  CHECK(r.push(2) == Status::Ok);
  CHECK_TRUE(r.full());
  CHECK(r.push(3) == Status::Full);
  LONGS_EQUAL(1, r.at(0));
  LONGS_EQUAL(2, r.at(1));
}

TEST(RingBuffer, PushOverwriteDropsTheOldest) {
  RingBuffer<int, 3> r;
  for (int i = 1; i <= 3; ++i) {
    CHECK_FALSE(r.push_overwrite(i));
  }
  CHECK_TRUE(r.push_overwrite(4));
  CHECK_TRUE(r.push_overwrite(5));
  UNSIGNED_LONGS_EQUAL(3, r.size());
  LONGS_EQUAL(3, r.at(0));
  LONGS_EQUAL(4, r.at(1));
  LONGS_EQUAL(5, r.at(2));
  LONGS_EQUAL(5, r.newest());
}

TEST(RingBuffer, WrapsAroundManyTimes) {
  RingBuffer<int, 4> r;
  int expected_next = 0;
  for (int i = 0; i < 1000; ++i) {
    CHECK(r.push(i) == Status::Ok);
    if (r.full()) {
      int out = -1;
      CHECK(r.pop(&out) == Status::Ok);
      LONGS_EQUAL(expected_next, out);
      ++expected_next;
    }
  }
  UNSIGNED_LONGS_EQUAL(3, r.size());
}

TEST(RingBuffer, ClearEmptiesIt) {
  RingBuffer<int, 2> r;
  CHECK(r.push(1) == Status::Ok);
  r.clear();
  CHECK_TRUE(r.empty());
  CHECK(r.push(7) == Status::Ok);
  LONGS_EQUAL(7, r.at(0));
}

TEST(RingBuffer, AtPastSizeTripsTheAssertionHook) {
  gpsatt::test::AssertCapture capture;
  RingBuffer<int, 2> r;
  (void)r.at(0);
  UNSIGNED_LONGS_EQUAL(1, capture.failures());
}
