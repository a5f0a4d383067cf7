#include "fsw/app/health.hpp"

#include <cstddef>

namespace gpsatt::app {
namespace {

static_assert(kStageCount == 7,
              "a stage added or removed: its rows in hal/health.hpp and hal/health_table.cpp, "
              "its cases below");

constexpr std::size_t reject(hal::DecodeStatus s) {
  return hal::reject_index(s);
}

}  // namespace

// One case a field; no default, so -Wswitch (an error) names a field left out.
std::uint32_t health_value(hal::HealthField f, const HealthSources& s) {
  using F = hal::HealthField;
  switch (f) {
    case F::AcceptedMeasurement:
      return s.decoder.accepted[0];
    case F::AcceptedNavigation:
      return s.decoder.accepted[1];
    case F::AcceptedEphemeris:
      return s.decoder.accepted[2];
    case F::AcceptedAttitudeReference:
      return s.decoder.accepted[3];
    case F::AcceptedTelecommand:
      return s.decoder.accepted[4];
    case F::RejectedBadHeader:
      return s.decoder.rejected[reject(hal::DecodeStatus::BadHeader)];
    case F::RejectedUnknownApid:
      return s.decoder.rejected[reject(hal::DecodeStatus::UnknownApid)];
    case F::RejectedBadLength:
      return s.decoder.rejected[reject(hal::DecodeStatus::BadLength)];
    case F::RejectedCrcMismatch:
      return s.decoder.rejected[reject(hal::DecodeStatus::CrcMismatch)];
    case F::RejectedPrnOutOfRange:
      return s.decoder.rejected[reject(hal::DecodeStatus::PrnOutOfRange)];
    case F::RejectedDuplicatePrn:
      return s.decoder.rejected[reject(hal::DecodeStatus::DuplicatePrn)];
    case F::RejectedTooManyChannels:
      return s.decoder.rejected[reject(hal::DecodeStatus::TooManyChannels)];
    case F::RejectedNotFinite:
      return s.decoder.rejected[reject(hal::DecodeStatus::NotFinite)];
    case F::RejectedValueOutOfRange:
      return s.decoder.rejected[reject(hal::DecodeStatus::ValueOutOfRange)];
    case F::RejectedTimeNotIncreasing:
      return s.decoder.rejected[reject(hal::DecodeStatus::TimeNotIncreasing)];
    case F::BytesDiscarded:
      return s.decoder.bytes_discarded;
    case F::SeqMeasurementGaps:
      return s.decoder.sequence[0].gaps;
    case F::SeqMeasurementMissing:
      return s.decoder.sequence[0].missing;
    case F::SeqMeasurementRepeats:
      return s.decoder.sequence[0].repeats;
    case F::SeqMeasurementOutOfOrder:
      return s.decoder.sequence[0].out_of_order;
    case F::SeqNavigationGaps:
      return s.decoder.sequence[1].gaps;
    case F::SeqNavigationMissing:
      return s.decoder.sequence[1].missing;
    case F::SeqNavigationRepeats:
      return s.decoder.sequence[1].repeats;
    case F::SeqNavigationOutOfOrder:
      return s.decoder.sequence[1].out_of_order;
    case F::SeqEphemerisGaps:
      return s.decoder.sequence[2].gaps;
    case F::SeqEphemerisMissing:
      return s.decoder.sequence[2].missing;
    case F::SeqEphemerisRepeats:
      return s.decoder.sequence[2].repeats;
    case F::SeqEphemerisOutOfOrder:
      return s.decoder.sequence[2].out_of_order;
    case F::SeqAttitudeReferenceGaps:
      return s.decoder.sequence[3].gaps;
    case F::SeqAttitudeReferenceMissing:
      return s.decoder.sequence[3].missing;
    case F::SeqAttitudeReferenceRepeats:
      return s.decoder.sequence[3].repeats;
    case F::SeqAttitudeReferenceOutOfOrder:
      return s.decoder.sequence[3].out_of_order;
    case F::SeqTelecommandGaps:
      return s.decoder.sequence[4].gaps;
    case F::SeqTelecommandMissing:
      return s.decoder.sequence[4].missing;
    case F::SeqTelecommandRepeats:
      return s.decoder.sequence[4].repeats;
    case F::SeqTelecommandOutOfOrder:
      return s.decoder.sequence[4].out_of_order;
    case F::TmPacketsSent:
      return s.telemetry.packets_sent;
    case F::TmEncodeFailures:
      return s.telemetry.encode_failures;
    case F::TmWriteFailures:
      return s.telemetry.write_failures;
    case F::TmEventsSent:
      return s.telemetry.events_sent;
    case F::TmEventsSuppressed:
      return s.telemetry.events_suppressed;
    case F::TmEventsFailed:
      return s.telemetry.events_failed;
    case F::SchedFrames:
      return s.scheduler.frames;
    case F::SchedNominal:
      return s.scheduler.nominal;
    case F::SchedLate:
      return s.scheduler.late;
    case F::SchedGaps:
      return s.scheduler.gaps;
    case F::SchedMissingEpochs:
      return s.scheduler.missing_epochs;
    case F::SchedDuplicates:
      return s.scheduler.duplicates;
    case F::SchedBackwards:
      return s.scheduler.backwards;
    case F::SchedEarly:
      return s.scheduler.early;
    case F::SchedInvalid:
      return s.scheduler.invalid;
    case F::SchedFrameOverruns:
      return s.scheduler.overruns;
    case F::SchedStageOverruns:
      return s.scheduler.stage_overruns;
    case F::SchedStageFailures:
      return s.scheduler.stage_failures;
    case F::StageMeasureRuns:
      return s.stages[stage_index(Stage::Measure)].runs;
    case F::StageMeasureOverruns:
      return s.stages[stage_index(Stage::Measure)].overruns;
    case F::StageMeasureFailures:
      return s.stages[stage_index(Stage::Measure)].failures;
    case F::StageLosRuns:
      return s.stages[stage_index(Stage::Los)].runs;
    case F::StageLosOverruns:
      return s.stages[stage_index(Stage::Los)].overruns;
    case F::StageLosFailures:
      return s.stages[stage_index(Stage::Los)].failures;
    case F::StageRawAttitudeRuns:
      return s.stages[stage_index(Stage::RawAttitude)].runs;
    case F::StageRawAttitudeOverruns:
      return s.stages[stage_index(Stage::RawAttitude)].overruns;
    case F::StageRawAttitudeFailures:
      return s.stages[stage_index(Stage::RawAttitude)].failures;
    case F::StageCalibrateRuns:
      return s.stages[stage_index(Stage::Calibrate)].runs;
    case F::StageCalibrateOverruns:
      return s.stages[stage_index(Stage::Calibrate)].overruns;
    case F::StageCalibrateFailures:
      return s.stages[stage_index(Stage::Calibrate)].failures;
    case F::StageCorrectRuns:
      return s.stages[stage_index(Stage::Correct)].runs;
    case F::StageCorrectOverruns:
      return s.stages[stage_index(Stage::Correct)].overruns;
    case F::StageCorrectFailures:
      return s.stages[stage_index(Stage::Correct)].failures;
    case F::StageTelemetryRuns:
      return s.stages[stage_index(Stage::Telemetry)].runs;
    case F::StageTelemetryOverruns:
      return s.stages[stage_index(Stage::Telemetry)].overruns;
    case F::StageTelemetryFailures:
      return s.stages[stage_index(Stage::Telemetry)].failures;
    case F::StageHousekeepingRuns:
      return s.stages[stage_index(Stage::Housekeeping)].runs;
    case F::StageHousekeepingOverruns:
      return s.stages[stage_index(Stage::Housekeeping)].overruns;
    case F::StageHousekeepingFailures:
      return s.stages[stage_index(Stage::Housekeeping)].failures;
    case F::ModuleFrames:
      return s.module.frames;
    case F::ModuleEpochsRefused:
      return s.module.epochs_refused;
    case F::ModuleEpochsUnusable:
      return s.module.epochs_unusable;
    case F::ModuleNoInertialEpoch:
      return s.module.no_inertial_epoch;
    case F::ModuleNoNavigation:
      return s.module.no_navigation;
    case F::ModuleNoSolution:
      return s.module.no_solution;
    case F::ModuleRawSolutions:
      return s.module.raw_solutions;
    case F::ModuleCalSolutions:
      return s.module.cal_solutions;
    case F::ModuleCommandsAccepted:
      return s.module.commands_accepted;
    case F::ModuleCommandsRefused:
      return s.module.commands_refused;
    case F::ModuleAttitudeReferences:
      return s.module.attitude_references;
    case F::MeasureChannelsNotTracking:
      return s.module.measure.channels_not_tracking;
    case F::MeasureChannelsNoEphemeris:
      return s.module.measure.channels_no_ephemeris;
    case F::MeasureChannelsNoReference:
      return s.module.measure.channels_no_reference;
    case F::MeasureReferencesUnused:
      return s.module.measure.references_unused;
    case F::MeasureBaselinesExcluded:
      return s.module.measure.baselines_excluded;
    case F::MeasureChannelsReduced:
      return s.module.measure.channels_reduced;
    case F::MeasureChannelsUnsupported:
      return s.module.measure.channels_unsupported;
    case F::MeasureFormatChanges:
      return s.module.measure.format_changes;
    case F::LosAccepted:
      return s.module.los.accepted;
    case F::LosNotFinite:
      return s.module.los.not_finite;
    case F::LosOutsideUnitDisk:
      return s.module.los.outside_unit_disk;
    case F::LosBelowMask:
      return s.module.los.below_mask;
    case F::LosNotConfigured:
      return s.module.los.not_configured;
    case F::LosTooFewBaselines:
      return s.module.los.too_few_baselines;
    case F::EphAccepted:
      return s.ephemeris.accepted;
    case F::EphBadPrn:
      return s.ephemeris.bad_prn;
    case F::EphInvalid:
      return s.ephemeris.invalid;
    case F::EphUnhealthy:
      return s.ephemeris.unhealthy;
    case F::EphStale:
      return s.ephemeris.stale;
    case F::EphMissing:
      return s.ephemeris.missing;
    case F::EphNotConverged:
      return s.ephemeris.not_converged;
    case F::WindowEpochsAdded:
      return s.window.epochs_added;
    case F::WindowEpochsOverwritten:
      return s.window.epochs_overwritten;
    case F::WindowEpochsRefusedFull:
      return s.window.epochs_refused_full;
    case F::WindowEpochsRejected:
      return s.window.epochs_rejected;
    case F::WindowEntriesAdded:
      return s.window.entries_added;
    case F::WindowEntriesRefused:
      return s.window.entries_refused;
    case F::WindowEntriesRejected:
      return s.window.entries_rejected;
    case F::ModeTransitions:
      return s.modes.transitions;
    case F::ModeTrainingsStarted:
      return s.modes.trainings_started;
    case F::ModeTrainingsSucceeded:
      return s.modes.trainings_succeeded;
    case F::ModeTrainingsFailed:
      return s.modes.trainings_failed;
    case F::ModeRestarts:
      return s.modes.restarts;
    case F::ModeRefused:
      return s.modes.refused;
    case F::CalLmIterations:
      return s.cal_lm_iterations;
    case F::CalFramesTraining:
      return s.cal_frames_training;
    case F::NvCommits:
      return s.module.nv.commits;
    case F::NvWriteFailures:
      return s.module.nv.write_failures;
    case F::NvBytesWritten:
      return s.module.nv.bytes_written;
    case F::NvRecordsRefused:
      return s.module.nv.records_refused;
    case F::NvEpochsRestored:
      return s.module.nv.epochs_restored;
  }
  return 0;  // not reached: every field has its case
}

void fill_health(const HealthSources& s, hal::TmHealth* h) {
  for (std::size_t i = 0; i < hal::kHealthFields; ++i) {  // bounded by the layout
    h->counters[i] = health_value(static_cast<hal::HealthField>(i), s);
  }
}

}  // namespace gpsatt::app
