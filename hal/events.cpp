#include "hal/events.hpp"

namespace gpsatt::hal {

const char* event_text(std::uint16_t id) {
  switch (static_cast<EventId>(id)) {
    case EventId::Boot:
      return "boot";
    case EventId::CalibrationModeSet:
      return "calibration mode set";
    case EventId::CalibrationRestarted:
      return "calibration restarted";
    case EventId::HiddenUnitsSet:
      return "hidden units set";
    case EventId::InertialEpochSet:
      return "inertial epoch set";
    case EventId::WindowFull:
      return "calibration window full";
    case EventId::TrainingStarted:
      return "training started";
    case EventId::TrainingConverged:
      return "training converged";
    case EventId::TrainingFailed:
      return "training failed";
    case EventId::NetworkActivated:
      return "network activated";
    case EventId::PacketRejected:
      return "packet rejected";
    case EventId::CommandRefused:
      return "command refused";
    case EventId::AttitudeUnavailable:
      return "attitude unavailable";
    case EventId::EphemerisMissing:
      return "ephemeris missing";
    case EventId::ParametersInvalid:
      return "parameters invalid";
    case EventId::LinkError:
      return "link error";
    case EventId::FrameOverrun:
      return "frame overrun";
    case EventId::EpochsMissing:
      return "measurement epochs missing";
    case EventId::NavigationMissing:
      return "no fresh receiver position: epoch not processed";
    case EventId::IdentityAccepted:
      return "calibration ended with the identity: no network improves the raw LOS";
  }
  return "unknown";
}

}  // namespace gpsatt::hal
