// MEASUREMENT formats through the real FlightModule (flight test, every
// target): a change of format is counted, format 2 is counted as
// unsupported with its event, and each packet's slip counts are the next
// one's reference (the history a power-on clears).
#include "fsw/app/flight_module.hpp"
#include "hal/events.hpp"
#include "tests/app/module_fixture.hpp"

#include "CppUTest/TestHarness.h"

namespace hal = gpsatt::hal;
using gpsatt::test::measurement_at;

namespace {

gpsatt::test::ModuleLink& g_up = gpsatt::test::uplink();
hal::Measurement g_m;  // file scope: the targets' test stacks are small

// A measurement at t in `format` (1 or 2: every antenna tracking, format
// 1's channels resolved; 2's values zero, as when not tracking).
void put_format(std::uint64_t t, std::uint8_t format) {
  g_m = measurement_at(t, hal::kChannelTracking | hal::kChannelAmbiguityResolved);
  g_m.format = format;
  for (std::size_t c = 0; c < g_m.n_channels; ++c) {
    hal::MeasurementChannel& ch = g_m.channels[c];
    ch.flags = format == hal::kFormatSingleDifferences ? hal::kChannelAmbiguityResolved : 0;
    ch.antenna_status.fill(hal::kAntennaTracking);
    if (format == hal::kFormatRawPhase) {
      ch.sd_cycles = {0.0, 0.0, 0.0};
    }
  }
  CHECK(g_up.put(g_m));
}

}  // namespace

// clang-format off
TEST_GROUP(MeasurementFormats) {
  void setup() override {
    CHECK(gpsatt::test::start_module());
  }
};
// clang-format on

TEST(MeasurementFormats, AChangeOfFormatIsCountedAndFormatTwoIsUnsupported) {
  CHECK(g_up.put(measurement_at(300, hal::kChannelTracking | hal::kChannelAmbiguityResolved)));
  put_format(600, hal::kFormatSingleDifferences);
  put_format(900, hal::kFormatSingleDifferences);
  put_format(1200, hal::kFormatRawPhase);
  CHECK(gpsatt::test::run_to_end());
  const gpsatt::app::MeasureCounters& m = gpsatt::test::flight_module().counters().measure;
  UNSIGNED_LONGS_EQUAL(2, m.format_changes);        // 0 -> 1, 1 -> 2
  UNSIGNED_LONGS_EQUAL(2, m.channels_unsupported);  // format 2's two channels
  hal::TmEvent last{};
  CHECK_EQUAL(1, gpsatt::test::downlink_events(hal::EventId::MeasurementFormatUnsupported, &last));
  DOUBLES_EQUAL(2.0, last.args[0], 0.0);
  UNSIGNED_LONGS_EQUAL(4, gpsatt::test::flight_module().counters().epochs_unusable);
}

TEST(MeasurementFormats, APowerOnForgetsTheFormatSeenBefore) {
  put_format(300, hal::kFormatSingleDifferences);
  CHECK(gpsatt::test::run_to_end());
  CHECK(gpsatt::test::start_module());  // init() again: no packet before the next one
  put_format(600, hal::kFormatV1);
  CHECK(gpsatt::test::run_to_end());
  UNSIGNED_LONGS_EQUAL(0, gpsatt::test::flight_module().counters().measure.format_changes);
}
