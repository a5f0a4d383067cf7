// The LOS from the usable baselines only (los::estimate_los_from, issue 11:
// a slave antenna lost): any two non-collinear baselines give the LOS with
// the unit-norm constraint; all three are estimate_los exactly; fewer, or a
// collinear pair, are refused with their own reason and counter.
#include "fsw/core/constants.hpp"
#include "fsw/los/los.hpp"
#include "tests/los/los_helpers.hpp"

#include <cmath>
#include <cstring>
#include <limits>

#include "CppUTest/TestHarness.h"

using namespace gpsatt;
using namespace gpsatt::los;
namespace c = gpsatt::constants;

namespace {

using gpsatt::los::test::exact_sd;
using gpsatt::los::test::los_at;

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// File scope: 16-byte aligned Eigen members on the Cortex-M7 (test_los.cpp).
ArrayParams g_params;
LosGeometry g_geometry;

}  // namespace

TEST_GROUP(LosBaselines){void setup() override{
    g_params.baselines_m = {Vec3(0.7, 0.2, 0.0), Vec3(-0.3, 1.2, 0.0), Vec3(0.9, -0.8, 0.0)};
g_params.line_bias_cycles = {0.13, -0.27, 0.41};
CHECK(make_geometry(g_params, &g_geometry) == Status::Ok);
}
}
;

TEST(LosBaselines, AnyTwoNonCollinearBaselinesRecoverTheLos) {
  const BaselineMask pairs[3] = {0x06, 0x05, 0x03};  // baseline 1, 2, 3 left out
  for (int a = 0; a < 12; ++a) {
    for (int e = 0; e < 8; ++e) {
      const Vec3 u = los_at(0.52 * a, (16.0 + 10.5 * e) * c::kDegToRad);
      for (std::size_t k = 0; k < 3; ++k) {
        PerBaseline sd = exact_sd(g_params, u);
        sd[k] = std::numeric_limits<double>::quiet_NaN();  // the lost one is never read
        LosEstimate est;
        CHECK(estimate_los_from(g_geometry, sd, pairs[k], &est) == Status::Ok);
        CHECK(est.reason == LosReject::None);
        CHECK((est.u - u).norm() < 1e-12);
        DOUBLES_EQUAL(0.0, est.residual_m, 0.0);
      }
    }
  }
}

TEST(LosBaselines, AllThreeAreTheLeastSquaresBitForBit) {
  const Vec3 u = los_at(1.1, 0.7);
  PerBaseline sd = exact_sd(g_params, u);
  sd[1] += 0.01;  // an inconsistent baseline: the residual shows it
  LosEstimate a, b;
  CHECK(estimate_los(g_geometry, sd, &a) == Status::Ok);
  CHECK(estimate_los_from(g_geometry, sd, kAllBaselines, &b) == Status::Ok);
  for (int i = 0; i < 3; ++i) {
    CHECK(same_bits(a.u(i), b.u(i)));
  }
  CHECK(same_bits(a.residual_m, b.residual_m));
  CHECK(a.residual_m > 1e-4);
}

TEST(LosBaselines, OneBaselineOrACollinearPairIsTooFew) {
  const PerBaseline sd = exact_sd(g_params, los_at(0.3, 1.0));
  LosCounters counters;
  const BaselineMask singles[4] = {0x00, 0x01, 0x02, 0x04};
  for (const BaselineMask m : singles) {
    LosEstimate est;
    CHECK(estimate_los_from(g_geometry, sd, m, &est) == Status::Rejected);
    CHECK(est.reason == LosReject::TooFewBaselines);
    count(est, &counters);
  }
  UNSIGNED_LONGS_EQUAL(4, counters.too_few_baselines);
  UNSIGNED_LONGS_EQUAL(0, counters.accepted);
  // Baselines 1 and 3 collinear (3 = 2 x 1): that pair cannot give (ux, uy),
  // the pairs with baseline 2 still can.
  ArrayParams p = g_params;
  p.baselines_m[2] = 2.0 * p.baselines_m[0];
  LosGeometry g;
  CHECK(make_geometry(p, &g) == Status::Ok);
  const PerBaseline sd2 = exact_sd(p, los_at(0.3, 1.0));
  LosEstimate est;
  CHECK(estimate_los_from(g, sd2, 0x05, &est) == Status::Rejected);
  CHECK(est.reason == LosReject::TooFewBaselines);
  CHECK(estimate_los_from(g, sd2, 0x03, &est) == Status::Ok);
  CHECK((est.u - los_at(0.3, 1.0)).norm() < 1e-12);
}

TEST(LosBaselines, TwoBaselinesKeepEveryOtherRefusal) {
  LosEstimate est;
  PerBaseline sd = exact_sd(g_params, los_at(0.3, 1.0));
  sd[0] = 2e6;
  CHECK(estimate_los_from(g_geometry, sd, 0x03, &est) == Status::Rejected);
  CHECK(est.reason == LosReject::NotFinite);
  sd = exact_sd(g_params, los_at(0.3, 5.0 * c::kDegToRad));  // below the mask
  CHECK(estimate_los_from(g_geometry, sd, 0x06, &est) == Status::Rejected);
  CHECK(est.reason == LosReject::BelowMask);
  sd = {50.0, 50.0, 50.0};  // no unit vector fits
  CHECK(estimate_los_from(g_geometry, sd, 0x05, &est) == Status::Rejected);
  CHECK(est.reason == LosReject::OutsideUnitDisk);
  LosGeometry none;
  CHECK(estimate_los_from(none, sd, 0x05, &est) == Status::NotReady);
  CHECK(est.reason == LosReject::NotConfigured);
  CHECK(estimate_los_from(g_geometry, sd, 0x05, nullptr) == Status::InvalidArgument);
}
