// MEASUREMENT version 2 (hal/ICD.md section 3.1): formats 1 and 2 round
// trip bit for bit, a format-0 packet converts as the ICD says, and every
// range of the section has its refusal (one field changed, the rest sound),
// with the values on each boundary accepted.
#include <cmath>
#include <cstdint>
#include <cstring>

#include "hal/codec.hpp"
#include "hal/crc16.hpp"
#include "hal/decoder.hpp"
#include "hal/uplink_checks.hpp"
#include "tests/hal/samples.hpp"
#include "tests/support/constants.hpp"

#include "CppUTest/TestHarness.h"

using namespace gpsatt::hal;
using gpsatt::test::kInf;
using gpsatt::test::kNaN;

namespace {
// Large objects at file scope: the targets' test stacks are small.
Packet g_in;
Packet g_out;
Packet g_again;
std::uint8_t g_buf[kMaxPacketBytes];
std::uint8_t g_buf2[kMaxPacketBytes];
std::size_t g_n = 0;

constexpr std::size_t kUser = 16;  // the user data's offset in the packet

std::uint64_t bits(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof(b));
  return b;
}

MeasurementChannel& ch(std::size_t i) {
  return g_in.body.measurement.channels[i];
}

// Encodes g_in and parses it with the flight module's checks.
DecodeStatus round() {
  const EncodeResult e = encode(g_in, g_buf, sizeof g_buf);
  CHECK_TRUE(e.ok());
  g_n = e.size;
  return parse_packet(g_buf, g_n, &g_out, kUplinkChecks);
}

void reseal() {
  const std::uint16_t c = crc16(g_buf, g_n - 2);
  g_buf[g_n - 2] = static_cast<std::uint8_t>(c >> 8U);
  g_buf[g_n - 1] = static_cast<std::uint8_t>(c & 0xFFU);
}

void expect(DecodeStatus want, DecodeStatus got) {
  STRCMP_EQUAL(decode_status_name(want), decode_status_name(got));
}

// A binary64 field bounded by +-limit: NaN and infinities are not finite,
// both limits accepted (`other` is another field of the same range), a
// value just beyond (`beyond`) out of range.
void expect_bounded(double* field, double* other, double limit, double beyond) {
  *field = kNaN;
  expect(DecodeStatus::NotFinite, round());
  *field = -kInf;
  expect(DecodeStatus::NotFinite, round());
  *field = -limit;
  *other = limit;
  expect(DecodeStatus::Accepted, round());
  *field = beyond;
  expect(DecodeStatus::ValueOutOfRange, round());
}

// The decoded g_out encodes to the bytes g_buf it was decoded from.
void expect_encodes_back() {
  const EncodeResult e = encode(g_out, g_buf2, sizeof g_buf2);
  CHECK_TRUE(e.ok());
  UNSIGNED_LONGS_EQUAL(g_n, e.size);
  MEMCMP_EQUAL(g_buf, g_buf2, g_n);
}

void expect_channels_equal(const Measurement& a, const Measurement& b) {
  UNSIGNED_LONGS_EQUAL(a.format, b.format);
  UNSIGNED_LONGS_EQUAL(a.n_channels, b.n_channels);
  for (std::size_t i = 0; i < a.n_channels; ++i) {
    const MeasurementChannel& x = a.channels[i];
    const MeasurementChannel& y = b.channels[i];
    UNSIGNED_LONGS_EQUAL(x.prn, y.prn);
    UNSIGNED_LONGS_EQUAL(x.flags, y.flags);
    UNSIGNED_LONGS_EQUAL(x.cycle_slips, y.cycle_slips);
    for (std::size_t k = 0; k < kAntennas; ++k) {
      UNSIGNED_LONGS_EQUAL(x.antenna_status[k], y.antenna_status[k]);
      UNSIGNED_LONGS_EQUAL(x.antenna_slips[k], y.antenna_slips[k]);
      UNSIGNED_LONGS_EQUAL(x.lock_time_s[k], y.lock_time_s[k]);
      CHECK(bits(x.cn0_dbhz[k]) == bits(y.cn0_dbhz[k]));
      CHECK(bits(x.phase_cycles[k]) == bits(y.phase_cycles[k]));
      CHECK(bits(x.pseudorange_m[k]) == bits(y.pseudorange_m[k]));
    }
    for (std::size_t k = 0; k < kBaselines; ++k) {
      CHECK(bits(x.sd_cycles[k]) == bits(y.sd_cycles[k]));
    }
  }
}
}  // namespace

