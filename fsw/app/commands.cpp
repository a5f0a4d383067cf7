// The telecommands (ICD section 4.2): one function a command, each saying
// whether it accepted the command. The decoder has checked every field
// already; a command can still be refused in the module's current state
// (counted, CommandRefused).
#include "fsw/app/convert.hpp"
#include "fsw/app/flight_module.hpp"

namespace gpsatt::app {

void FlightModule::on_telecommand(const hal::Telecommand& tc) {
  bool accepted = false;
  switch (tc.opcode) {
    case hal::Opcode::SetCalibrationMode:
      accepted = cmd_set_calibration_mode(tc);
      break;
    case hal::Opcode::RestartCalibration:
      accepted = cmd_restart_calibration(tc);
      break;
    case hal::Opcode::SetHiddenUnits:
      accepted = cmd_set_hidden_units(tc);
      break;
    case hal::Opcode::SetInertialEpoch:
      accepted = cmd_set_inertial_epoch(tc);
      break;
    case hal::Opcode::DumpTable:
      accepted = cmd_dump_table(tc);  // table.cpp
      break;
  }
  if (accepted) {
    ++counters_.commands_accepted;
  } else {
    ++counters_.commands_refused;
    tm_.event<hal::EventId::CommandRefused>(tc.time, tc.opcode);
  }
}

// Known or unknown attitude; a change restarts the calibration.
bool FlightModule::cmd_set_calibration_mode(const hal::Telecommand& tc) {
  if (!param::valid(param::Id::CalibrationMode, tc.arg)) {
    return false;  // the decoder's range (ICD 4.2) is the table's: never here
  }
  const auto mode = static_cast<CalibrationMode>(tc.arg);  // the table's code
  if (mode != params_.calibration_mode) {
    params_.calibration_mode = mode;
    (void)controller_.set_calibration_mode(mode);  // valid: checked above
    tm_.event<hal::EventId::CalibrationRestarted>(tc.time);
  }
  tm_.event<hal::EventId::CalibrationModeSet>(tc.time, tc.arg);
  return true;
}

// Back to COLLECT with an empty window; the active network keeps correcting.
bool FlightModule::cmd_restart_calibration(const hal::Telecommand& tc) {
  controller_.restart();
  tm_.event<hal::EventId::CalibrationRestarted>(tc.time);
  return true;
}

// A new network size (it restarts from the identity); refused while training.
bool FlightModule::cmd_set_hidden_units(const hal::Telecommand& tc) {
  if (controller_.mode() == modes::Mode::Train || !param::valid(param::Id::HiddenUnits, tc.arg)) {
    return false;  // never resize a network being trained
  }
  if (tc.arg != params_.hidden_units) {
    params_.hidden_units = tc.arg;
    (void)controller_.set_hidden_units(tc.arg);  // range checked above
  }
  tm_.event<hal::EventId::HiddenUnitsSet>(tc.time, tc.arg);
  return true;
}

// The instant the inertial frame coincides with ECEF (ICD section 1).
bool FlightModule::cmd_set_inertial_epoch(const hal::Telecommand& tc) {
  inputs_.inertial_epoch = to_gps_time(tc.epoch);
  inputs_.have_inertial_epoch = true;
  tm_.event<hal::EventId::InertialEpochSet>(tc.time, tc.epoch.week, inputs_.inertial_epoch.sow);
  return true;
}

}  // namespace gpsatt::app
