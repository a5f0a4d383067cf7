#include <cstdint>
#include <cstring>

#include "hal/clock.hpp"
#include "hal/events.hpp"
#include "hal/ring_link.hpp"
#include "hal/semihost_link.hpp"

#include "CppUTest/TestHarness.h"

using namespace gpsatt::hal;

// ---- ring-buffer link

TEST_GROUP(RingLink) {
  RingLink<16, 8> g_ring;  // a fresh one for every test
};

TEST(RingLink, ReadsWhatTheInterruptPushedInOrder) {
  for (std::uint8_t b = 1; b <= 10; ++b) {
    g_ring.isr_rx_push(b);
  }
  std::uint8_t buf[4];
  IoResult r = g_ring.read(buf, sizeof(buf));
  CHECK_TRUE(r.ok());
  UNSIGNED_LONGS_EQUAL(4, r.bytes);
  UNSIGNED_LONGS_EQUAL(1, buf[0]);
  UNSIGNED_LONGS_EQUAL(4, buf[3]);
  std::uint8_t rest[16];
  r = g_ring.read(rest, sizeof(rest));
  UNSIGNED_LONGS_EQUAL(6, r.bytes);
  UNSIGNED_LONGS_EQUAL(10, rest[5]);
  r = g_ring.read(rest, sizeof(rest));
  CHECK_TRUE(r.ok());
  UNSIGNED_LONGS_EQUAL(0, r.bytes);
}

TEST(RingLink, ReportsBytesDroppedWhenTheReceiveRingIsFull) {
  for (int i = 0; i < 20; ++i) {
    g_ring.isr_rx_push(static_cast<std::uint8_t>(i));
  }
  UNSIGNED_LONGS_EQUAL(4, g_ring.rx_dropped());
  std::uint8_t buf[32];
  IoResult r = g_ring.read(buf, sizeof(buf));
  CHECK(r.status == HalStatus::Overflow);
  UNSIGNED_LONGS_EQUAL(16, r.bytes);  // what was kept is still delivered
  UNSIGNED_LONGS_EQUAL(15, buf[15]);
  g_ring.isr_rx_push(99);
  r = g_ring.read(buf, sizeof(buf));
  CHECK_TRUE(r.ok());  // reported once
  UNSIGNED_LONGS_EQUAL(1, r.bytes);
}

TEST(RingLink, WritesAllOrNothingForTheTransmitInterrupt) {
  const std::uint8_t msg[6] = {9, 8, 7, 6, 5, 4};
  CHECK_TRUE(g_ring.write(msg, 6).ok());
  IoResult r = g_ring.write(msg, 6);  // 6 + 6 > 8
  CHECK(r.status == HalStatus::Overflow);
  UNSIGNED_LONGS_EQUAL(0, r.bytes);
  std::uint8_t b = 0;
  for (int i = 0; i < 6; ++i) {
    CHECK_TRUE(g_ring.isr_tx_pop(&b));
    UNSIGNED_LONGS_EQUAL(msg[i], b);
  }
  CHECK_FALSE(g_ring.isr_tx_pop(&b));
}

TEST(RingLink, WrapsAroundManyTimes) {
  std::uint8_t next_in = 0;
  std::uint8_t next_out = 0;
  std::uint8_t buf[5];
  for (int round = 0; round < 300; ++round) {
    for (int i = 0; i < 5; ++i) {
      g_ring.isr_rx_push(next_in++);
    }
    const IoResult r = g_ring.read(buf, sizeof(buf));
    UNSIGNED_LONGS_EQUAL(5, r.bytes);
    for (int i = 0; i < 5; ++i) {
      UNSIGNED_LONGS_EQUAL(next_out++, buf[i]);
    }
  }
  UNSIGNED_LONGS_EQUAL(0, g_ring.rx_dropped());
}

// ---- semihosting file link, driven by a fake of the semihosting calls

namespace {

class FakeSemihost final : public SemihostOps {
 public:
  std::uint8_t file[64] = {};
  std::size_t size = 0;
  std::size_t pos = 0;
  std::size_t max_per_read = 64;
  bool fail_open = false;
  char opened[64] = {};
  std::int32_t mode = -1;
  bool closed = false;

  std::int32_t open(const char* path, std::size_t len, std::int32_t m) override {
    if (fail_open || len >= sizeof(opened)) {
      return -1;
    }
    std::memcpy(opened, path, len);
    opened[len] = '\0';
    mode = m;
    return 3;
  }
  std::int32_t read(std::int32_t, std::uint8_t* buf, std::size_t n) override {
    std::size_t k = size - pos;
    k = k < n ? k : n;
    k = k < max_per_read ? k : max_per_read;
    std::memcpy(buf, file + pos, k);
    pos += k;
    return static_cast<std::int32_t>(n - k);  // bytes NOT read
  }
  std::int32_t write(std::int32_t, const std::uint8_t* buf, std::size_t n) override {
    const std::size_t room = sizeof(file) - size;
    const std::size_t k = n < room ? n : room;
    std::memcpy(file + size, buf, k);
    size += k;
    return static_cast<std::int32_t>(n - k);
  }
  std::int32_t close(std::int32_t) override {
    closed = true;
    return 0;
  }
};

}  // namespace

