// The flight module on the non-volatile store (fsw/app/nv_restore.cpp, nv_save.cpp; docs/faults.md,
// "NV in the flight module"), on the simulator's stream (host only): a reset
// in COLLECT resumes with the epochs collected, a reset in CORRECT flies the
// next frame calibrated by the same network, a store with one flipped bit
// is refused with its event, and a module without a store saves nothing.
//
// A reset here is what the harness does to gpsatt-fsw: the module object
// rebuilt in place (all its RAM lost), configured and initialised again,
// and attached to the same device; the simulator goes on with its stream.
#include "fsw/app/flight_module.hpp"
#include "tests/app/module_fixture.hpp"
#include "fsw/app/nv.hpp"
#include "hal/decoder.hpp"
#include "hal/events.hpp"
#include "hal/nv_store.hpp"
#include "hal/table_image.hpp"
#include "hal/table_transfer.hpp"
#include "sim/packet_writer.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"
#include "tests/support/fake_links.hpp"
#include "tests/support/ground.hpp"

#include <array>
#include <cstddef>
#include <cstring>
#include <memory>
#include <new>
#include <vector>

#include "CppUTest/TestHarness.h"

// Placement new (no heap) is not CppUTest's leak-checked operator.
#ifdef new
#undef new
#endif

namespace hal = gpsatt::hal;
namespace app = gpsatt::app;
using gpsatt::Status;
using gpsatt::modes::Mode;

namespace {

app::FlightModule g_module;  // static storage: the module is large
gpsatt::test::BufferLink<1 << 18> g_up;
gpsatt::test::BufferLink<1 << 18> g_down;
hal::Decoder g_ground;

// The device, the target's 512 KiB region: it survives the module's resets.
std::array<std::uint8_t, 1U << 19> g_nv_mem;
hal::MemoryNvDevice g_nv(g_nv_mem.data(), g_nv_mem.size());

// The simulator's stream, epoch after epoch, across the module's resets.
struct Stream {
  gpsatt::sim::Scenario sc;
  gpsatt::sim::Simulator sim;
  gpsatt::test::VectorLink link;
  gpsatt::sim::PacketWriter w;
  explicit Stream(const char* mode)
      : sc(gpsatt::sim::parseScenario(std::string("[scenario]\ncalibration_hours = 3.0\n"
                                                  "evaluation_hours = 1.0\n[flight]\n"
                                                  "calibration_mode = \"") +
                                          mode + "\"\n",
                                      "t.toml", ".")),
        sim(sc),
        w(link) {}
  void epochs(int n) {
    link.bytes.clear();
    for (int k = 0; k < n; ++k) {
      w.writeEpoch(sim, sim.next());
    }
    CHECK(g_up.put_raw(link.bytes.data(), link.bytes.size()));
  }
};

void run_to_end() {
  CHECK_TEXT(gpsatt::test::step_to_end(&g_module, 100000), "the uplink never ended");
}

app::Params params(std::uint16_t window) {
  app::Params p;
  p.window_epochs = window;
  p.lm_iterations_per_frame = 200;  // a short window's training ends in a frame
  return p;
}

// Power-on: the module rebuilt in place, configured, initialised, attached.
// With `store` false no store is attached.
void boot(const app::Params& p, bool store) {
  g_module.~FlightModule();
  new (&g_module) app::FlightModule();
  gpsatt::param::Id bad = gpsatt::param::Id::None;
  CHECK(g_module.configure(p, &bad) == Status::Ok);
  CHECK(g_module.init(&g_up, &g_down, nullptr, nullptr) == Status::Ok);
  if (store) {
    CHECK(g_module.attach_nv(&g_nv) == hal::NvStatus::Ok);
  }
}

int events_of(hal::EventId id, hal::TmEvent* last) {
  return gpsatt::test::events_in(&g_ground, g_down.bytes.data(), g_down.size, id, last);
}

// The newest copy's payload offset of a record in the device (the slot with
// the higher sequence number; slot 0 when only it was written).
std::size_t payload_offset(std::size_t record) {
  hal::NvStore s;
  CHECK(s.configure(&g_nv, app::kNvLayout, app::kNvRecords) == hal::NvStatus::Ok);
  hal::NvOpenInfo info;
  CHECK(s.open(record, &info) == hal::NvStatus::Ok);
  std::size_t off = 0;
  for (std::size_t r = 0; r < record; ++r) {
    off += 2 * hal::NvStore::slot_bytes(app::kNvLayout[r]);
  }
  return off + info.slot * hal::NvStore::slot_bytes(app::kNvLayout[record]) +
         hal::NvStore::kHeaderBytes;
}

}  // namespace

