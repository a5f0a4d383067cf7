// The FDIR's thresholds (fsw/app/fdir_thresholds.cpp) at the edges the FDIR
// tests (test_fdir.cpp) leave: the chi-square tail of a degree-of-freedom
// count it has no formula for, a statistic at or below zero, and a sigma
// refused one condition at a time.
#include "fsw/app/fdir.hpp"

#include <limits>

#include "CppUTest/TestHarness.h"

namespace app = gpsatt::app;
using gpsatt::Status;

TEST_GROUP(FdirThresholds){};

// Only 1 to 3 degrees of freedom (the baselines) have a tail: any other
// count gives 0, which no false-alarm probability exceeds.
TEST(FdirThresholds, TheTailOfAnotherDegreeOfFreedomCountIsZero) {
  DOUBLES_EQUAL(0.0, app::chi2_survival(0, 2.0), 0.0);
  DOUBLES_EQUAL(0.0, app::chi2_survival(4, 2.0), 0.0);
  CHECK(app::chi2_survival(3, 2.0) > 0.5);
  DOUBLES_EQUAL(1.0, app::chi2_survival(4, 0.0), 0.0);
  DOUBLES_EQUAL(1.0, app::chi2_survival(2, -1.0), 0.0);
  // The bisection on such a tail ends at its lower bound.
  DOUBLES_EQUAL(0.0, app::chi2_upper_quantile(4, 1e-6), 1e-9);
}

TEST(FdirThresholds, ASigmaNotFiniteOrNotPositiveIsRefusedAndAHalfFalseAlarmAccepted) {
  app::FdirThresholds th;
  th.sigma_cycles = 7.0;
  CHECK(app::make_fdir_thresholds(1e-6, std::numeric_limits<double>::infinity(), &th) ==
        Status::InvalidArgument);
  CHECK(app::make_fdir_thresholds(1e-6, std::numeric_limits<double>::quiet_NaN(), &th) ==
        Status::InvalidArgument);
  CHECK(app::make_fdir_thresholds(1e-6, -0.03, &th) == Status::InvalidArgument);
  DOUBLES_EQUAL(7.0, th.sigma_cycles, 0.0);  // untouched
  CHECK(app::make_fdir_thresholds(0.5, 0.03, &th) == Status::Ok);
  CHECK_TRUE(th.enabled);
  DOUBLES_EQUAL(0.454936, th.chi2[1], 1e-5);  // the chi-square median, 1 degree of freedom
}