TEST_GROUP(SemihostFileLink){};

TEST(SemihostFileLink, ReadsAFileInPiecesThenReportsItsEnd) {
  FakeSemihost fake;
  for (std::size_t i = 0; i < 10; ++i) {
    fake.file[i] = static_cast<std::uint8_t>(i + 1);
  }
  fake.size = 10;
  fake.max_per_read = 4;
  SemihostFileLink link;
  CHECK(link.open(&fake, "receiver.bin", SemihostFileLink::Access::Read) == HalStatus::Ok);
  STRCMP_EQUAL("receiver.bin", fake.opened);
  LONGS_EQUAL(kSemihostModeReadBinary, fake.mode);
  std::uint8_t buf[8];
  std::size_t total = 0;
  IoResult r{HalStatus::Ok, 0};
  for (int i = 0; i < 10 && r.ok(); ++i) {
    r = link.read(buf, sizeof(buf));
    if (r.ok()) {
      UNSIGNED_LONGS_EQUAL(total + 1, buf[0]);
      total += r.bytes;
    }
  }
  UNSIGNED_LONGS_EQUAL(10, total);
  CHECK(r.status == HalStatus::EndOfStream);
  CHECK(link.read(buf, sizeof(buf)).status == HalStatus::EndOfStream);
  CHECK(link.close() == HalStatus::Ok);
  CHECK_TRUE(fake.closed);
}

TEST(SemihostFileLink, WritesTelemetryAndReportsAShortWrite) {
  FakeSemihost fake;
  SemihostFileLink link;
  CHECK(link.open(&fake, "tm.bin", SemihostFileLink::Access::Write) == HalStatus::Ok);
  LONGS_EQUAL(kSemihostModeWriteBinary, fake.mode);
  const std::uint8_t msg[40] = {1, 2, 3};
  CHECK_TRUE(link.write(msg, 40).ok());
  UNSIGNED_LONGS_EQUAL(40, fake.size);
  CHECK(link.write(msg, 40).status == HalStatus::IoError);     // only 24 bytes of room left
  CHECK(link.read(nullptr, 0).status == HalStatus::NotReady);  // a write-only link
}

TEST(SemihostFileLink, RefusesABadPathAndAFailedOpen) {
  FakeSemihost fake;
  SemihostFileLink link;
  CHECK(link.open(&fake, "", SemihostFileLink::Access::Read) == HalStatus::InvalidArgument);
  char longpath[SemihostFileLink::kMaxPath + 2];
  std::memset(longpath, 'a', sizeof(longpath) - 1);
  longpath[sizeof(longpath) - 1] = '\0';
  CHECK(link.open(&fake, longpath, SemihostFileLink::Access::Read) == HalStatus::InvalidArgument);
  fake.fail_open = true;
  CHECK(link.open(&fake, "missing.bin", SemihostFileLink::Access::Read) == HalStatus::IoError);
  CHECK_FALSE(link.is_open());
  std::uint8_t b[1];
  CHECK(link.read(b, 1).status == HalStatus::NotReady);
}

// ---- clock

TEST_GROUP(MeasurementClock){};

TEST(MeasurementClock, IsNotReadyBeforeTheFirstMeasurement) {
  MeasurementClock c;
  GpsTime t{};
  CHECK(c.now(&t) == HalStatus::NotReady);
}

TEST(MeasurementClock, GivesTheLastMeasurementTimeTag) {
  MeasurementClock c;
  GpsTime in{};
  in.week = 1134;
  in.tow_ns = 300000000000ULL;
  c.on_measurement(in);
  GpsTime t{};
  CHECK(c.now(&t) == HalStatus::Ok);
  CHECK(t == in);
  c.reset();
  CHECK(c.now(&t) == HalStatus::NotReady);
}

TEST(MeasurementClock, MeasuresIntervalsAcrossAWeekBoundary) {
  GpsTime a{};
  a.week = 1134;
  a.tow_ns = kNanosecondsPerWeek - 1000000000ULL;  // one second before the week ends
  GpsTime b{};
  b.week = 1135;
  b.tow_ns = 299000000000ULL;
  DOUBLES_EQUAL(300.0, seconds_between(a, b), 1e-9);
  DOUBLES_EQUAL(-300.0, seconds_between(b, a), 1e-9);
}

// ---- event table

TEST_GROUP(Events){};

TEST(Events, HaveTextAndUnknownIdsSaySo) {
  STRCMP_EQUAL("boot", event_text(1));
  STRCMP_EQUAL("training converged",
               event_text(static_cast<std::uint16_t>(EventId::TrainingConverged)));
  STRCMP_EQUAL("unknown", event_text(0));
  STRCMP_EQUAL("unknown", event_text(999));
}
