// The flight module on the simulator's stream (host only: sim/ is ground
// code), for what needs real geometry: channels the module can use.
#include "fsw/app/flight_module.hpp"
#include "tests/app/module_fixture.hpp"
#include "hal/decoder.hpp"
#include "hal/events.hpp"
#include "sim/packet_writer.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"
#include "tests/support/fake_links.hpp"
#include "tests/support/ground.hpp"

#include <cstddef>
#include <cstring>

#include "CppUTest/TestHarness.h"

namespace hal = gpsatt::hal;
using gpsatt::Status;
using gpsatt::app::FlightModule;

namespace {

FlightModule g_module;                   // static storage: the module is large
gpsatt::test::BufferLink<1 << 16> g_up;  // the simulator's first epochs
gpsatt::test::BufferLink<1 << 16> g_down;

// The simulator's stream of its first `epochs` epochs onto g_up.
void simulate(int epochs) {
  const gpsatt::sim::Scenario sc = gpsatt::sim::parseScenario(
      "[scenario]\ncalibration_hours = 3.0\nevaluation_hours = 1.0\n", "t.toml", ".");
  gpsatt::sim::Simulator sim(sc);
  gpsatt::test::VectorLink link;
  gpsatt::sim::PacketWriter w(link);
  for (int k = 0; k < epochs; ++k) {
    w.writeEpoch(sim, sim.next());
  }
  CHECK(g_up.put_raw(link.bytes.data(), link.bytes.size()));
}

void run_to_end() {
  CHECK_TEXT(gpsatt::test::step_to_end(&g_module, 10000), "the uplink never ended");
}

// Configures the module with a 2-epoch window and 1 LM iteration a frame
// and flies the simulator's first 2 epochs: the module is in TRAIN after.
void start_training() {
  gpsatt::app::Params p;
  p.window_epochs = 2;            // TRAIN from the second epoch
  p.lm_iterations_per_frame = 1;  // and still training after it
  gpsatt::param::Id bad = gpsatt::param::Id::None;
  CHECK(g_module.configure(p, &bad) == Status::Ok);
  CHECK(g_module.init(&g_up, &g_down, nullptr, nullptr) == Status::Ok);
  simulate(2);
  run_to_end();
}

// A telecommand at the latest epoch's time, with the next sequence count
// the decoder expects (the simulator's stream carried the earlier ones).
void send_command(hal::Opcode op, std::uint8_t arg) {
  hal::Telecommand tc;
  tc.time = g_module.last_frame().epoch.time;
  tc.opcode = op;
  tc.arg = arg;
  g_up.seq[hal::apid_index(hal::Apid::Telecommand)] =
      static_cast<std::uint16_t>(g_module.decoder().accepted(hal::Apid::Telecommand));
  CHECK(g_up.put(tc));
  run_to_end();
}

hal::Decoder g_ground;  // static storage: a decoder is large

// The events of one id on the downlink; *last gets the latest.
int events_of(hal::EventId id, hal::TmEvent* last) {
  return gpsatt::test::events_in(&g_ground, g_down.bytes.data(), g_down.size, id, last);
}

}  // namespace

// clang-format off
TEST_GROUP(FlightModule) {
  void setup() override {
    g_up = {};
    g_down = {};
  }
};
// clang-format on

TEST(FlightModule, RestartCommandReturnsToCollect) {
  start_training();
  UNSIGNED_LONGS_EQUAL(2, g_module.counters().raw_solutions);  // usable epochs
  CHECK(g_module.mode() == gpsatt::modes::Mode::Train);        // not where it started
  const std::uint32_t accepted = g_module.counters().commands_accepted;
  const std::uint32_t restarts = g_module.calibration().machine().counters().restarts;

  send_command(hal::Opcode::RestartCalibration, 0);
  CHECK(g_module.mode() == gpsatt::modes::Mode::Collect);
  UNSIGNED_LONGS_EQUAL(accepted + 1, g_module.counters().commands_accepted);
  UNSIGNED_LONGS_EQUAL(0, g_module.calibration().window().size());  // an empty window
  UNSIGNED_LONGS_EQUAL(restarts + 1, g_module.calibration().machine().counters().restarts);
}

