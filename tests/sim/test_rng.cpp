#include "sim/rng.hpp"

#include <cmath>

#include "CppUTest/TestHarness.h"

using namespace gpsatt::sim;

TEST_GROUP(Rng){};

TEST(Rng, OneSeedGivesOneSequenceAndAnotherSeedAnother) {
  Rng a(5), b(5), c(6);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.normal();
    DOUBLES_EQUAL(x, b.normal(), 0.0);
    differs = differs || (x != c.normal());
  }
  CHECK_TRUE(differs);
}

TEST(Rng, TheFirstDrawsAreThoseOfTheStandardEngine) {
  // mt19937_64's 10000th output for the default seed is fixed by the C++
  // standard ([rand.predef]); our uniform is its top 53 bits.
  std::mt19937_64 e;
  e.discard(9999);
  CHECK(e() == 9981545732273789042ULL);
  Rng r(5489u);
  std::mt19937_64 ref(5489u);
  DOUBLES_EQUAL((static_cast<double>(ref() >> 11) + 0.5) / 9007199254740992.0, r.uniform(), 0.0);
}

TEST(Rng, NormalDeviatesHaveZeroMeanAndUnitVariance) {
  Rng r(123);
  const int n = 200000;
  double s = 0.0, s2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    s += x;
    s2 += x * x;
  }
  DOUBLES_EQUAL(0.0, s / n, 0.01);
  DOUBLES_EQUAL(1.0, s2 / n, 0.01);
}

TEST(Rng, DerivedSeedsDifferPerStream) {
  CHECK(deriveSeed(1, 0) != deriveSeed(1, 1));
  CHECK(deriveSeed(1, 0) != deriveSeed(2, 0));
  CHECK(deriveSeed(7, 3) == deriveSeed(7, 3));
}
