// The Levenberg-Marquardt solver's states and their names
// (levenberg_marquardt.hpp; the calibrator and telemetry report them).
#pragma once

#include "hal/enum_names.hpp"

#include <cstdint>

namespace gpsatt::calib {

enum class LmState : std::uint8_t {
  Idle,            // not started
  Running,         // more iterations to do
  LossGoal,        // training mse reached the goal
  GradientMin,     // gradient norm below the minimum
  DampingMax,      // mu exceeded mu_max without an improving step
  IterationLimit,  // max_iterations accepted steps done
  ValidationStop,  // validation mse rose max_validation_fails times in a row
  NotFinite,       // the model gave a non-finite value at the accepted parameters
};
inline constexpr const char* kLmStateNames[] = {
    "idle",        "running",         "loss-goal",       "gradient-min",
    "damping-max", "iteration-limit", "validation-stop", "not-finite"};
static_assert(hal::names_cover<LmState::NotFinite>(kLmStateNames),
              "kLmStateNames: one name a value, in value order");

constexpr const char* lm_state_name(LmState s) {
  return hal::enum_name(kLmStateNames, s);
}

}  // namespace gpsatt::calib