TEST_GROUP(MeasurementV2){};

TEST(MeasurementV2, ChannelSizesAndTheLargestPacketAreTheIcds) {
  UNSIGNED_LONGS_EQUAL(60, measurement_channel_bytes(kFormatV1));
  UNSIGNED_LONGS_EQUAL(76, measurement_channel_bytes(kFormatSingleDifferences));
  UNSIGNED_LONGS_EQUAL(116, measurement_channel_bytes(kFormatRawPhase));
  UNSIGNED_LONGS_EQUAL(0, measurement_channel_bytes(3));
  UNSIGNED_LONGS_EQUAL(1412, kMaxPacketBytes);
  test::make_measurement(12, 1.0, &g_in);
  expect(DecodeStatus::Accepted, round());
  UNSIGNED_LONGS_EQUAL(740, g_n);
  test::make_measurement_v2(kFormatSingleDifferences, 12, 1.0, &g_in);
  expect(DecodeStatus::Accepted, round());
  UNSIGNED_LONGS_EQUAL(18 + 2 + 76 * 12, g_n);
  test::make_measurement_v2(kFormatRawPhase, 12, 1.0, &g_in);
  expect(DecodeStatus::Accepted, round());
  UNSIGNED_LONGS_EQUAL(1412, g_n);
  UNSIGNED_LONGS_EQUAL(kFormatRawPhase, g_buf[kUser + 1]);  // the format byte
}

TEST(MeasurementV2, FormatsOneAndTwoRoundTripBitForBit) {
  for (std::uint8_t f = kFormatSingleDifferences; f <= kFormatRawPhase; ++f) {
    test::make_measurement_v2(f, 12, 7.0, &g_in);
    expect(DecodeStatus::Accepted, round());
    expect_channels_equal(g_in.body.measurement, g_out.body.measurement);
    expect_encodes_back();
  }
}

TEST(MeasurementV2, TheChannelIsLaidOutAsTheIcdSays) {
  test::make_measurement_v2(kFormatRawPhase, 1, 7.0, &g_in);
  ch(0).antenna_status = {1, 3, 5, 1};
  ch(0).antenna_slips = {9, 8, 7, 6};
  ch(0).lock_time_s = {0x0102, 0x0304, 0x0506, 0x0708};
  ch(0).phase_cycles[3] = -2.0;
  ch(0).pseudorange_m[0] = 2.0e7;
  expect(DecodeStatus::Accepted, round());
  const std::uint8_t* c = g_buf + kUser + 2;
  UNSIGNED_LONGS_EQUAL(3, c[0]);  // PRN
  UNSIGNED_LONGS_EQUAL(0, c[1]);  // flags
  const std::uint8_t head[18] = {1, 3, 5, 1, 9, 8, 7, 6, 1, 2, 3, 4, 5, 6, 7, 8, 0, 0};
  MEMCMP_EQUAL(head, c + 2, 18);
  const std::uint8_t minus_two[8] = {0xC0, 0x00, 0, 0, 0, 0, 0, 0};
  MEMCMP_EQUAL(minus_two, c + 52 + 24, 8);                                 // phase of antenna 3
  const std::uint8_t twenty_mm[8] = {0x41, 0x73, 0x12, 0xD0, 0, 0, 0, 0};  // 2e7
  MEMCMP_EQUAL(twenty_mm, c + 84, 8);  // pseudorange of antenna 0
}