// clang-format off
TEST_GROUP(FlightModuleNv) {
  void setup() override {
    g_up = {};
    g_down = {};
    g_nv_mem.fill(0);  // a fresh store: every slot empty
  }
};
// clang-format on

TEST(FlightModuleNv, AResetInCollectResumesWithTheEpochsCollected) {
  Stream st("unknown");
  boot(params(8), true);
  st.epochs(5);
  run_to_end();
  CHECK(g_module.mode() == Mode::Collect);
  const std::size_t collected = g_module.calibration().window().size();
  UNSIGNED_LONGS_EQUAL(5, collected);
  CHECK(g_module.counters().nv.commits > 0);
  LONGS_EQUAL(0, events_of(hal::EventId::NvRestored, nullptr));  // a fresh store: nothing

  boot(params(8), true);  // the reset: every epoch of the window comes back from the store
  UNSIGNED_LONGS_EQUAL(collected, g_module.calibration().window().size());
  UNSIGNED_LONGS_EQUAL(collected, g_module.nv_boot().window_epochs);
  CHECK(g_module.nv_boot().status[app::kNvWindow] == hal::NvStatus::Ok);
  g_down = {};
  st.epochs(1);  // no SET_INERTIAL_EPOCH again: the store kept it
  run_to_end();
  UNSIGNED_LONGS_EQUAL(1, g_module.counters().raw_solutions);
  UNSIGNED_LONGS_EQUAL(collected + 1, g_module.calibration().window().size());
  UNSIGNED_LONGS_EQUAL(collected, g_module.counters().nv.epochs_restored);
  hal::TmEvent e;
  LONGS_EQUAL(1, events_of(hal::EventId::NvRestored, &e));
  DOUBLES_EQUAL(static_cast<double>(collected), e.args[0], 0.0);
  DOUBLES_EQUAL(0.0, e.args[2], 0.0);  // COLLECT
  LONGS_EQUAL(0, events_of(hal::EventId::NvRecordRefused, nullptr));
  // The restored epochs are the collected ones bit for bit: the window fills
  // and trains as the uninterrupted one would.
  st.epochs(2);
  run_to_end();
  CHECK(g_module.mode() != Mode::Collect);
}

TEST(FlightModuleNv, AResetInCorrectFliesTheNextFrameCalibrated) {
  Stream st("known");
  boot(params(6), true);
  st.epochs(8);
  run_to_end();
  CHECK(g_module.mode() == Mode::Correct);
  CHECK_TRUE(g_module.calibration().calibrator().report().active);  // a network, not the identity
  const gpsatt::calib::Mlp before = g_module.calibration().calibrator().active();

  boot(params(6), true);
  CHECK(g_module.mode() == Mode::Correct);  // before any packet
  UNSIGNED_LONGS_EQUAL(1, g_module.nv_boot().in_force);
  const gpsatt::calib::Mlp& after = g_module.calibration().calibrator().active();
  UNSIGNED_LONGS_EQUAL(before.hidden(), after.hidden());
  MEMCMP_EQUAL(before.parameters(), after.parameters(),
               before.parameter_count() * sizeof(double));  // bit for bit
  g_down = {};
  st.epochs(1);
  run_to_end();
  CHECK_TRUE(g_module.last_frame().raw.valid);
  CHECK_TRUE(g_module.last_frame().cal.valid);  // the first frame after the reset
  UNSIGNED_LONGS_EQUAL(1, g_module.counters().cal_solutions);
  hal::TmEvent e;
  LONGS_EQUAL(1, events_of(hal::EventId::NvRestored, &e));
  DOUBLES_EQUAL(1.0, e.args[1], 0.0);  // a network in force
  DOUBLES_EQUAL(2.0, e.args[2], 0.0);  // CORRECT
}

TEST(FlightModuleNv, ATableWithOneFlippedBitIsRefusedWithItsEvent) {
  Stream st("known");
  boot(params(6), true);
  st.epochs(8);
  run_to_end();
  CHECK(g_module.mode() == Mode::Correct);
  g_nv_mem[payload_offset(app::kNvTable) + 100] ^= 0x08;  // one bit of a parameter

  boot(params(6), true);
  CHECK(g_module.nv_boot().status[app::kNvTable] == hal::NvStatus::Corrupt);
  CHECK_FALSE(g_module.calibration().active());  // never trusted
  CHECK_FALSE(g_module.calibration().calibrator().report().active);
  // COLLECT with the window the refused table was trained on (still sound):
  // the next frame trains it again rather than flying the bad network.
  CHECK(g_module.mode() == Mode::Collect);
  UNSIGNED_LONGS_EQUAL(6, g_module.calibration().window().size());
  g_down = {};
  st.epochs(1);
  run_to_end();
  hal::TmEvent e;
  LONGS_EQUAL(1, events_of(hal::EventId::TrainingStarted, &e));
  LONGS_EQUAL(1, events_of(hal::EventId::NvRecordRefused, &e));
  DOUBLES_EQUAL(2.0, e.args[0], 0.0);  // the table's record id
  DOUBLES_EQUAL(static_cast<double>(hal::NvStatus::Corrupt), e.args[1], 0.0);
  UNSIGNED_LONGS_EQUAL(1, g_module.counters().nv.records_refused);
}

