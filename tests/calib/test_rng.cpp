#include "fsw/calib/rng.hpp"

#include <cstdint>

#include "CppUTest/TestHarness.h"

using gpsatt::calib::SplitMix64;
using gpsatt::calib::Xoshiro256;

TEST_GROUP(Rng){};

TEST(Rng, SplitMixMatchesItsPublishedFirstOutputForSeedZero) {
  SplitMix64 g(0);
  CHECK(g.next() == 0xE220A8397B1DCDAFULL);
}

TEST(Rng, SameSeedGivesSameSequenceAndOtherSeedsDiffer) {
  Xoshiro256 a(42);
  Xoshiro256 b(42);
  Xoshiro256 c(43);
  int differ = 0;
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t va = a.next();
    CHECK(va == b.next());
    if (va != c.next()) {
      ++differ;
    }
  }
  LONGS_EQUAL(100, differ);
}

TEST(Rng, UniformStaysInItsIntervalWithTheRightMean) {
  Xoshiro256 g(7);
  double sum = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double u = g.uniform(-2.0, 3.0);
    CHECK(u >= -2.0 && u < 3.0);
    sum += u;
  }
  // Mean 0.5, standard deviation of the mean 5 / sqrt(12 n) = 0.0102.
  DOUBLES_EQUAL(0.5, sum / n, 0.05);
}