TEST(MeasurementV2, AFormatZeroPacketConvertsToPerAntennaFields) {
  test::make_measurement(4, 3.0, &g_in);
  ch(1).flags = kChannelAmbiguityResolved;  // not tracking
  ch(2).cycle_slips = 77;
  expect(DecodeStatus::Accepted, round());
  const Measurement& m = g_out.body.measurement;
  UNSIGNED_LONGS_EQUAL(kFormatV1, m.format);
  for (std::size_t i = 0; i < 4; ++i) {
    const std::uint8_t want = i == 1 ? 0 : kAntennaTracking;
    for (std::size_t a = 0; a < kAntennas; ++a) {
      UNSIGNED_LONGS_EQUAL(want, m.channels[i].antenna_status[a]);
      UNSIGNED_LONGS_EQUAL(0, m.channels[i].lock_time_s[a]);
      UNSIGNED_LONGS_EQUAL(a == 0 ? ch(i).cycle_slips : 0, m.channels[i].antenna_slips[a]);
      CHECK(bits(ch(i).cn0_dbhz[a]) == bits(m.channels[i].cn0_dbhz[a]));
    }
    UNSIGNED_LONGS_EQUAL(ch(i).flags, m.channels[i].flags);
    UNSIGNED_LONGS_EQUAL(ch(i).cycle_slips, m.channels[i].cycle_slips);
    for (std::size_t k = 0; k < kBaselines; ++k) {
      CHECK(bits(ch(i).sd_cycles[k]) == bits(m.channels[i].sd_cycles[k]));
    }
  }
  UNSIGNED_LONGS_EQUAL(77, m.channels[2].antenna_slips[0]);
  // The converted packet encodes back to the same version-1 bytes.
  expect_encodes_back();
}

TEST(MeasurementV2, TheEncoderRefusesAnUnknownFormat) {
  test::make_measurement_v2(kFormatRawPhase, 2, 1.0, &g_in);
  g_in.body.measurement.format = 3;
  CHECK(encode(g_in, g_buf, sizeof g_buf).status == HalStatus::InvalidArgument);
  g_in.body.measurement.format = kFormatRawPhase;
  CHECK(encode(g_in, g_buf, 18 + 2 + 116 * 2 - 1).status == HalStatus::BufferTooSmall);
}

TEST(MeasurementV2, AnUnknownFormatIsOutOfRange) {
  const std::uint8_t formats[3] = {3, 0x80, 0xFF};
  for (const std::uint8_t f : formats) {
    test::make_measurement_v2(kFormatSingleDifferences, 3, 1.0, &g_in);
    expect(DecodeStatus::Accepted, round());
    g_buf[kUser + 1] = f;
    reseal();
    expect(DecodeStatus::ValueOutOfRange, parse_packet(g_buf, g_n, &g_out, kUplinkChecks));
  }
}

TEST(MeasurementV2, ALengthOfAnotherFormatIsABadLength) {
  // Each format's packet relabelled as each other format.
  const std::uint8_t n = 3;
  for (std::uint8_t f = 0; f < kMeasurementFormats; ++f) {
    for (std::uint8_t as = 0; as < kMeasurementFormats; ++as) {
      if (f == 0) {
        test::make_measurement(n, 1.0, &g_in);
      } else {
        test::make_measurement_v2(f, n, 1.0, &g_in);
      }
      expect(DecodeStatus::Accepted, round());
      g_buf[kUser + 1] = as;
      reseal();
      expect(f == as ? DecodeStatus::Accepted : DecodeStatus::BadLength,
             parse_packet(g_buf, g_n, &g_out, kUplinkChecks));
    }
  }
}

TEST(MeasurementV2, FlagsOtherThanTheFormatsAreOutOfRange) {
  test::make_measurement_v2(kFormatSingleDifferences, 3, 1.0, &g_in);
  ch(1).flags = kChannelTracking;  // format 0's flag, not format 1's
  expect(DecodeStatus::ValueOutOfRange, round());
  ch(1).flags = 0x80;
  expect(DecodeStatus::ValueOutOfRange, round());
  test::make_measurement_v2(kFormatRawPhase, 3, 1.0, &g_in);
  ch(2).flags = kChannelAmbiguityResolved;  // format 2 resolves nothing
  expect(DecodeStatus::ValueOutOfRange, round());
}

