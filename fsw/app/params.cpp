#include "fsw/app/params.hpp"

#include "fsw/core/finite.hpp"

#include <cmath>

namespace gpsatt::app {

namespace {

ParamField first_bad(const Params& p) {
  for (std::size_t i = 0; i < cap::kBaselines; ++i) {
    const Vec3& a = p.array.baselines_m[i];
    if (!finite3(a) || a.norm() < 0.01 || a.norm() > 100.0 || std::fabs(a.z()) > 1e-9) {
      return ParamField::Baselines;  // coplanar array, 1 cm .. 100 m
    }
    if (!finite_in(p.array.line_bias_cycles[i], -1000.0, 1000.0)) {
      return ParamField::LineBias;
    }
  }
  // The baselines must span the antenna plane.
  const Vec3& a0 = p.array.baselines_m[0];
  const Vec3& a1 = p.array.baselines_m[1];
  if (std::fabs(a0.x() * a1.y() - a0.y() * a1.x()) < 1e-4 * a0.norm() * a1.norm()) {
    return ParamField::Baselines;
  }
  if (!finite_in(p.ephemeris_max_age_s, 60.0, 7.0 * 86400.0)) {
    return ParamField::EphemerisMaxAge;
  }
  if (!finite_in(p.navigation_max_age_s, 0.0, 3600.0)) {
    return ParamField::NavigationMaxAge;
  }
  if (!finite_in(p.los_sigma_rad, 0.0, 0.1)) {
    return ParamField::LosSigma;
  }
  if (p.min_channels < 2 || p.min_channels > cap::kMaxChannels) {
    return ParamField::MinChannels;
  }
  if (p.calibration_mode != CalibrationMode::Known &&
      p.calibration_mode != CalibrationMode::Unknown) {
    return ParamField::CalibrationMode;
  }
  if (p.hidden_units < 1 || p.hidden_units > cap::kMaxHiddenUnits) {
    return ParamField::HiddenUnits;
  }
  if (p.window_epochs < 1 || p.window_epochs > cap::kWindowEpochs) {
    return ParamField::WindowEpochs;
  }
  if (p.validation_stride == 1 || p.validation_stride > 100) {
    return ParamField::ValidationStride;
  }
  if (!calib::lm_settings_valid(p.lm) || p.lm.max_iterations < 1 || p.lm.max_iterations > 10000) {
    return ParamField::LmSettings;
  }
  if (p.lm_iterations_per_frame < 1 || p.lm_iterations_per_frame > 1000) {
    return ParamField::LmIterationsPerFrame;
  }
  if (p.max_outer_iterations < 1 || p.max_outer_iterations > 100) {
    return ParamField::MaxOuterIterations;
  }
  if (!finite_in(p.outer_attitude_tolerance_rad, 0.0, 0.1)) {
    return ParamField::OuterAttitudeTolerance;
  }
  if (!finite_in(p.outer_loss_tolerance, 0.0, 1.0)) {
    return ParamField::OuterLossTolerance;
  }
  return ParamField::None;
}

}  // namespace

Status validate_params(const Params& p, ParamField* bad) {
  const ParamField f = first_bad(p);
  if (bad != nullptr) {
    *bad = f;
  }
  return f == ParamField::None ? Status::Ok : Status::InvalidArgument;
}

}  // namespace gpsatt::app
