// Missing epochs through the real FlightModule: the time tags say how many
// 300 s epochs are missing (the scheduler's gap), the CCSDS sequence counts
// how many MEASUREMENT packets the link lost meanwhile (the decoder). One
// EpochsMissing event a gap carries both; a sequence gap with no time gap
// lost no epoch and raises nothing (HEALTH counts it).
#include "fsw/app/flight_module.hpp"
#include "hal/events.hpp"
#include "tests/app/module_fixture.hpp"

#include "CppUTest/TestHarness.h"

namespace hal = gpsatt::hal;
using gpsatt::test::measurement_at;

namespace {

gpsatt::test::ModuleLink& g_up = gpsatt::test::uplink();

// A measurement at t with MEASUREMENT sequence count `count`.
void put_measurement(std::uint64_t t, std::uint16_t count) {
  CHECK(g_up.put_with(measurement_at(t, hal::kChannelTracking | hal::kChannelAmbiguityResolved), count));
}

int epochs_missing_events(hal::TmEvent* last) {
  return gpsatt::test::downlink_events(hal::EventId::EpochsMissing, last);
}

}  // namespace

// clang-format off
TEST_GROUP(EpochGaps) {
  void setup() override {
    CHECK(gpsatt::test::start_module());
  }
};
// clang-format on

TEST(EpochGaps, APacketLostOnTheLinkIsOneMissingEpochLostOnTheLink) {
  // The scheduler's counters run on across init() (the module is static): deltas.
  const gpsatt::scheduler::SchedulerCounters before = gpsatt::test::flight_module().schedule().counters();
  put_measurement(0, 0);
  put_measurement(300, 1);
  put_measurement(900, 3);  // count 2 (t = 600) lost
  CHECK(gpsatt::test::run_to_end());
  hal::TmEvent e;
  LONGS_EQUAL(1, epochs_missing_events(&e));
  UNSIGNED_LONGS_EQUAL(2, e.n_args);
  DOUBLES_EQUAL(1.0, e.args[0], 0.0);  // epochs missing
  DOUBLES_EQUAL(1.0, e.args[1], 0.0);  // packets lost on the link
  UNSIGNED_LONGS_EQUAL(static_cast<unsigned>(hal::Severity::Warning), e.severity);
  const gpsatt::app::FlightModule& m = gpsatt::test::flight_module();
  UNSIGNED_LONGS_EQUAL(1, m.decoder().sequence(hal::Apid::Measurement).gaps);
  UNSIGNED_LONGS_EQUAL(1, m.decoder().sequence(hal::Apid::Measurement).missing);
  UNSIGNED_LONGS_EQUAL(before.gaps + 1, m.schedule().counters().gaps);
  UNSIGNED_LONGS_EQUAL(before.missing_epochs + 1, m.schedule().counters().missing_epochs);
}

TEST(EpochGaps, AReceiverOutageIsMissingEpochsWithNoneLostOnTheLink) {
  put_measurement(0, 0);
  put_measurement(1200, 1);  // 300, 600 and 900 never sent
  CHECK(gpsatt::test::run_to_end());
  hal::TmEvent e;
  LONGS_EQUAL(1, epochs_missing_events(&e));
  DOUBLES_EQUAL(3.0, e.args[0], 0.0);
  DOUBLES_EQUAL(0.0, e.args[1], 0.0);
  UNSIGNED_LONGS_EQUAL(0, gpsatt::test::flight_module().decoder().sequence(hal::Apid::Measurement).gaps);
}

TEST(EpochGaps, APartlyLossyOutageSaysHowManyOfTheEpochsTheLinkLost) {
  put_measurement(0, 0);
  put_measurement(1500, 3);  // 4 epochs missing, 2 packets lost (the receiver skipped 2)
  put_measurement(1800, 4);
  CHECK(gpsatt::test::run_to_end());
  hal::TmEvent e;
  LONGS_EQUAL(1, epochs_missing_events(&e));
  DOUBLES_EQUAL(4.0, e.args[0], 0.0);
  DOUBLES_EQUAL(2.0, e.args[1], 0.0);
}

