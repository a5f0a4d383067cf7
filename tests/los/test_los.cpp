// LOS: least squares of eq. 3.9 from exact single differences, the mask and
// its rejections, the stereographic projection.
#include "fsw/core/constants.hpp"
#include "fsw/los/los.hpp"
#include "tests/los/los_helpers.hpp"

#include <cmath>
#include <limits>

#include "CppUTest/TestHarness.h"

using namespace gpsatt;
using namespace gpsatt::los;
namespace c = gpsatt::constants;

namespace {

ArrayParams square_array() {
  ArrayParams p;
  p.baselines_m = {Vec3(1.0, 0.0, 0.0), Vec3(0.0, 1.0, 0.0), Vec3(1.0, 1.0, 0.0)};
  p.line_bias_cycles = {0.13, -0.27, 0.41};
  return p;
}

using gpsatt::los::test::exact_sd;
using gpsatt::los::test::los_at;

// File scope, not fixture members: LosGeometry holds 16-byte aligned Eigen
// matrices on the Cortex-M7, and CppUTest allocates fixtures with its own
// operator new, which knows no over-aligned types.
ArrayParams g_params;
LosGeometry g_geometry;

}  // namespace

TEST_GROUP(Los) {
  ArrayParams& params = g_params;
  LosGeometry& geometry = g_geometry;
  void setup() override {
    params = square_array();
    CHECK(gpsatt::los::make_geometry(params, &geometry) == Status::Ok);
  }
};

TEST(Los, RecoversTheLosFromExactSingleDifferencesTo1e12) {
  for (int a = 0; a < 12; ++a) {
    for (int e = 0; e < 8; ++e) {
      const Vec3 u = los_at(0.52 * a, (16.0 + 10.5 * e) * c::kDegToRad);
      LosEstimate est;
      CHECK(gpsatt::los::estimate_los(geometry, exact_sd(params, u), &est) == Status::Ok);
      CHECK(est.reason == LosReject::None);
      CHECK((est.u - u).norm() < 1e-12);
      CHECK(est.residual_m < 1e-12);
    }
  }
}

TEST(Los, RecoversTheLosForAnIrregularArray) {
  ArrayParams p;
  p.baselines_m = {Vec3(0.7, 0.2, 0.0), Vec3(-0.3, 1.2, 0.0), Vec3(0.9, -0.8, 0.0)};
  p.line_bias_cycles = {0.0, 0.5, -0.5};
  LosGeometry g;
  CHECK(gpsatt::los::make_geometry(p, &g) == Status::Ok);
  const Vec3 u = los_at(2.0, 40.0 * c::kDegToRad);
  LosEstimate est;
  CHECK(gpsatt::los::estimate_los(g, exact_sd(p, u), &est) == Status::Ok);
  CHECK((est.u - u).norm() < 1e-12);
}

TEST(Los, ResidualShowsAnInconsistentBaseline) {
  const Vec3 u = los_at(1.0, 60.0 * c::kDegToRad);
  PerBaseline sd = exact_sd(params, u);
  sd[2] += 0.01;  // 1.9 mm on the diagonal baseline only
  LosEstimate est;
  CHECK(gpsatt::los::estimate_los(geometry, sd, &est) == Status::Ok);
  CHECK(est.residual_m > 1e-3);
}

TEST(Los, RejectsALosBelowTheFifteenDegreeMask) {
  LosEstimate est;
  const Vec3 low = los_at(0.3, 14.9 * c::kDegToRad);
  CHECK(gpsatt::los::estimate_los(geometry, exact_sd(params, low), &est) == Status::Rejected);
  CHECK(est.reason == LosReject::BelowMask);
  const Vec3 high = los_at(0.3, 15.1 * c::kDegToRad);
  CHECK(gpsatt::los::estimate_los(geometry, exact_sd(params, high), &est) == Status::Ok);
}

TEST(Los, RejectsAFitOutsideTheUnitDisk) {
  // Path differences of a "LOS" (1.2, 0, 0): no unit vector has them.
  PerBaseline sd{};
  for (std::size_t i = 0; i < 3; ++i) {
    sd[i] = 1.2 * params.baselines_m[i].x() / c::kL1Wavelength + params.line_bias_cycles[i];
  }
  LosEstimate est;
  CHECK(gpsatt::los::estimate_los(geometry, sd, &est) == Status::Rejected);
  CHECK(est.reason == LosReject::OutsideUnitDisk);
}

