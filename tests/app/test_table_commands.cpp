// The calibration table by telecommand (fsw/app/table.cpp; docs/faults.md,
// "The table telecommands"): TABLE_UPLOAD accepted and put in force, every
// refusal reason of the image refused with its TableRefused event and
// nothing changed, a table refused under the radial-basis model, a
// conflicting segment refused, DUMP_TABLE's TM_TABLE segments reassembling
// on the ground to the flight network. Flight tests.
#include "fsw/app/flight_module.hpp"
#include "hal/crc32.hpp"
#include "hal/decoder.hpp"
#include "hal/events.hpp"
#include "hal/table_image.hpp"
#include "hal/table_transfer.hpp"
#include "tests/app/module_fixture.hpp"
#include "tests/support/ground.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "CppUTest/TestHarness.h"

namespace hal = gpsatt::hal;
namespace test = gpsatt::test;
using gpsatt::modes::Mode;

namespace {

hal::TableImage g_table;
std::uint8_t g_image[hal::kMaxTableImageBytes];
hal::Decoder g_ground;
hal::TableAssembler g_ground_assembler;

// A 40-unit network (the module's default hidden count), encoded.
std::size_t make_image() {
  g_table = hal::TableImage{};
  g_table.hidden = 40;
  g_table.source = hal::TableSource::KnownAttitude;
  g_table.samples = 1612;
  g_table.loss = 3.0e-6;
  g_table.validation_loss = 5.0e-6;
  g_table.lm_iterations = 300;
  g_table.outer_iterations = 1;
  for (std::size_t i = 0; i < g_table.parameter_count(); ++i) {
    g_table.params[i] = 0.01 * std::sin(0.37 * static_cast<double>(i));
  }
  return hal::encode_table(g_table, g_image, sizeof g_image);
}

void reseal(std::size_t n) {
  const std::uint32_t c = hal::crc32(g_image, n - 4);
  for (std::size_t k = 0; k < 4; ++k) {
    g_image[n - 4 + k] = static_cast<std::uint8_t>(c >> (24U - 8U * k));
  }
}

// The image's TABLE_UPLOAD segments onto an emptied uplink (its sequence
// counts kept), then the module runs.
// Each upload after a MEASUREMENT: a new frame, so that telemetry's per-frame
// limit of events of one id does not hold the refusals back.
std::uint64_t g_frame_s = 0;

void upload(std::size_t n, std::uint16_t transaction) {
  const auto seq = test::uplink().seq;
  test::uplink() = test::ModuleLink{};
  test::uplink().seq = seq;
  g_frame_s = (g_frame_s / 300 + 1) * 300;  // the next frame boundary
  CHECK_TRUE(test::uplink().put(test::measurement_at(g_frame_s, 0)));
  for (std::size_t i = 0; i < hal::table_segment_count(n); ++i) {
    hal::TableUpload s;
    CHECK_TRUE(hal::table_segment(g_image, n, transaction, i, test::at(g_frame_s), &s));
    CHECK_TRUE(test::uplink().put(s));
  }
  CHECK_TRUE(test::run_to_end());
}

void command(hal::Opcode op) {
  const auto seq = test::uplink().seq;
  test::uplink() = test::ModuleLink{};
  test::uplink().seq = seq;
  hal::Telecommand tc;
  g_frame_s += 1;  // after every event so far (the ground wants them in time order)
  tc.time = test::at(g_frame_s);
  tc.opcode = op;
  CHECK_TRUE(test::uplink().put(tc));
  CHECK_TRUE(test::run_to_end());
}

}  // namespace

// clang-format off
TEST_GROUP(TableCommands) {
  void setup() override {
    g_frame_s = 0;
    test::reset_module();
    CHECK_TRUE(test::start_module());
  }
};
// clang-format on

