// Event identifiers of the EVENTS telemetry packet (ICD section 5.4) and
// their text, shared by the flight module (which raises them) and gpsatt-tm
// (which prints them). Add new ids at the end; never renumber.
#pragma once

#include <cstdint>

namespace gpsatt::hal {

enum class EventId : std::uint16_t {
  Boot = 1,                // flight module initialised
  CalibrationModeSet = 2,  // arg0 = mode (0 known, 1 unknown)
  CalibrationRestarted = 3,
  HiddenUnitsSet = 4,        // arg0 = hidden units
  InertialEpochSet = 5,      // arg0 = week, arg1 = tow s
  WindowFull = 6,            // arg0 = epochs
  TrainingStarted = 7,       // arg0 = samples
  TrainingConverged = 8,     // arg0 = loss, arg1 = LM iterations
  TrainingFailed = 9,        // arg0 = loss, arg1 = LM iterations
  NetworkActivated = 10,     // arg0 = validation loss
  PacketRejected = 11,       // arg0 = DecodeStatus, arg1 = count of that reason
  CommandRefused = 12,       // arg0 = opcode
  AttitudeUnavailable = 13,  // arg0 = n_sv
  EphemerisMissing = 14,     // arg0 = PRN
  ParametersInvalid = 15,    // arg0 = parameter index
  LinkError = 16,            // arg0 = HalStatus
  FrameOverrun = 17,         // arg0 = frame execution time, us
  EpochsMissing = 18,        // arg0 = epochs missing in the gap before this one
  NavigationMissing = 19,    // arg0 = age of the last receiver position, s
  IdentityAccepted = 20,     // arg0 = validation loss: no network improves the raw LOS
};

// The event's fixed text ("unknown" for an id not in the table).
const char* event_text(std::uint16_t id);

}  // namespace gpsatt::hal
