// Codec: every packet type refuses a time beyond the week, a buffer one
// byte short and a null buffer, and still encodes into an exact one (a
// table segment also a length outside 1..512); the
// APID queries answer "unknown" (or zero) for an APID the ICD does not have.
#include "hal/codec.hpp"
#include "hal/packets.hpp"

#include <array>
#include <cstdint>

#include "CppUTest/TestHarness.h"

using gpsatt::hal::Apid;
using gpsatt::hal::EncodeResult;
using gpsatt::hal::HalStatus;

namespace {

std::array<std::uint8_t, 4096> g_buf{};

template <typename P>
void check_refusals(const P& p, const char* what) {
  const EncodeResult exact = gpsatt::hal::encode(p, 1, g_buf.data(), g_buf.size());
  CHECK_TEXT(exact.ok(), what);
  CHECK_TEXT(exact.size > 0, what);
  const EncodeResult fits = gpsatt::hal::encode(p, 1, g_buf.data(), exact.size);
  CHECK_TEXT(fits.ok(), what);
  const EncodeResult short_one = gpsatt::hal::encode(p, 1, g_buf.data(), exact.size - 1);
  CHECK_TEXT(short_one.status == HalStatus::BufferTooSmall, what);
  UNSIGNED_LONGS_EQUAL_TEXT(0, short_one.size, what);
  const EncodeResult null_out = gpsatt::hal::encode(p, 1, nullptr, g_buf.size());
  CHECK_TEXT(null_out.status == HalStatus::BufferTooSmall, what);
  P late = p;
  late.time.tow_ns = gpsatt::hal::kNanosecondsPerWeek;  // one past the last nanosecond
  const EncodeResult bad_time = gpsatt::hal::encode(late, 1, g_buf.data(), g_buf.size());
  CHECK_TEXT(bad_time.status == HalStatus::InvalidArgument, what);
  UNSIGNED_LONGS_EQUAL_TEXT(0, bad_time.size, what);
}

}  // namespace

TEST_GROUP(CodecRefusals){};

TEST(CodecRefusals, EveryPacketTypeRefusesABadTimeAShortBufferAndANullOne) {
  check_refusals(gpsatt::hal::Measurement{}, "measurement");
  check_refusals(gpsatt::hal::Navigation{}, "navigation");
  check_refusals(gpsatt::hal::Ephemeris{}, "ephemeris");
  check_refusals(gpsatt::hal::AttitudeReference{}, "attitude reference");
  check_refusals(gpsatt::hal::Telecommand{}, "telecommand");
  check_refusals(gpsatt::hal::TmAttitude{}, "tm attitude");
  check_refusals(gpsatt::hal::TmLos{}, "tm los");
  check_refusals(gpsatt::hal::TmCalibration{}, "tm calibration");
  check_refusals(gpsatt::hal::TmEvent{}, "tm event");
  check_refusals(gpsatt::hal::TmHealth{}, "tm health");
}

// TABLE_UPLOAD and TM_TABLE: the same refusals, and a segment of no byte
// or of more than 512 is not encoded at all.
TEST(CodecRefusals, ATableSegmentRefusesTheSameAndALengthOutsideOneTo512) {
  gpsatt::hal::TableUpload up;
  up.count = 1;
  up.image_length = 1;
  up.length = 1;
  check_refusals(up, "table upload");
  gpsatt::hal::TmTable tm;
  tm.count = 1;
  tm.image_length = 1;
  tm.length = 1;
  check_refusals(tm, "tm table");
  for (const std::uint16_t length : {std::uint16_t{0}, std::uint16_t{513}}) {
    up.length = length;
    tm.length = length;
    const EncodeResult a = gpsatt::hal::encode(up, 1, g_buf.data(), g_buf.size());
    const EncodeResult b = gpsatt::hal::encode(tm, 1, g_buf.data(), g_buf.size());
    CHECK(a.status == HalStatus::InvalidArgument);
    CHECK(b.status == HalStatus::InvalidArgument);
    UNSIGNED_LONGS_EQUAL(0, a.size + b.size);
  }
}

TEST(CodecRefusals, APacketOfAnApidNotInTheIcdIsNotEncoded) {
  gpsatt::hal::Packet p;
  p.apid = static_cast<Apid>(0x7FF);
  const EncodeResult r = gpsatt::hal::encode(p, g_buf.data(), g_buf.size());
  CHECK(r.status == HalStatus::InvalidArgument);
  UNSIGNED_LONGS_EQUAL(0, r.size);
}

TEST(CodecRefusals, TheApidQueriesAnswerUnknownForAnApidNotInTheIcd) {
  const Apid none = static_cast<Apid>(0x7FF);
  CHECK_FALSE(gpsatt::hal::apid_is_known(0x7FF));
  CHECK_FALSE(gpsatt::hal::apid_is_telecommand(none));
  STRCMP_EQUAL("unknown", gpsatt::hal::apid_name(none));
  UNSIGNED_LONGS_EQUAL(0, gpsatt::hal::apid_index(none));
  UNSIGNED_LONGS_EQUAL(0, gpsatt::hal::apid_min_bytes(none));
  UNSIGNED_LONGS_EQUAL(0, gpsatt::hal::apid_max_bytes(none));
  CHECK(gpsatt::hal::apid_is_known(static_cast<std::uint16_t>(Apid::Measurement)));
  CHECK(gpsatt::hal::apid_min_bytes(Apid::Measurement) > 0);
}
