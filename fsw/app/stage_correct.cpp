// Stage correct: with a calibration in force, the calibrated LOS of every
// usable channel and the attitude solved from them.
#include "fsw/app/stages.hpp"

namespace gpsatt::app {

void correct(const Params& params, modes::CalibrationController* controller, ChannelSet* channels,
             Solution* cal) {
  if (!controller->active()) {
    return;  // *cal as reset: not valid
  }
  for (std::size_t c = 0; c < channels->n; ++c) {
    ChannelData& ch = channels->channel[c];
    Vec3 u;
    // A two-baseline LOS (format 1, an antenna lost) has another error than
    // the three-baseline one the network learnt: raw attitude only.
    const bool full = ch.baselines == los::kAllBaselines;
    if (ch.usable() && full && controller->correct(ch.raw, &u) == Status::Ok) {
      ch.cal = u.normalized();
      ch.cal_valid = true;
    }
  }
  solve_attitude(*channels, true, params, cal);
}

}  // namespace gpsatt::app
