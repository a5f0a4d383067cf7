// Stage calibrate: the calibration controller's frame (fsw/modes): COLLECT
// adds the epoch to the window, TRAIN runs its bounded LM work; what happened
// becomes events.
#include "fsw/app/convert.hpp"
#include "fsw/app/stages.hpp"

namespace gpsatt::app {

namespace {

void raise_outcome(const hal::GpsTime& t, const modes::FrameOutcome& o,
                   const modes::ControllerReport& r, telemetry::Telemetry* tm) {
  if (o.window_full) {
    tm->event<hal::EventId::WindowFull>(t, r.window_epochs);
  }
  if (o.training_started) {
    tm->event<hal::EventId::TrainingStarted>(t, o.training_samples, r.outer_iteration);
  }
  if (o.identity_accepted) {
    tm->event<hal::EventId::IdentityAccepted>(t, r.validation_loss);
  }
  if (o.network_activated) {
    tm->event<hal::EventId::NetworkActivated>(t, r.validation_loss);
  }
  if (o.converged) {
    tm->event<hal::EventId::TrainingConverged>(t, r.loss, r.lm_iterations, r.outer_iteration);
  }
  if (o.training_failed) {
    tm->event<hal::EventId::TrainingFailed>(t, r.loss, r.lm_iterations, o.rejection);
  }
}

}  // namespace

void calibrate(const EpochData& epoch, const ChannelSet& channels, bool suspect,
               modes::CalibrationController* controller, telemetry::Telemetry* tm) {
  modes::EpochObservation obs;
  obs.t_s = continuous_seconds(epoch.time);
  obs.has_reference = epoch.have_reference;
  obs.reference = epoch.reference;
  // An epoch whose attitude the FDIR found suspect: none of its samples
  // enters the window.
  const std::size_t n = suspect ? 0U : channels.n;
  for (std::size_t c = 0; c < n; ++c) {
    const ChannelData& ch = channels.channel[c];
    if (!ch.usable() || ch.baselines != los::kAllBaselines) {
      continue;  // a two-baseline LOS is not the one the network is trained on
    }
    modes::ObservedChannel& o = obs.channels[obs.n];
    o.prn = ch.prn;
    o.sd_cycles = ch.sd_cycles;
    o.ref = ch.ref;
    o.raw = ch.raw;
    ++obs.n;
  }
  modes::FrameOutcome outcome;
  controller->run_frame(obs, &outcome);
  raise_outcome(epoch.time, outcome, controller->report(), tm);
}

}  // namespace gpsatt::app