TEST(MeasurementV2, UndefinedAntennaStatusBitsAreOutOfRange) {
  for (std::uint8_t f = kFormatSingleDifferences; f <= kFormatRawPhase; ++f) {
    for (std::size_t a = 0; a < kAntennas; ++a) {
      test::make_measurement_v2(f, 3, 1.0, &g_in);
      ch(0).antenna_status[a] = static_cast<std::uint8_t>(kAntennaTracking | 0x08);
      expect(DecodeStatus::ValueOutOfRange, round());
    }
    test::make_measurement_v2(f, 3, 1.0, &g_in);
    ch(0).antenna_status[1] = kAntennaStatusMask;  // every defined bit: accepted
    expect(DecodeStatus::Accepted, round());
  }
}

TEST(MeasurementV2, ANonZeroReservedFieldIsOutOfRange) {
  for (std::uint8_t f = kFormatSingleDifferences; f <= kFormatRawPhase; ++f) {
    for (std::size_t byte = 0; byte < 2; ++byte) {
      test::make_measurement_v2(f, 3, 1.0, &g_in);
      expect(DecodeStatus::Accepted, round());
      g_buf[kUser + 2 + measurement_channel_bytes(f) + 18 + byte] = 1;  // channel 1
      reseal();
      expect(DecodeStatus::ValueOutOfRange, parse_packet(g_buf, g_n, &g_out, kUplinkChecks));
    }
  }
  test::make_measurement(3, 1.0, &g_in);  // format 0's reserved byte 3 of a channel
  expect(DecodeStatus::Accepted, round());
  g_buf[kUser + 2 + 3] = 1;
  reseal();
  expect(DecodeStatus::ValueOutOfRange, parse_packet(g_buf, g_n, &g_out, kUplinkChecks));
}

TEST(MeasurementV2, PrnsAreCheckedInEveryFormat) {
  for (std::uint8_t f = kFormatSingleDifferences; f <= kFormatRawPhase; ++f) {
    test::make_measurement_v2(f, 3, 1.0, &g_in);
    ch(2).prn = 0;
    expect(DecodeStatus::PrnOutOfRange, round());
    ch(2).prn = 33;
    expect(DecodeStatus::PrnOutOfRange, round());
    ch(2).prn = ch(0).prn;
    expect(DecodeStatus::DuplicatePrn, round());
  }
}

TEST(MeasurementV2, CarrierToNoiseIsFiniteWithinZeroToHundredAndZeroWhenNotTracking) {
  for (std::uint8_t f = kFormatSingleDifferences; f <= kFormatRawPhase; ++f) {
    test::make_measurement_v2(f, 3, 1.0, &g_in);
    ch(0).cn0_dbhz[1] = kNaN;
    expect(DecodeStatus::NotFinite, round());
    ch(0).cn0_dbhz[1] = kInf;
    expect(DecodeStatus::NotFinite, round());
    ch(0).cn0_dbhz[1] = 100.0;
    ch(0).cn0_dbhz[2] = 0.0;
    expect(DecodeStatus::Accepted, round());
    ch(0).cn0_dbhz[1] = std::nextafter(100.0, 200.0);
    expect(DecodeStatus::ValueOutOfRange, round());
    ch(0).cn0_dbhz[1] = -1e-300;
    expect(DecodeStatus::ValueOutOfRange, round());
    test::make_measurement_v2(f, 3, 1.0, &g_in);
    ch(1).cn0_dbhz[2] = 30.0;  // antenna 2 of channel 1 does not track
    expect(DecodeStatus::ValueOutOfRange, round());
  }
}