TEST(EpochGaps, ASequenceGapWithNoTimeGapLosesNoEpochAndRaisesNothing) {
  const std::uint32_t gaps_before = gpsatt::test::flight_module().schedule().counters().gaps;
  put_measurement(0, 0);
  put_measurement(300, 2);  // count 1 lost, but it held no epoch the module lacks
  put_measurement(600, 3);
  CHECK(gpsatt::test::run_to_end());
  LONGS_EQUAL(0, epochs_missing_events(nullptr));
  const gpsatt::app::FlightModule& m = gpsatt::test::flight_module();
  UNSIGNED_LONGS_EQUAL(1, m.decoder().sequence(hal::Apid::Measurement).gaps);
  UNSIGNED_LONGS_EQUAL(gaps_before, m.schedule().counters().gaps);
  UNSIGNED_LONGS_EQUAL(3, m.counters().frames);
}

// A receiver time-tag jump (issue 11, docs/faults.md "FDIR"): the epochs off
// the grid of the ones before are refused, each with an EpochOffGrid event
// that says how far off and how many in a row; the grid met again, the
// frames run on with the refused epochs counted missing.
TEST(EpochGaps, ATimeTagJumpIsRefusedEpochByEpochUntilTheGridIsMetAgain) {
  const gpsatt::scheduler::SchedulerCounters before = gpsatt::test::flight_module().schedule().counters();
  put_measurement(0, 0);
  put_measurement(300, 1);
  put_measurement(660, 2);  // 60 s ahead
  put_measurement(960, 3);
  put_measurement(1140, 4);  // 60 s behind
  put_measurement(1500, 5);  // on the grid again
  CHECK(gpsatt::test::run_to_end());
  hal::TmEvent e;
  LONGS_EQUAL(3, gpsatt::test::downlink_events(hal::EventId::EpochOffGrid, &e));
  UNSIGNED_LONGS_EQUAL(2, e.n_args);
  DOUBLES_EQUAL(-60.0, e.args[0], 1e-9);  // the last: 60 s behind the grid
  DOUBLES_EQUAL(1.0, e.args[1], 0.0);     // not on the grid of the one before it: a run of one
  UNSIGNED_LONGS_EQUAL(static_cast<unsigned>(hal::Severity::Warning), e.severity);
  LONGS_EQUAL(1, epochs_missing_events(&e));
  DOUBLES_EQUAL(3.0, e.args[0], 0.0);  // 600, 900 and 1200 never ran
  LONGS_EQUAL(0, gpsatt::test::downlink_events(hal::EventId::EpochGridMoved, nullptr));
  const gpsatt::app::FlightModule& m = gpsatt::test::flight_module();
  UNSIGNED_LONGS_EQUAL(3, m.counters().frames);
  UNSIGNED_LONGS_EQUAL(3, m.counters().epochs_refused);
  UNSIGNED_LONGS_EQUAL(before.off_grid + 3, m.schedule().counters().off_grid);
}

// Epochs that stay on a new grid: refused until regrid_epochs (12) in a row,
// then the grid moves (EpochGridMoved) and the frames run on it.
TEST(EpochGaps, EpochsThatStayOnANewGridMoveItAfterTwelve) {
  put_measurement(0, 0);
  for (std::uint16_t i = 1; i <= 14; ++i) {
    put_measurement(100U + 300U * i, i);  // 100 s later than the grid, for good
  }
  CHECK(gpsatt::test::run_to_end());
  hal::TmEvent e;
  LONGS_EQUAL(11, gpsatt::test::downlink_events(hal::EventId::EpochOffGrid, &e));
  DOUBLES_EQUAL(100.0, e.args[0], 1e-9);
  DOUBLES_EQUAL(11.0, e.args[1], 0.0);
  LONGS_EQUAL(1, gpsatt::test::downlink_events(hal::EventId::EpochGridMoved, &e));
  DOUBLES_EQUAL(100.0, e.args[0], 1e-9);
  DOUBLES_EQUAL(12.0, e.args[1], 0.0);
  UNSIGNED_LONGS_EQUAL(1 + 3, gpsatt::test::flight_module().counters().frames);  // t = 0, then 12, 13, 14
}