TEST(FlightModuleNv, AStateWithOneFlippedBitRestoresNothingButTheEphemerides) {
  Stream st("unknown");
  boot(params(8), true);
  st.epochs(4);
  run_to_end();
  g_nv_mem[payload_offset(app::kNvState) + 9] ^= 0x01;  // a bit of the inertial epoch

  boot(params(8), true);
  CHECK(g_module.nv_boot().status[app::kNvState] == hal::NvStatus::Corrupt);
  CHECK_FALSE(g_module.nv_boot().restored);
  UNSIGNED_LONGS_EQUAL(0, g_module.calibration().window().size());
  g_down = {};
  st.epochs(1);
  run_to_end();
  UNSIGNED_LONGS_EQUAL(1, g_module.counters().no_inertial_epoch);  // not taken from a bad copy
  hal::TmEvent e;
  LONGS_EQUAL(1, events_of(hal::EventId::NvRecordRefused, &e));
  DOUBLES_EQUAL(1.0, e.args[0], 0.0);
  LONGS_EQUAL(0, events_of(hal::EventId::NvRestored, nullptr));
}

TEST(FlightModuleNv, WithoutAStoreNothingIsSavedAndAResetLosesTheWindow) {
  Stream st("unknown");
  boot(params(8), false);
  st.epochs(3);
  run_to_end();
  UNSIGNED_LONGS_EQUAL(0, g_module.counters().nv.commits);
  boot(params(8), false);
  UNSIGNED_LONGS_EQUAL(0, g_module.calibration().window().size());
  for (const std::uint8_t b : g_nv_mem) {
    if (b != 0) {
      FAIL("the device was written");
    }
  }
}

namespace {

hal::TableImage g_image;
std::uint8_t g_image_bytes[hal::kMaxTableImageBytes];

// A 40-unit table's TABLE_UPLOAD segments onto the uplink, after the stream.
void upload_table(std::uint16_t transaction) {
  g_image = hal::TableImage{};
  g_image.hidden = 40;
  g_image.source = hal::TableSource::KnownAttitude;
  g_image.loss = 1e-6;
  g_image.validation_loss = 2e-6;
  for (std::size_t i = 0; i < g_image.parameter_count(); ++i) {
    g_image.params[i] = 1e-3 * static_cast<double>(i % 7);
  }
  const std::size_t n = hal::encode_table(g_image, g_image_bytes, sizeof g_image_bytes);
  CHECK(n > 0);
  for (std::size_t i = 0; i < hal::table_segment_count(n); ++i) {
    hal::TableUpload s;
    CHECK_TRUE(hal::table_segment(g_image_bytes, n, transaction, i,
                                  g_module.last_frame().epoch.time, &s));
    CHECK_TRUE(g_up.put(s));
  }
  run_to_end();
}

}  // namespace

TEST(FlightModuleNv, AnUploadIsRefusedWhileTrainingAndKeptOverAResetOtherwise) {
  Stream st("unknown");
  app::Params p = params(6);
  p.lm_iterations_per_frame = 1;  // still training after the window fills
  boot(p, true);
  st.epochs(6);
  run_to_end();
  CHECK(g_module.mode() == Mode::Train);
  upload_table(5);
  hal::TmEvent e;
  LONGS_EQUAL(1, events_of(hal::EventId::TableRefused, &e));
  DOUBLES_EQUAL(22.0, e.args[1], 0.0);  // while training
  CHECK(g_module.mode() == Mode::Train);

  boot(params(8), true);  // COLLECT again after the reset (a window of 8 now)
  CHECK(g_module.mode() == Mode::Collect);
  g_down = {};
  upload_table(6);
  CHECK(g_module.mode() == Mode::Correct);
  LONGS_EQUAL(1, events_of(hal::EventId::TableLoaded, nullptr));
  st.epochs(1);  // the frame that writes it to the store
  run_to_end();
  CHECK_TRUE(g_module.last_frame().cal.valid);

  boot(params(8), true);
  CHECK(g_module.mode() == Mode::Correct);
  MEMCMP_EQUAL(g_image.params.data(), g_module.calibration().calibrator().active().parameters(),
               g_image.parameter_count() * sizeof(double));
}