TEST(Los, RejectsNonFiniteAndAbsurdSingleDifferences) {
  LosEstimate est;
  PerBaseline sd{0.0, std::numeric_limits<double>::quiet_NaN(), 0.0};
  CHECK(gpsatt::los::estimate_los(geometry, sd, &est) == Status::Rejected);
  CHECK(est.reason == LosReject::NotFinite);
  sd = {0.0, 0.0, 1e9};
  CHECK(gpsatt::los::estimate_los(geometry, sd, &est) == Status::Rejected);
  CHECK(est.reason == LosReject::NotFinite);
}

TEST(Los, CountsEachOutcome) {
  gpsatt::los::LosCounters counters;
  LosEstimate est;
  (void)gpsatt::los::estimate_los(geometry, exact_sd(params, los_at(0.0, 1.0)), &est);
  gpsatt::los::count(est, &counters);
  (void)gpsatt::los::estimate_los(geometry, exact_sd(params, los_at(0.0, 0.1)), &est);
  gpsatt::los::count(est, &counters);
  UNSIGNED_LONGS_EQUAL(1, counters.accepted);
  UNSIGNED_LONGS_EQUAL(1, counters.below_mask);
}

TEST(Los, UnconfiguredGeometryIsNotReady) {
  const LosGeometry none;
  LosEstimate est;
  CHECK(gpsatt::los::estimate_los(none, PerBaseline{}, &est) == Status::NotReady);
  CHECK(est.reason == LosReject::NotConfigured);
}

TEST(Los, RefusesCollinearOrNonFiniteBaselines) {
  ArrayParams p = square_array();
  p.baselines_m = {Vec3(1.0, 1.0, 0.0), Vec3(2.0, 2.0, 0.0), Vec3(-0.5, -0.5, 0.0)};
  LosGeometry g;
  CHECK(gpsatt::los::make_geometry(p, &g) == Status::Singular);
  CHECK_FALSE(g.valid);
  p = square_array();
  p.line_bias_cycles[1] = std::numeric_limits<double>::infinity();
  CHECK(gpsatt::los::make_geometry(p, &g) == Status::NotFinite);
}

TEST_GROUP(Stereographic){};

// method.md quotes 1.5345: 2 cos 15 / (1 + sin 15) = 1.534654..., which that
// figure truncates; the check is against the exact value and an identity.
TEST(Stereographic, MaskRadiusIs1Point53465) {
  DOUBLES_EQUAL(1.53465, gpsatt::los::mask_radius(), 1e-5);
  DOUBLES_EQUAL(2.0 * std::tan(0.25 * c::kPi - 0.5 * c::kMaskAngle), gpsatt::los::mask_radius(),
                1e-15);
  Vec2 xy;
  CHECK(gpsatt::los::to_stereographic(los_at(0.7, c::kMaskAngle), &xy) == Status::Ok);
  DOUBLES_EQUAL(gpsatt::los::mask_radius(), xy.norm(), 1e-15);
}

TEST(Stereographic, BoresightIsTheOriginAndTheHorizonRadiusTwo) {
  Vec2 xy;
  CHECK(gpsatt::los::to_stereographic(Vec3(0.0, 0.0, 1.0), &xy) == Status::Ok);
  CHECK(xy.norm() == 0.0);
  CHECK(gpsatt::los::to_stereographic(los_at(2.5, 0.0), &xy) == Status::Ok);
  DOUBLES_EQUAL(2.0, xy.norm(), 1e-15);
}

TEST(Stereographic, InverseUndoesTheProjection) {
  for (int a = 0; a < 10; ++a) {
    for (int e = 0; e < 10; ++e) {
      const Vec3 u = los_at(0.63 * a, (-80.0 + 17.0 * e) * c::kDegToRad);
      Vec2 xy;
      CHECK(gpsatt::los::to_stereographic(u, &xy) == Status::Ok);
      const Vec3 back = gpsatt::los::from_stereographic(xy);
      CHECK((back - u).norm() < 1e-14);
      DOUBLES_EQUAL(1.0, back.norm(), 1e-15);
    }
  }
}

TEST(Stereographic, RefusesTheAntipodeOfTheBoresight) {
  Vec2 xy;
  CHECK(gpsatt::los::to_stereographic(Vec3(0.0, 0.0, -1.0), &xy) == Status::InvalidArgument);
}
