// The calibration mode machine: COLLECT -> TRAIN -> CORRECT.
//
//   COLLECT  the calibration window fills, one epoch a frame
//   TRAIN    bounded Levenberg-Marquardt work each frame; raw attitude flows
//   CORRECT  a validated network corrects every new LOS
//
// Transitions are driven by the flight module (window full, training
// finished) and by telecommands (restart, switch known/unknown). A failed
// training goes back to COLLECT with a fresh window; the active network, if
// any, keeps correcting through every state until a better one replaces it.
// Commands that make no sense in the current state are refused and counted.
#pragma once

#include "hal/enum_names.hpp"
#include "fsw/core/status.hpp"

#include <cstdint>

namespace gpsatt::modes {

enum class Mode : std::uint8_t { Collect = 0, Train = 1, Correct = 2 };
inline constexpr const char* kModeNames[] = {"collect", "train", "correct"};
static_assert(hal::names_cover<Mode::Correct>(kModeNames),
              "kModeNames: one name a value, in value order");

enum class Training : std::uint8_t { Succeeded, Failed };

struct ModeCounters {
  std::uint32_t transitions = 0;
  std::uint32_t trainings_started = 0;
  std::uint32_t trainings_succeeded = 0;
  std::uint32_t trainings_failed = 0;
  std::uint32_t restarts = 0;
  std::uint32_t refused = 0;  // events that do not apply in the current mode
};

class ModeMachine {
 public:
  // Back to COLLECT; counters cleared.
  void init();

  Mode mode() const { return mode_; }

  // COLLECT -> TRAIN. Refused (Status::Rejected) in any other mode.
  Status window_full();

  // TRAIN -> CORRECT (succeeded) or COLLECT (failed). Refused outside TRAIN.
  Status training_finished(Training result);

  // COLLECT or CORRECT -> CORRECT: a calibration in force without a
  // training (restored at boot, or uploaded). Refused in TRAIN.
  Status calibration_loaded();

  // Any mode -> COLLECT (the window is to be cleared by the caller).
  void restart();

  const ModeCounters& counters() const { return counters_; }

 private:
  void go(Mode m);

  Mode mode_ = Mode::Collect;
  ModeCounters counters_{};
};

const char* mode_name(Mode m);

}  // namespace gpsatt::modes
