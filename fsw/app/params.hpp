// The flight module's parameter table: every tunable value, its unit and its
// default, validated by a pure function before it is applied (configure()).
#pragma once

#include "fsw/calib/levenberg_marquardt.hpp"
#include "fsw/core/capacities.hpp"
#include "fsw/core/status.hpp"
#include "fsw/los/los.hpp"

#include <cstddef>
#include <cstdint>

namespace gpsatt::app {

enum class CalibrationMode : std::uint8_t {
  Known = 0,    // ATTITUDE_REFERENCE packets give the attitude of each window epoch
  Unknown = 1,  // the attitude is estimated inside the calibration loop (on board)
};

struct Params {
  // The antenna array (body frame): slave minus master, m; line biases, cycles.
  los::ArrayParams array{{Vec3(1.0, 0.0, 0.0), Vec3(0.0, 1.0, 0.0), Vec3(1.0, 1.0, 0.0)},
                         {0.0, 0.0, 0.0}};
  double ephemeris_max_age_s = 4.0 * 3600.0;  // s, largest |t - toe| a position may use
  double navigation_max_age_s = 1.0;          // s, receiver position must be this fresh
  double los_sigma_rad = 5.0e-4;              // rad, LOS noise for the covariance figure
  std::uint8_t min_channels = 2;              // LOS needed for an attitude (>= 2)

  CalibrationMode calibration_mode = CalibrationMode::Unknown;
  std::uint8_t hidden_units = 40;       // 1..cap::kMaxHiddenUnits
  std::uint64_t network_seed = 1;       // Nguyen-Widrow initialisation
  std::uint16_t window_epochs = 288;    // epochs collected before training, 1..cap::kWindowEpochs
  std::uint16_t validation_stride = 5;  // every k-th sample held out (0: none, never 1)
  // Levenberg-Marquardt settings of the flight calibration (positional, in
  // the order of calib::LmSettings): Nielsen's damping rule, mu0 0.01 as in
  // the thesis, at most 300 iterations, and the validation subset keeping the
  // best weights without stopping early (300 rises allowed): measured better
  // than trainlm's 100 iterations / max_fail 6 on every seed tried
  // (docs/calibration-results.md).
  calib::LmSettings lm{
      calib::DampingRule::Nielsen, 0.01, 0.1, 10.0, 1e-20, 1e10, 0.0, 1e-14, 300, 300};
  std::uint16_t lm_iterations_per_frame =
      50;  // bounded work in one 300 s frame, >= 1 (about 5 s host CPU)
  std::uint16_t max_outer_iterations = 3;        // unknown mode: attitude/train loops, >= 1
  double outer_attitude_tolerance_rad = 1.0e-6;  // unknown mode: stop when attitudes move less
  double outer_loss_tolerance = 1.0e-3;  // unknown mode: ... and the loss changes less (relative)
};

// Index of the first invalid field, for the ParametersInvalid event.
enum class ParamField : std::uint8_t {
  None = 0,
  Baselines,
  LineBias,
  EphemerisMaxAge,
  NavigationMaxAge,
  LosSigma,
  MinChannels,
  CalibrationMode,
  HiddenUnits,
  WindowEpochs,
  ValidationStride,
  LmSettings,
  LmIterationsPerFrame,
  MaxOuterIterations,
  OuterAttitudeTolerance,
  OuterLossTolerance,
};

// Pure: Ok when every field is in range; otherwise InvalidArgument and the
// first bad field in *bad (which may be null).
[[nodiscard]] Status validate_params(const Params& p, ParamField* bad);

}  // namespace gpsatt::app
