#include "fsw/app/params.hpp"

#include <cmath>
#include <limits>

#include "CppUTest/TestHarness.h"

using gpsatt::Status;
using gpsatt::Vec3;
using gpsatt::app::ParamField;
using gpsatt::app::Params;
using gpsatt::app::validate_params;

namespace {
ParamField check(const Params& p) {
  ParamField f = ParamField::None;
  (void)validate_params(p, &f);  // the field tells
  return f;
}
}  // namespace

TEST_GROUP(Params){};

TEST(Params, DefaultTableIsValid) {
  Params p;
  ParamField f = ParamField::LmSettings;
  CHECK(validate_params(p, &f) == Status::Ok);
  CHECK(f == ParamField::None);
}

TEST(Params, AcceptsTheEdgesOfEveryRange) {
  Params p;
  p.hidden_units = 1;
  p.window_epochs = 1;
  p.validation_stride = 0;
  p.min_channels = 12;
  CHECK(check(p) == ParamField::None);
  p.hidden_units = 80;
  p.window_epochs = 288;
  p.validation_stride = 2;
  p.min_channels = 2;
  CHECK(check(p) == ParamField::None);
}

TEST(Params, RejectsBaselinesOutOfThePlaneOrCollinear) {
  Params p;
  p.array.baselines_m[0] = Vec3(1.0, 0.0, 0.1);
  CHECK(check(p) == ParamField::Baselines);
  p = Params{};
  p.array.baselines_m[1] = Vec3(2.0, 0.0, 0.0);
  CHECK(check(p) == ParamField::Baselines);
  p = Params{};
  p.array.baselines_m[2] = Vec3(std::numeric_limits<double>::infinity(), 0.0, 0.0);
  CHECK(check(p) == ParamField::Baselines);
}

TEST(Params, RejectsEachOutOfRangeField) {
  Params p;
  p.array.line_bias_cycles[1] = std::numeric_limits<double>::infinity();
  CHECK(check(p) == ParamField::LineBias);
  p = Params{};
  p.ephemeris_max_age_s = 10.0;
  CHECK(check(p) == ParamField::EphemerisMaxAge);
  p = Params{};
  p.navigation_max_age_s = -1.0;
  CHECK(check(p) == ParamField::NavigationMaxAge);
  p = Params{};
  p.los_sigma_rad = 1.0;
  CHECK(check(p) == ParamField::LosSigma);
  p = Params{};
  p.min_channels = 1;
  CHECK(check(p) == ParamField::MinChannels);
  p = Params{};
  p.calibration_mode = static_cast<gpsatt::app::CalibrationMode>(7);
  CHECK(check(p) == ParamField::CalibrationMode);
  p = Params{};
  p.hidden_units = 0;
  CHECK(check(p) == ParamField::HiddenUnits);
  p.hidden_units = 81;
  CHECK(check(p) == ParamField::HiddenUnits);
  p = Params{};
  p.window_epochs = 289;
  CHECK(check(p) == ParamField::WindowEpochs);
  p = Params{};
  p.validation_stride = 1;
  CHECK(check(p) == ParamField::ValidationStride);
  p = Params{};
  p.lm.mu_initial = -1.0;
  CHECK(check(p) == ParamField::LmSettings);
  p = Params{};
  p.lm_iterations_per_frame = 0;
  CHECK(check(p) == ParamField::LmIterationsPerFrame);
  p = Params{};
  p.max_outer_iterations = 0;
  CHECK(check(p) == ParamField::MaxOuterIterations);
  p = Params{};
  p.outer_attitude_tolerance_rad = std::numeric_limits<double>::quiet_NaN();
  CHECK(check(p) == ParamField::OuterAttitudeTolerance);
  p = Params{};
  p.outer_loss_tolerance = 2.0;
  CHECK(check(p) == ParamField::OuterLossTolerance);
}

TEST(Params, NullFieldPointerIsAllowed) {
  Params p;
  p.hidden_units = 0;
  CHECK(validate_params(p, nullptr) == Status::InvalidArgument);
}