TEST(FlightModule, SetHiddenUnitsIsRefusedWhileTraining) {
  start_training();
  CHECK(g_module.mode() == gpsatt::modes::Mode::Train);
  const std::uint32_t accepted = g_module.counters().commands_accepted;
  const std::uint32_t refused = g_module.counters().commands_refused;
  hal::TmEvent e;
  const int set_before = events_of(hal::EventId::HiddenUnitsSet, &e);  // the stream's own
  LONGS_EQUAL(0, events_of(hal::EventId::CommandRefused, &e));
  send_command(hal::Opcode::SetHiddenUnits, 20);
  // Never resize a network being trained: refused, counted, told.
  UNSIGNED_LONGS_EQUAL(accepted, g_module.counters().commands_accepted);
  UNSIGNED_LONGS_EQUAL(refused + 1, g_module.counters().commands_refused);
  UNSIGNED_LONGS_EQUAL(40, g_module.params().hidden_units);
  UNSIGNED_LONGS_EQUAL(40, g_module.calibration().params().calibrator.hidden_units);
  CHECK(g_module.mode() == gpsatt::modes::Mode::Train);  // the training goes on
  CHECK_TRUE(g_module.calibration().calibrator().training());
  LONGS_EQUAL(1, events_of(hal::EventId::CommandRefused, &e));
  UNSIGNED_LONGS_EQUAL(1, e.n_args);
  DOUBLES_EQUAL(static_cast<double>(hal::Opcode::SetHiddenUnits), e.args[0], 0.0);
  LONGS_EQUAL(set_before, events_of(hal::EventId::HiddenUnitsSet, &e));
}

TEST(FlightModule, AKnownModeWindowWithoutReferencesRaisesTrainingFailed) {
  gpsatt::app::Params p;
  p.window_epochs = 2;
  gpsatt::param::Id bad = gpsatt::param::Id::None;
  CHECK(g_module.configure(p, &bad) == Status::Ok);
  CHECK(g_module.init(&g_up, &g_down, nullptr, nullptr) == Status::Ok);
  // The simulator's unknown-mode stream (no ATTITUDE_REFERENCE), switched
  // to the known mode by the ground after its first epoch.
  const gpsatt::sim::Scenario sc = gpsatt::sim::parseScenario(
      "[scenario]\ncalibration_hours = 3.0\nevaluation_hours = 1.0\n", "t.toml", ".");
  gpsatt::sim::Simulator sim(sc);
  gpsatt::test::VectorLink link;
  gpsatt::sim::PacketWriter w(link);
  w.writeEpoch(sim, sim.next());
  CHECK(g_up.put_raw(link.bytes.data(), link.bytes.size()));
  run_to_end();
  CHECK(g_module.calibration_mode() == gpsatt::app::CalibrationMode::Unknown);
  send_command(hal::Opcode::SetCalibrationMode, 0);  // known: the calibration restarts
  CHECK(g_module.calibration_mode() == gpsatt::app::CalibrationMode::Known);
  link.bytes.clear();
  w.writeEpoch(sim, sim.next());
  w.writeEpoch(sim, sim.next());
  CHECK(g_up.put_raw(link.bytes.data(), link.bytes.size()));
  run_to_end();
  // The window filled (2 epochs) without one reference: no sample has a
  // target, the training cannot start, the ground hears why.
  UNSIGNED_LONGS_EQUAL(3, g_module.counters().raw_solutions);
  UNSIGNED_LONGS_EQUAL(1, g_module.calibration().machine().counters().trainings_failed);
  CHECK(g_module.mode() == gpsatt::modes::Mode::Collect);
  UNSIGNED_LONGS_EQUAL(0, g_module.calibration().window().size());
  hal::TmEvent e;
  LONGS_EQUAL(1, events_of(hal::EventId::TrainingFailed, &e));
  UNSIGNED_LONGS_EQUAL(3, e.n_args);
  DOUBLES_EQUAL(static_cast<double>(gpsatt::calib::CandidateRejection::NoSamples), e.args[2], 0.0);
  LONGS_EQUAL(0, events_of(hal::EventId::TrainingStarted, &e));
}
