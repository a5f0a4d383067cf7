#include "fsw/modes/mode_machine.hpp"

#include "CppUTest/TestHarness.h"

using gpsatt::Status;
using gpsatt::modes::Mode;
using gpsatt::modes::ModeMachine;
using gpsatt::modes::Training;

TEST_GROUP(ModeMachine) {
  ModeMachine m;
  void setup() override {
    m.init();
  }
};

TEST(ModeMachine, StartsCollecting) {
  CHECK(m.mode() == Mode::Collect);
}

TEST(ModeMachine, FullWindowStartsTraining) {
  CHECK(m.window_full() == Status::Ok);
  CHECK(m.mode() == Mode::Train);
  UNSIGNED_LONGS_EQUAL(1, m.counters().trainings_started);
}

TEST(ModeMachine, SuccessfulTrainingCorrects) {
  CHECK(m.window_full() == Status::Ok);
  CHECK(m.training_finished(Training::Succeeded) == Status::Ok);
  CHECK(m.mode() == Mode::Correct);
  UNSIGNED_LONGS_EQUAL(2, m.counters().transitions);
}

TEST(ModeMachine, FailedTrainingCollectsAgain) {
  CHECK(m.window_full() == Status::Ok);
  CHECK(m.training_finished(Training::Failed) == Status::Ok);
  CHECK(m.mode() == Mode::Collect);
  UNSIGNED_LONGS_EQUAL(1, m.counters().trainings_failed);
}

TEST(ModeMachine, RefusesEventsThatDoNotApplyAndStaysPut) {
  CHECK(m.training_finished(Training::Succeeded) == Status::Rejected);
  CHECK(m.mode() == Mode::Collect);
  CHECK(m.window_full() == Status::Ok);
  CHECK(m.window_full() == Status::Rejected);
  CHECK(m.mode() == Mode::Train);
  UNSIGNED_LONGS_EQUAL(2, m.counters().refused);
}

TEST(ModeMachine, RestartFromAnyModeCollects) {
  CHECK(m.window_full() == Status::Ok);
  CHECK(m.training_finished(Training::Succeeded) == Status::Ok);
  m.restart();
  CHECK(m.mode() == Mode::Collect);
  m.restart();
  CHECK(m.mode() == Mode::Collect);
  UNSIGNED_LONGS_EQUAL(2, m.counters().restarts);
}

TEST(ModeMachine, ALoadedCalibrationIsRefusedWhileTrainingAndCorrectsOtherwise) {
  CHECK(m.window_full() == Status::Ok);
  CHECK(m.calibration_loaded() == Status::Rejected);
  CHECK(m.mode() == Mode::Train);
  UNSIGNED_LONGS_EQUAL(1, m.counters().refused);
  CHECK(m.training_finished(Training::Failed) == Status::Ok);
  CHECK(m.calibration_loaded() == Status::Ok);
  CHECK(m.mode() == Mode::Correct);
  UNSIGNED_LONGS_EQUAL(1, m.counters().refused);
}