TEST(MeasurementV2, SingleDifferencesAreFiniteBoundedAndZeroUnlessBothAntennasTrack) {
  test::make_measurement_v2(kFormatSingleDifferences, 3, 1.0, &g_in);
  expect_bounded(&ch(0).sd_cycles[2], &ch(0).sd_cycles[0], 1e6, -1.0000000001e6);
  test::make_measurement_v2(kFormatSingleDifferences, 3, 1.0, &g_in);
  ch(1).sd_cycles[1] = 0.5;  // baseline 2: its slave does not track
  expect(DecodeStatus::ValueOutOfRange, round());
  test::make_measurement_v2(kFormatSingleDifferences, 3, 1.0, &g_in);
  ch(2).antenna_status[0] = 0;  // the master does not track: every sd must be 0
  ch(2).cn0_dbhz[0] = 0.0;
  expect(DecodeStatus::ValueOutOfRange, round());
  ch(2).sd_cycles = {0.0, 0.0, 0.0};
  expect(DecodeStatus::Accepted, round());
}

TEST(MeasurementV2, RawPhaseIsFiniteBoundedAndZeroWhenNotTracking) {
  test::make_measurement_v2(kFormatRawPhase, 3, 1.0, &g_in);
  expect_bounded(&ch(0).phase_cycles[3], &ch(0).phase_cycles[0], 1e12, 1.0000001e12);
  test::make_measurement_v2(kFormatRawPhase, 3, 1.0, &g_in);
  ch(1).phase_cycles[2] = 1.0;  // antenna 2 of channel 1 does not track
  expect(DecodeStatus::ValueOutOfRange, round());
}

TEST(MeasurementV2, PseudorangeIsZeroOrWithinTheLeoToGpsBounds) {
  test::make_measurement_v2(kFormatRawPhase, 3, 1.0, &g_in);
  ch(0).pseudorange_m[1] = kNaN;
  expect(DecodeStatus::NotFinite, round());
  ch(0).pseudorange_m[1] = -kInf;
  expect(DecodeStatus::NotFinite, round());
  ch(0).pseudorange_m = {0.0, kMinPseudorangeM, kMaxPseudorangeM, 2.2e7};
  expect(DecodeStatus::Accepted, round());
  ch(0).pseudorange_m[1] = 1.8999999e7;
  expect(DecodeStatus::ValueOutOfRange, round());
  ch(0).pseudorange_m[1] = 3.0000001e7;
  expect(DecodeStatus::ValueOutOfRange, round());
  ch(0).pseudorange_m[1] = -2.0e7;
  expect(DecodeStatus::ValueOutOfRange, round());
}

TEST(MeasurementV2, ARejectedFormatTwoPacketLeavesTheDecoderInStep) {
  // A refused format-2 packet is skipped whole; the format-1 packet behind
  // it is accepted.
  static Decoder dec;
  dec.configure(receiver_and_ground_mask());
  test::make_measurement_v2(kFormatRawPhase, 12, 1.0, &g_in);
  ch(5).pseudorange_m[0] = 1.0;
  EncodeResult e = encode(g_in, g_buf, sizeof g_buf);
  CHECK_TRUE(e.ok());
  FeedResult r = dec.feed(g_buf, e.size);
  CHECK(r.status == DecodeStatus::NeedMore);
  UNSIGNED_LONGS_EQUAL(1, dec.rejections(DecodeStatus::ValueOutOfRange));
  test::make_measurement_v2(kFormatSingleDifferences, 12, 2.0, &g_in);
  e = encode(g_in, g_buf, sizeof g_buf);
  CHECK_TRUE(e.ok());
  r = dec.feed(g_buf, e.size);
  CHECK(r.status == DecodeStatus::Accepted);
  UNSIGNED_LONGS_EQUAL(e.size, r.consumed);
  UNSIGNED_LONGS_EQUAL(kFormatSingleDifferences, dec.packet().body.measurement.format);
  UNSIGNED_LONGS_EQUAL(0, dec.bytes_discarded());
}