TEST(TableCommands, AnUploadedTableIsCheckedAndPutInForce) {
  const std::size_t n = make_image();
  CHECK(test::flight_module().mode() == Mode::Collect);
  upload(n, 7);
  const gpsatt::app::FlightModule& m = test::flight_module();
  CHECK(m.mode() == Mode::Correct);
  CHECK_TRUE(m.calibration().active());
  const gpsatt::calib::Mlp& net = m.calibration().calibrator().active();
  UNSIGNED_LONGS_EQUAL(40, net.hidden());
  MEMCMP_EQUAL(g_table.params.data(), net.parameters(), net.parameter_count() * sizeof(double));
  UNSIGNED_LONGS_EQUAL(4, m.counters().table.segments);
  UNSIGNED_LONGS_EQUAL(1, m.counters().table.uploads_accepted);
  hal::TmEvent e;
  LONGS_EQUAL(1, test::downlink_events(hal::EventId::TableLoaded, &e));
  DOUBLES_EQUAL(7.0, e.args[0], 0.0);
  DOUBLES_EQUAL(40.0, e.args[1], 0.0);
  LONGS_EQUAL(0, test::downlink_events(hal::EventId::TableRefused, nullptr));
}

TEST(TableCommands, ATableOfAnotherHiddenCountResizesTheNetwork) {
  make_image();
  g_table.hidden = 12;
  const std::size_t n = hal::encode_table(g_table, g_image, sizeof g_image);
  upload(n, 1);
  UNSIGNED_LONGS_EQUAL(12, test::flight_module().params().hidden_units);
  UNSIGNED_LONGS_EQUAL(12, test::flight_module().calibration().calibrator().active().hidden());
  CHECK(test::flight_module().mode() == Mode::Correct);
}

// Every reason parse_table gives, each through the uplink: refused with its
// code, nothing in force, the module still collecting.
TEST(TableCommands, EveryRefusalReasonIsRefusedWithItsEvent) {
  struct Case {
    hal::TableStatus why;
    std::size_t at;     // byte changed (n: none)
    std::uint8_t value;
    bool reseal;
  };
  const std::size_t n = make_image();
  const Case cases[] = {
      {hal::TableStatus::BadMagic, 0, 0x00, true},
      {hal::TableStatus::BadVersion, 5, 0x02, true},
      {hal::TableStatus::BadCrc, 200, 0x55, false},
      {hal::TableStatus::BadHiddenCount, 6, 0, true},
      {hal::TableStatus::BadParameterCount, 9, 0x00, true},
      {hal::TableStatus::BadField, 7, 3, true},
      {hal::TableStatus::NotFinite, 40, 0x7F, true},  // 0x7FF8...: a NaN
  };
  std::uint16_t transaction = 100;
  int refused = 0;
  for (const Case& c : cases) {
    (void)make_image();
    g_image[c.at] = c.value;
    if (c.why == hal::TableStatus::NotFinite) {
      g_image[c.at + 1] = 0xF8;
    }
    if (c.reseal) {
      reseal(n);
    }
    hal::TableImage ignored;
    CHECK(hal::parse_table(g_image, n, &ignored) == c.why);  // the case is what it says
    upload(n, ++transaction);
    ++refused;
    hal::TmEvent e;
    LONGS_EQUAL(refused, test::downlink_events(hal::EventId::TableRefused, &e));
    DOUBLES_EQUAL(static_cast<double>(transaction), e.args[0], 0.0);
    DOUBLES_EQUAL(static_cast<double>(c.why), e.args[1], 0.0);
    CHECK(test::flight_module().mode() == Mode::Collect);
    CHECK_FALSE(test::flight_module().calibration().active());
  }
  // A whole image shorter than any table: bad-length.
  (void)make_image();
  upload(30, ++transaction);
  hal::TmEvent e;
  LONGS_EQUAL(refused + 1, test::downlink_events(hal::EventId::TableRefused, &e));
  DOUBLES_EQUAL(static_cast<double>(hal::TableStatus::BadLength), e.args[1], 0.0);
  UNSIGNED_LONGS_EQUAL(refused + 1, test::flight_module().counters().table.uploads_refused);
  LONGS_EQUAL(0, test::downlink_events(hal::EventId::TableLoaded, nullptr));
}

