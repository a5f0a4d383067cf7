#include "fsw/modes/mode_machine.hpp"

namespace gpsatt::modes {

void ModeMachine::init() {
  mode_ = Mode::Collect;
  counters_ = ModeCounters{};
}

void ModeMachine::go(Mode m) {
  if (m != mode_) {
    ++counters_.transitions;
  }
  mode_ = m;
}

Status ModeMachine::window_full() {
  if (mode_ != Mode::Collect) {
    ++counters_.refused;
    return Status::Rejected;
  }
  ++counters_.trainings_started;
  go(Mode::Train);
  return Status::Ok;
}

Status ModeMachine::training_finished(Training result) {
  if (mode_ != Mode::Train) {
    ++counters_.refused;
    return Status::Rejected;
  }
  if (result == Training::Succeeded) {
    ++counters_.trainings_succeeded;
    go(Mode::Correct);
  } else {
    ++counters_.trainings_failed;
    go(Mode::Collect);
  }
  return Status::Ok;
}

Status ModeMachine::calibration_loaded() {
  if (mode_ == Mode::Train) {
    ++counters_.refused;
    return Status::Rejected;
  }
  go(Mode::Correct);
  return Status::Ok;
}

void ModeMachine::restart() {
  ++counters_.restarts;
  go(Mode::Collect);
}

const char* mode_name(Mode m) {
  return hal::enum_name(kModeNames, m);
}

}  // namespace gpsatt::modes
