#include "fsw/app/params.hpp"

#include <cmath>
#include <limits>

#include "CppUTest/TestHarness.h"

using namespace gpsatt;
using namespace gpsatt::app;
using namespace gpsatt::param;

namespace {
Id check(const Params& p) {
  Id f = Id::None;
  (void)validate_params(p, &f);  // the field tells
  return f;
}
}  // namespace

TEST_GROUP(Params){};

TEST(Params, DefaultTableIsValid) {
  Params p;
  Id f = Id::LmRule;
  CHECK(validate_params(p, &f) == Status::Ok);
  CHECK(f == Id::None);
}

TEST(Params, AcceptsTheEdgesOfEveryRange) {
  Params p;
  p.hidden_units = 1;
  p.window_epochs = 1;
  p.validation_stride = 0;
  p.min_channels = 12;
  CHECK(check(p) == Id::None);
  p.hidden_units = 80;
  p.window_epochs = 288;
  p.validation_stride = 2;
  p.min_channels = 2;
  CHECK(check(p) == Id::None);
}

TEST(Params, RejectsBaselinesOutOfThePlaneOrCollinear) {
  Params p;
  p.array.baselines_m[0] = Vec3(1.0, 0.0, 0.1);
  CHECK(check(p) == Id::Baselines);
  p = Params{};
  p.array.baselines_m[1] = Vec3(2.0, 0.0, 0.0);
  CHECK(check(p) == Id::Baselines);
  p = Params{};
  p.array.baselines_m[2] = Vec3(std::numeric_limits<double>::infinity(), 0.0, 0.0);
  CHECK(check(p) == Id::Baselines);
}

TEST(Params, RejectsEachOutOfRangeField) {
  Params p;
  p.array.line_bias_cycles[1] = std::numeric_limits<double>::infinity();
  CHECK(check(p) == Id::LineBias);
  p = Params{};
  p.ephemeris_max_age_s = 10.0;
  CHECK(check(p) == Id::EphemerisMaxAge);
  p = Params{};
  p.navigation_max_age_s = -1.0;
  CHECK(check(p) == Id::NavigationMaxAge);
  p = Params{};
  p.los_sigma_rad = 1.0;
  CHECK(check(p) == Id::LosSigma);
  p = Params{};
  p.min_channels = 1;
  CHECK(check(p) == Id::MinChannels);
  p = Params{};
  p.calibration_mode = static_cast<gpsatt::modes::CalibrationMode>(7);
  CHECK(check(p) == Id::CalibrationMode);
  p = Params{};
  p.hidden_units = 0;
  CHECK(check(p) == Id::HiddenUnits);
  p.hidden_units = 81;
  CHECK(check(p) == Id::HiddenUnits);
  p = Params{};
  p.window_epochs = 289;
  CHECK(check(p) == Id::WindowEpochs);
  p = Params{};
  p.validation_stride = 1;
  CHECK(check(p) == Id::ValidationStride);
  p = Params{};
  p.lm.mu_initial = -1.0;
  CHECK(check(p) == Id::LmMuInitial);
  p = Params{};
  p.lm.mu_min = 1.0;  // above mu_initial: the rule across rows
  CHECK(check(p) == Id::LmMuMin);
  p = Params{};
  p.lm.max_iterations = 10001;
  CHECK(check(p) == Id::LmMaxIterations);
  p = Params{};
  p.lm_iterations_per_frame = 0;
  CHECK(check(p) == Id::LmIterationsPerFrame);
  p = Params{};
  p.max_outer_iterations = 0;
  CHECK(check(p) == Id::MaxOuterIterations);
  p = Params{};
  p.outer_attitude_tolerance_rad = std::numeric_limits<double>::quiet_NaN();
  CHECK(check(p) == Id::OuterAttitudeTolerance);
  p = Params{};
  p.outer_loss_tolerance = 2.0;
  CHECK(check(p) == Id::OuterLossTolerance);
  p = Params{};
  p.calibrator_model = static_cast<gpsatt::calib::CalibratorKind>(2);
  CHECK(check(p) == Id::CalibratorModel);
  p = Params{};
  p.rbf_spacing = 0.09;  // finer than the centre capacity allows
  CHECK(check(p) == Id::RbfSpacing);
  p = Params{};
  p.rbf_ridge = -1e-6;
  CHECK(check(p) == Id::RbfRidge);
  p = Params{};
  p.rbf_cg_iterations = 0;
  CHECK(check(p) == Id::RbfCgIterations);
  p = Params{};
  p.fdir_false_alarm = 0.02;
  CHECK(check(p) == Id::FdirFalseAlarm);
  p = Params{};
  p.fdir_false_alarm = 0.0;  // off
  CHECK(check(p) == Id::None);
  p = Params{};
  p.fdir_sd_sigma_cycles = 0.0;
  CHECK(check(p) == Id::FdirSdSigma);
}

TEST(Params, NullFieldPointerIsAllowed) {
  Params p;
  p.hidden_units = 0;
  CHECK(validate_params(p, nullptr) == Status::InvalidArgument);
}

TEST(Params, AnIntegerRowRefusesAFractionARealRowDoesNot) {
  // What the typed Params fields cannot carry, a parameter file's number can.
  CHECK_TRUE(valid(Id::HiddenUnits, 2.0));
  CHECK_FALSE(valid(Id::HiddenUnits, 2.5));
  CHECK_FALSE(valid(Id::CalibrationMode, 0.5));  // a choice's code is whole too
  CHECK_TRUE(valid(Id::EphemerisMaxAge, 60.5));
}