// The radial-basis model holds no network: a sound table is refused
// (reason 23) and the module goes on collecting.
TEST(TableCommands, ATableIsRefusedWhenTheRadialBasisModelFlies) {
  test::reset_module();
  gpsatt::app::Params p;
  p.calibrator_model = gpsatt::calib::CalibratorKind::Rbf;
  gpsatt::param::Id bad = gpsatt::param::Id::None;
  CHECK(test::flight_module().configure(p, &bad) == gpsatt::Status::Ok);
  CHECK(test::flight_module().init(&test::uplink(), &test::downlink(), nullptr, nullptr) ==
        gpsatt::Status::Ok);
  upload(make_image(), 11);
  hal::TmEvent e;
  LONGS_EQUAL(1, test::downlink_events(hal::EventId::TableRefused, &e));
  DOUBLES_EQUAL(11.0, e.args[0], 0.0);
  DOUBLES_EQUAL(23.0, e.args[1], 0.0);
  UNSIGNED_LONGS_EQUAL(1, test::flight_module().counters().table.uploads_refused);
  CHECK(test::flight_module().mode() == Mode::Collect);
  CHECK_FALSE(test::flight_module().calibration().active());
  LONGS_EQUAL(0, test::downlink_events(hal::EventId::TableLoaded, nullptr));
}

TEST(TableCommands, AConflictingSegmentDropsTheTransaction) {
  const std::size_t n = make_image();
  hal::TableUpload s;
  CHECK_TRUE(hal::table_segment(g_image, n, 9, 0, test::at(g_frame_s + 1), &s));
  CHECK_TRUE(test::uplink().put(s));
  s.data[3] ^= 0x01;  // the same index with other bytes
  CHECK_TRUE(test::uplink().put(s));
  CHECK_TRUE(test::run_to_end());
  hal::TmEvent e;
  LONGS_EQUAL(1, test::downlink_events(hal::EventId::TableRefused, &e));
  DOUBLES_EQUAL(21.0, e.args[1], 0.0);
  CHECK_FALSE(test::flight_module().calibration().active());
}

TEST(TableCommands, DumpTableSendsTheNetworkInForceAsSegmentsTheGroundReassembles) {
  const std::size_t n = make_image();
  command(hal::Opcode::DumpTable);  // nothing in force yet: refused
  hal::TmEvent e;
  LONGS_EQUAL(1, test::downlink_events(hal::EventId::CommandRefused, &e));
  upload(n, 3);
  command(hal::Opcode::DumpTable);
  LONGS_EQUAL(1, test::downlink_events(hal::EventId::TableDumped, &e));
  DOUBLES_EQUAL(static_cast<double>(n), e.args[1], 0.0);
  g_ground_assembler.reset();
  int segments = 0;
  bool complete = false;
  (void)test::for_each_tm_packet(&g_ground, test::downlink().bytes.data(), test::downlink().size,
                                 [&](const hal::Packet& p) {
                                   if (p.apid == hal::Apid::TmTable) {
                                     ++segments;
                                     complete = g_ground_assembler.add(p.body.tm_table) ==
                                                hal::AssemblyStatus::Complete;
                                   }
                                 });
  LONGS_EQUAL(4, segments);
  CHECK_TRUE(complete);
  hal::TableImage down;
  CHECK(hal::parse_table(g_ground_assembler.image(), g_ground_assembler.length(), &down) ==
        hal::TableStatus::Ok);
  const gpsatt::calib::Mlp& net = test::flight_module().calibration().calibrator().active();
  UNSIGNED_LONGS_EQUAL(net.hidden(), down.hidden);
  MEMCMP_EQUAL(net.parameters(), down.params.data(), net.parameter_count() * sizeof(double));
  CHECK(down.source == hal::TableSource::Ground);  // what was uploaded comes back as such
  UNSIGNED_LONGS_EQUAL(g_table.samples, down.samples);
  UNSIGNED_LONGS_EQUAL(1, test::flight_module().counters().table.dumps);
}
