#include <cstdint>
#include <cstring>
#include <limits>

#include "hal/codec.hpp"
#include "hal/crc16.hpp"
#include "hal/decoder.hpp"
#include "hal/tm_checks.hpp"
#include "tests/hal/samples.hpp"
#include "tests/support/constants.hpp"

#include "CppUTest/TestHarness.h"

using namespace gpsatt::hal;

namespace {

// Large objects at file scope: the targets' test stacks are small.
Decoder g_dec;
Packet g_pkt;
std::uint8_t g_one[kMaxPacketBytes];
std::uint8_t g_follow[kMaxPacketBytes];
constexpr std::size_t kStreamCap = 24 * 1024;
std::uint8_t g_stream[kStreamCap];
std::uint8_t g_expect[kStreamCap];
std::uint8_t g_got[kStreamCap];
std::size_t g_got_len = 0;
std::size_t g_got_count = 0;

using gpsatt::test::kInf;
using gpsatt::test::kNaN;

std::size_t encode_packet(const Packet& p, std::uint8_t* out) {
  const EncodeResult e = encode(p, out, kMaxPacketBytes);
  CHECK_TRUE(e.ok());
  return e.size;
}

// Recomputes the CRC after a deliberate change to the bytes.
void recrc(std::uint8_t* b, std::size_t n) {
  const std::uint16_t c = crc16(b, n - 2);
  b[n - 2] = static_cast<std::uint8_t>(c >> 8);
  b[n - 1] = static_cast<std::uint8_t>(c & 0xFF);
}

void on_accepted() {
  const EncodeResult e = encode(g_dec.packet(), g_got + g_got_len, kStreamCap - g_got_len);
  CHECK_TRUE(e.ok());
  g_got_len += e.size;
  ++g_got_count;
}

// Feeds n bytes in one call sequence, collecting every accepted packet
// (re-encoded) into g_got.
void feed_bytes(const std::uint8_t* b, std::size_t n) {
  std::size_t off = 0;
  for (std::size_t guard = 0; guard <= n + 1; ++guard) {
    const FeedResult r = g_dec.feed(b + off, n - off);
    off += r.consumed;
    CHECK(off <= n);
    if (r.status != DecodeStatus::Accepted) {
      UNSIGNED_LONGS_EQUAL(n, off);  // NeedMore means everything was taken
      return;
    }
    on_accepted();
  }
  FAIL("feed did not finish");
}

void finish() {
  for (std::size_t guard = 0; guard < 64; ++guard) {
    if (g_dec.flush().status != DecodeStatus::Accepted) {
      return;
    }
    on_accepted();
  }
  FAIL("flush did not finish");
}

// A valid follow-up after the packet under test, long enough to complete
// any candidate length (a 12-channel MEASUREMENT at a later time).
std::size_t follow_up(double second) {
  Packet p;
  test::make_measurement(12, second, &p);
  return encode_packet(p, g_follow);
}

// Feeds bytes then a valid follow-up; the packet under test must be
// rejected for `reason` (and that counter alone moves), the follow-up accepted.
void expect_rejected(const std::uint8_t* b, std::size_t n, DecodeStatus reason) {
  const std::size_t nf = follow_up(5000.0);
  feed_bytes(b, n);
  feed_bytes(g_follow, nf);
  finish();
  STRCMP_EQUAL(decode_status_name(reason), decode_status_name(g_dec.last_rejection()));
  UNSIGNED_LONGS_EQUAL(1, g_dec.rejections(reason));
  UNSIGNED_LONGS_EQUAL(1, g_dec.rejected_total());
  UNSIGNED_LONGS_EQUAL(1, g_dec.accepted_total());
  UNSIGNED_LONGS_EQUAL(1, g_dec.accepted(Apid::Measurement));
  UNSIGNED_LONGS_EQUAL(nf, g_got_len);
  MEMCMP_EQUAL(g_follow, g_got, nf);
}

void expect_struct_rejected(const Packet& p, DecodeStatus reason) {
  const std::size_t n = encode_packet(p, g_one);
  expect_rejected(g_one, n, reason);
}

}  // namespace

// clang-format off
TEST_GROUP(Decoder) {
  void setup() override {
    g_dec.configure(all_apids_mask(), kGroundChecks);
    g_got_len = 0;
    g_got_count = 0;
  }
};
// clang-format on

// ---- acceptance and flow

TEST(Decoder, AcceptsEveryPacketTypeAndCountsEach) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < test::kSampleCount; ++i) {
    test::make_sample(i, 10.0, &g_pkt);
    n += encode_packet(g_pkt, g_stream + n);
  }
  feed_bytes(g_stream, n);
  UNSIGNED_LONGS_EQUAL(test::kSampleCount, g_dec.accepted_total());
  UNSIGNED_LONGS_EQUAL(1, g_dec.accepted(Apid::Ephemeris));
  UNSIGNED_LONGS_EQUAL(1, g_dec.accepted(Apid::TmHealth));
  UNSIGNED_LONGS_EQUAL(0, g_dec.rejected_total());
  UNSIGNED_LONGS_EQUAL(0, g_dec.bytes_discarded());
  UNSIGNED_LONGS_EQUAL(n, g_got_len);
  MEMCMP_EQUAL(g_stream, g_got, n);
}

TEST(Decoder, StopsRightAfterEachAcceptedPacketSoNoneIsLost) {
  test::make_sample(1, 1.0, &g_pkt);
  const std::size_t a = encode_packet(g_pkt, g_stream);
  test::make_sample(3, 1.0, &g_pkt);
  const std::size_t b = encode_packet(g_pkt, g_stream + a);
  FeedResult r = g_dec.feed(g_stream, a + b);
  CHECK(r.status == DecodeStatus::Accepted);
  UNSIGNED_LONGS_EQUAL(a, r.consumed);
  CHECK(g_dec.packet().apid == Apid::Navigation);
  r = g_dec.feed(g_stream + a, b);
  CHECK(r.status == DecodeStatus::Accepted);
  UNSIGNED_LONGS_EQUAL(b, r.consumed);
  CHECK(g_dec.packet().apid == Apid::AttitudeReference);
  r = g_dec.feed(g_stream + a + b, 0);
  CHECK(r.status == DecodeStatus::NeedMore);
  UNSIGNED_LONGS_EQUAL(0, r.consumed);
}

TEST(Decoder, AnyChunkingGivesTheSamePackets) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < 40; ++k) {
    test::make_sample(k % test::kSampleCount, 20.0 + static_cast<double>(k), &g_pkt);
    n += encode_packet(g_pkt, g_stream + n);
  }
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    g_dec.configure(all_apids_mask(), kGroundChecks);
    g_got_len = 0;
    test::Rng rng{seed * 0x9E3779B97F4A7C15ULL};
    std::size_t off = 0;
    while (off < n) {  // chunk sizes 0..(1, 16, 800) by seed
      const std::size_t max_chunk = (seed % 3 == 0) ? 1 : (seed % 3 == 1 ? 16 : 800);
      std::size_t c = rng.below(max_chunk + 1);
      if (c > n - off) {
        c = n - off;
      }
      feed_bytes(g_stream + off, c);
      off += c;
    }
    finish();
    UNSIGNED_LONGS_EQUAL(40, g_dec.accepted_total());
    UNSIGNED_LONGS_EQUAL(0, g_dec.rejected_total());
    UNSIGNED_LONGS_EQUAL(n, g_got_len);
    MEMCMP_EQUAL(g_stream, g_got, n);
  }
}

TEST(Decoder, FindsEveryPacketAmongGarbageBeforeBetweenAndAfter) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    g_dec.configure(all_apids_mask(), kGroundChecks);
    g_got_len = 0;
    test::Rng rng{seed * 0x2545F4914F6CDD1DULL};
    std::size_t n = 0;
    std::size_t ne = 0;
    std::size_t garbage = 0;
    for (std::size_t k = 0; k <= 30; ++k) {
      const std::size_t g = (k == 0 || k == 30) ? 200 : rng.below(60);
      for (std::size_t i = 0; i < g; ++i) {
        g_stream[n++] = static_cast<std::uint8_t>(rng.next() >> 24);
      }
      garbage += g;
      if (k == 30) {
        break;
      }
      test::make_sample(k % test::kSampleCount, 50.0 + static_cast<double>(k), &g_pkt);
      const std::size_t s = encode_packet(g_pkt, g_stream + n);
      std::memcpy(g_expect + ne, g_stream + n, s);
      n += s;
      ne += s;
    }
    std::size_t off = 0;
    while (off < n) {
      std::size_t c = 1 + rng.below(300);
      c = c > n - off ? n - off : c;
      feed_bytes(g_stream + off, c);
      off += c;
    }
    finish();
    UNSIGNED_LONGS_EQUAL(30, g_dec.accepted_total());
    UNSIGNED_LONGS_EQUAL(ne, g_got_len);
    MEMCMP_EQUAL(g_expect, g_got, ne);
    // Every garbage byte, and nothing else, was discarded.
    UNSIGNED_LONGS_EQUAL(garbage, g_dec.bytes_discarded());
  }
}

TEST(Decoder, FindsAPacketHiddenBehindAFakeHeader) {
  // A plausible MEASUREMENT header claiming 740 bytes, then real packets:
  // the fake's CRC fails and the decoder re-examines what it buffered.
  const std::uint8_t fake[6] = {0x08, 0x10, 0xC0, 0x00, 0x02, 0xDD};
  std::memcpy(g_stream, fake, 6);
  std::size_t n = 6;
  for (std::size_t k = 0; k < 4; ++k) {
    test::make_sample(k, 70.0, &g_pkt);
    n += encode_packet(g_pkt, g_stream + n);
  }
  feed_bytes(g_stream, n);
  finish();
  UNSIGNED_LONGS_EQUAL(4, g_dec.accepted_total());
  UNSIGNED_LONGS_EQUAL(6, g_dec.bytes_discarded());
  UNSIGNED_LONGS_EQUAL(n - 6, g_got_len);
  MEMCMP_EQUAL(g_stream + 6, g_got, n - 6);
}

TEST(Decoder, FlushFindsAPacketBehindACandidateThatRunsPastTheEnd) {
  const std::uint8_t fake[6] = {0x08, 0x10, 0xC0, 0x00, 0x02, 0xDD};
  std::memcpy(g_stream, fake, 6);
  test::make_sample(1, 80.0, &g_pkt);
  const std::size_t s = encode_packet(g_pkt, g_stream + 6);
  feed_bytes(g_stream, 6 + s);
  UNSIGNED_LONGS_EQUAL(0, g_dec.accepted_total());  // still waiting for the fake's 740 bytes
  finish();
  UNSIGNED_LONGS_EQUAL(1, g_dec.accepted_total());
  UNSIGNED_LONGS_EQUAL(1, g_dec.rejections(DecodeStatus::BadLength));  // the truncated candidate
  MEMCMP_EQUAL(g_stream + 6, g_got, s);
}

TEST(Decoder, CountsAHeaderFailureOncePerLossOfSync) {
  std::memset(g_stream, 0xFF, 100);  // version 7 at every offset
  feed_bytes(g_stream, 100);
  UNSIGNED_LONGS_EQUAL(1, g_dec.rejections(DecodeStatus::BadHeader));
  UNSIGNED_LONGS_EQUAL(95, g_dec.bytes_discarded());  // the last 5 wait for a sixth
  test::make_sample(1, 1.0, &g_pkt);
  const std::size_t s = encode_packet(g_pkt, g_stream);
  feed_bytes(g_stream, s);
  UNSIGNED_LONGS_EQUAL(1, g_dec.accepted_total());
  std::memset(g_stream, 0xFF, 100);
  feed_bytes(g_stream, 100);  // in step again: the next failure counts
  UNSIGNED_LONGS_EQUAL(2, g_dec.rejections(DecodeStatus::BadHeader));
}

TEST(Decoder, RandomBytesAreNeverAccepted) {
  test::Rng rng{12345};
  for (std::size_t i = 0; i < kStreamCap; ++i) {
    g_stream[i] = static_cast<std::uint8_t>(rng.next() >> 32);
  }
  feed_bytes(g_stream, kStreamCap);
  finish();
  UNSIGNED_LONGS_EQUAL(0, g_dec.accepted_total());
  UNSIGNED_LONGS_EQUAL(kStreamCap, g_dec.bytes_discarded());
}

TEST(Decoder, EverySingleBitFlipOfEveryPacketTypeIsRejected) {
  for (std::size_t i = 0; i < test::kSampleCount; ++i) {
    test::make_sample(i, 90.0, &g_pkt);
    const std::size_t n = encode_packet(g_pkt, g_stream);
    const std::size_t nf = follow_up(6000.0);
    for (std::size_t bit = 0; bit < 8 * n; ++bit) {
      g_dec.configure(all_apids_mask(), kGroundChecks);
      g_got_len = 0;
      std::memcpy(g_one, g_stream, n);
      g_one[bit / 8] = static_cast<std::uint8_t>(g_one[bit / 8] ^ (0x80U >> (bit % 8)));
      feed_bytes(g_one, n);
      feed_bytes(g_follow, nf);
      finish();
      // The flipped packet is refused, the follow-up is not lost.
      if (g_dec.accepted_total() != 1 || g_got_len != nf || g_dec.rejected_total() < 1) {
        FAIL("a bit flip was accepted or cost the next packet");
      }
      CHECK(packet_time(g_dec.packet()) == test::time_at(6000.0));
    }
  }
}

// ---- a rejected packet changes nothing

TEST(Decoder, ARejectedPacketLeavesThePacketAndTheTimeHistoryAlone) {
  test::make_measurement(3, 10.0, &g_pkt);
  std::size_t n = encode_packet(g_pkt, g_one);
  feed_bytes(g_one, n);
  UNSIGNED_LONGS_EQUAL(1, g_dec.accepted_total());
  // At t = 30 with a bad PRN: refused.
  test::make_measurement(3, 30.0, &g_pkt);
  g_pkt.body.measurement.channels[1].prn = 0;
  n = encode_packet(g_pkt, g_stream);
  const FeedResult r = g_dec.feed(g_stream, n);
  CHECK(r.status == DecodeStatus::NeedMore);
  UNSIGNED_LONGS_EQUAL(n, r.consumed);
  CHECK(packet_time(g_dec.packet()) == test::time_at(10.0));  // still the accepted one
  UNSIGNED_LONGS_EQUAL(5, g_dec.packet().body.measurement.channels[1].prn);
  // t = 20 is after the last accepted (10), though before the refused (30).
  test::make_measurement(3, 20.0, &g_pkt);
  n = encode_packet(g_pkt, g_stream);
  feed_bytes(g_stream, n);
  UNSIGNED_LONGS_EQUAL(2, g_dec.accepted_total());
  UNSIGNED_LONGS_EQUAL(1, g_dec.rejections(DecodeStatus::PrnOutOfRange));
}

// ---- every rejection reason, each with its counter

TEST(Decoder, RejectsAVersionOtherThanZero) {
  test::make_sample(0, 1.0, &g_pkt);
  const std::size_t n = encode_packet(g_pkt, g_one);
  g_one[0] = static_cast<std::uint8_t>(g_one[0] | 0x20);
  recrc(g_one, n);
  expect_rejected(g_one, n, DecodeStatus::BadHeader);
}

TEST(Decoder, RejectsTheWrongPacketTypeForTheApid) {
  test::make_sample(0, 1.0, &g_pkt);  // MEASUREMENT sent as a TC
  std::size_t n = encode_packet(g_pkt, g_one);
  g_one[0] = static_cast<std::uint8_t>(g_one[0] | 0x10);
  recrc(g_one, n);
  expect_rejected(g_one, n, DecodeStatus::BadHeader);
}

TEST(Decoder, RejectsATelecommandSentAsTelemetry) {
  test::make_sample(4, 1.0, &g_pkt);
  const std::size_t n = encode_packet(g_pkt, g_one);
  g_one[0] = static_cast<std::uint8_t>(g_one[0] & ~0x10);
  recrc(g_one, n);
  expect_rejected(g_one, n, DecodeStatus::BadHeader);
}

TEST(Decoder, RejectsAPacketWithoutSecondaryHeader) {
  test::make_sample(1, 1.0, &g_pkt);
  const std::size_t n = encode_packet(g_pkt, g_one);
  g_one[0] = static_cast<std::uint8_t>(g_one[0] & ~0x08);
  recrc(g_one, n);
  expect_rejected(g_one, n, DecodeStatus::BadHeader);
}

TEST(Decoder, RejectsASegmentedPacket) {
  test::make_sample(1, 1.0, &g_pkt);
  const std::size_t n = encode_packet(g_pkt, g_one);
  g_one[2] = static_cast<std::uint8_t>(g_one[2] & 0x3F);  // sequence flags 00
  recrc(g_one, n);
  expect_rejected(g_one, n, DecodeStatus::BadHeader);
}

TEST(Decoder, RejectsAnApidNotInTheIcd) {
  test::make_sample(1, 1.0, &g_pkt);
  const std::size_t n = encode_packet(g_pkt, g_one);
  g_one[0] = static_cast<std::uint8_t>(g_one[0] | 0x07);
  g_one[1] = 0xFF;
  recrc(g_one, n);
  expect_rejected(g_one, n, DecodeStatus::UnknownApid);
}

TEST(Decoder, RejectsAnApidThisLinkDoesNotCarry) {
  g_dec.configure(receiver_and_ground_mask());
  test::make_sample(5, 1.0, &g_pkt);  // telemetry on the receiver link
  expect_struct_rejected(g_pkt, DecodeStatus::UnknownApid);
}

TEST(Decoder, RejectsALengthOutsideTheApidsRange) {
  test::make_sample(1, 1.0, &g_pkt);  // NAVIGATION is exactly 67 bytes
  const std::size_t n = encode_packet(g_pkt, g_one);
  g_one[5] = static_cast<std::uint8_t>(g_one[5] + 1);
  g_one[n] = 0;
  recrc(g_one, n + 1);
  expect_rejected(g_one, n + 1, DecodeStatus::BadLength);
}

TEST(Decoder, RejectsALengthThatDisagreesWithTheChannelCount) {
  test::make_measurement(4, 1.0, &g_pkt);
  const std::size_t n = encode_packet(g_pkt, g_one);
  g_one[16] = 3;
  recrc(g_one, n);
  expect_rejected(g_one, n, DecodeStatus::BadLength);
}

TEST(Decoder, RejectsACrcMismatch) {
  test::make_sample(2, 1.0, &g_pkt);
  const std::size_t n = encode_packet(g_pkt, g_one);
  g_one[n - 1] = static_cast<std::uint8_t>(g_one[n - 1] ^ 0x01);
  expect_rejected(g_one, n, DecodeStatus::CrcMismatch);
}

TEST(Decoder, RejectsPrnZero) {
  test::make_measurement(3, 1.0, &g_pkt);
  g_pkt.body.measurement.channels[2].prn = 0;
  expect_struct_rejected(g_pkt, DecodeStatus::PrnOutOfRange);
}

TEST(Decoder, RejectsPrn33) {
  test::make_measurement(3, 1.0, &g_pkt);
  g_pkt.body.measurement.channels[0].prn = 33;
  expect_struct_rejected(g_pkt, DecodeStatus::PrnOutOfRange);
}

TEST(Decoder, RejectsAnEphemerisOfPrnZero) {
  test::make_sample(2, 1.0, &g_pkt);
  g_pkt.body.ephemeris.prn = 0;
  expect_struct_rejected(g_pkt, DecodeStatus::PrnOutOfRange);
}

TEST(Decoder, RejectsALosPrnOutOfRange) {
  test::make_sample(6, 1.0, &g_pkt);
  g_pkt.body.tm_los.channels[1].prn = 40;
  expect_struct_rejected(g_pkt, DecodeStatus::PrnOutOfRange);
}

TEST(Decoder, RejectsADuplicatePrn) {
  test::make_measurement(5, 1.0, &g_pkt);
  g_pkt.body.measurement.channels[4].prn = g_pkt.body.measurement.channels[1].prn;
  expect_struct_rejected(g_pkt, DecodeStatus::DuplicatePrn);
}

TEST(Decoder, RejectsADuplicatePrnInLos) {
  test::make_sample(6, 1.0, &g_pkt);
  g_pkt.body.tm_los.channels[2].prn = g_pkt.body.tm_los.channels[0].prn;
  expect_struct_rejected(g_pkt, DecodeStatus::DuplicatePrn);
}

TEST(Decoder, RejectsMoreThanTwelveChannels) {
  test::make_measurement(12, 1.0, &g_pkt);
  const std::size_t n = encode_packet(g_pkt, g_one);
  g_one[16] = 13;
  recrc(g_one, n);
  expect_rejected(g_one, n, DecodeStatus::TooManyChannels);
}

TEST(Decoder, RejectsMoreThanTwelveSatellitesInAttitude) {
  test::make_sample(5, 1.0, &g_pkt);
  g_pkt.body.tm_attitude.n_sv = 13;
  expect_struct_rejected(g_pkt, DecodeStatus::TooManyChannels);
}

TEST(Decoder, RejectsANanSingleDifference) {
  test::make_measurement(3, 1.0, &g_pkt);
  g_pkt.body.measurement.channels[1].sd_cycles[2] = kNaN;
  expect_struct_rejected(g_pkt, DecodeStatus::NotFinite);
}

TEST(Decoder, RejectsAnInfiniteCarrierToNoise) {
  test::make_measurement(3, 1.0, &g_pkt);
  g_pkt.body.measurement.channels[0].cn0_dbhz[3] = kInf;
  expect_struct_rejected(g_pkt, DecodeStatus::NotFinite);
}

TEST(Decoder, RejectsAnInfinitePosition) {
  test::make_sample(1, 1.0, &g_pkt);
  g_pkt.body.navigation.position_m[1] = -kInf;
  expect_struct_rejected(g_pkt, DecodeStatus::NotFinite);
}

TEST(Decoder, RejectsANanEccentricity) {
  test::make_sample(2, 1.0, &g_pkt);
  g_pkt.body.ephemeris.e = kNaN;
  expect_struct_rejected(g_pkt, DecodeStatus::NotFinite);
}

TEST(Decoder, RejectsANanReferenceQuaternion) {
  test::make_sample(3, 1.0, &g_pkt);
  g_pkt.body.attitude_reference.q[0] = kNaN;
  expect_struct_rejected(g_pkt, DecodeStatus::NotFinite);
}

TEST(Decoder, RejectsANanTelemetryLoss) {
  test::make_sample(7, 1.0, &g_pkt);
  g_pkt.body.tm_calibration.mu = kNaN;
  expect_struct_rejected(g_pkt, DecodeStatus::NotFinite);
}

TEST(Decoder, RejectsANanEventArgument) {
  test::make_sample(8, 1.0, &g_pkt);
  g_pkt.body.tm_event.args[0] = kNaN;
  expect_struct_rejected(g_pkt, DecodeStatus::NotFinite);
}

TEST(Decoder, RejectsAnAbsurdCarrierToNoise) {
  test::make_measurement(3, 1.0, &g_pkt);
  g_pkt.body.measurement.channels[2].cn0_dbhz[0] = 150.0;
  expect_struct_rejected(g_pkt, DecodeStatus::ValueOutOfRange);
}

TEST(Decoder, RejectsAnAbsurdSingleDifference) {
  test::make_measurement(3, 1.0, &g_pkt);
  g_pkt.body.measurement.channels[2].sd_cycles[0] = -2e6;
  expect_struct_rejected(g_pkt, DecodeStatus::ValueOutOfRange);
}

TEST(Decoder, RejectsUndefinedChannelFlags) {
  test::make_measurement(3, 1.0, &g_pkt);
  g_pkt.body.measurement.channels[0].flags = 0x04;
  expect_struct_rejected(g_pkt, DecodeStatus::ValueOutOfRange);
}

TEST(Decoder, RejectsAnUnknownMeasurementFormat) {
  test::make_measurement(3, 1.0, &g_pkt);
  const std::size_t n = encode_packet(g_pkt, g_one);
  g_one[17] = 3;  // user byte 1, version 1's reserved byte, is the format (0..2)
  recrc(g_one, n);
  expect_rejected(g_one, n, DecodeStatus::ValueOutOfRange);
}

TEST(Decoder, RejectsATimeOfWeekBeyondTheWeek) {
  test::make_sample(1, 1.0, &g_pkt);
  const std::size_t n = encode_packet(g_pkt, g_one);
  std::memset(g_one + 8, 0xFF, 8);
  recrc(g_one, n);
  expect_rejected(g_one, n, DecodeStatus::ValueOutOfRange);
}

TEST(Decoder, RejectsAnAbsurdPosition) {
  test::make_sample(1, 1.0, &g_pkt);
  g_pkt.body.navigation.position_m[2] = 1e9;
  expect_struct_rejected(g_pkt, DecodeStatus::ValueOutOfRange);
}

TEST(Decoder, RejectsAnUnboundOrbit) {
  test::make_sample(2, 1.0, &g_pkt);
  g_pkt.body.ephemeris.e = 1.0;
  expect_struct_rejected(g_pkt, DecodeStatus::ValueOutOfRange);
}

TEST(Decoder, RejectsAHugeHarmonicCorrection) {
  test::make_sample(2, 1.0, &g_pkt);
  g_pkt.body.ephemeris.crs = 1e5;
  expect_struct_rejected(g_pkt, DecodeStatus::ValueOutOfRange);
}

TEST(Decoder, RejectsANonUnitReferenceQuaternion) {
  test::make_sample(3, 1.0, &g_pkt);
  g_pkt.body.attitude_reference.q = {1.0, 0.01, 0.0, 0.0};  // norm 1 + 5e-5
  expect_struct_rejected(g_pkt, DecodeStatus::ValueOutOfRange);
}

TEST(Decoder, RejectsAHugeQuaternionWithoutOverflowing) {
  test::make_sample(3, 1.0, &g_pkt);
  g_pkt.body.attitude_reference.q = {1e300, 1e300, 0.0, 0.0};
  expect_struct_rejected(g_pkt, DecodeStatus::ValueOutOfRange);
}

TEST(Decoder, RejectsAnUnknownOpcode) {
  test::make_sample(4, 1.0, &g_pkt);
  g_pkt.body.telecommand.opcode = static_cast<Opcode>(9);
  expect_struct_rejected(g_pkt, DecodeStatus::ValueOutOfRange);
}

TEST(Decoder, RejectsHiddenUnitsOutsideOneToTheCapacity) {
  test::make_sample(4, 1.0, &g_pkt);
  g_pkt.body.telecommand.opcode = Opcode::SetHiddenUnits;
  g_pkt.body.telecommand.epoch = GpsTime{};
  g_pkt.body.telecommand.arg = 81;
  expect_struct_rejected(g_pkt, DecodeStatus::ValueOutOfRange);
  setup();
  g_pkt.body.telecommand.arg = 0;
  expect_struct_rejected(g_pkt, DecodeStatus::ValueOutOfRange);
  setup();
  g_pkt.body.telecommand.arg = 80;
  const std::size_t n = encode_packet(g_pkt, g_one);
  feed_bytes(g_one, n);
  UNSIGNED_LONGS_EQUAL(1, g_dec.accepted(Apid::Telecommand));
  UNSIGNED_LONGS_EQUAL(80, g_dec.packet().body.telecommand.arg);
}

TEST(Decoder, RejectsAnUnknownCalibrationMode) {
  test::make_sample(4, 1.0, &g_pkt);
  g_pkt.body.telecommand.opcode = Opcode::SetCalibrationMode;
  g_pkt.body.telecommand.epoch = GpsTime{};
  g_pkt.body.telecommand.arg = 2;
  expect_struct_rejected(g_pkt, DecodeStatus::ValueOutOfRange);
}

TEST(Decoder, RejectsAnUnusedCommandFieldThatIsNotZero) {
  test::make_sample(4, 1.0, &g_pkt);
  g_pkt.body.telecommand.opcode = Opcode::RestartCalibration;  // epoch left set
  expect_struct_rejected(g_pkt, DecodeStatus::ValueOutOfRange);
}

TEST(Decoder, RejectsAnUnknownCalibrationState) {
  test::make_sample(7, 1.0, &g_pkt);
  g_pkt.body.tm_calibration.state = 3;
  expect_struct_rejected(g_pkt, DecodeStatus::ValueOutOfRange);
}

TEST(Decoder, RejectsANegativeLoss) {
  test::make_sample(5, 1.0, &g_pkt);
  g_pkt.body.tm_attitude.raw_loss = -1.0;
  expect_struct_rejected(g_pkt, DecodeStatus::ValueOutOfRange);
}

TEST(Decoder, RejectsANonUnitRawLos) {
  test::make_sample(6, 1.0, &g_pkt);
  g_pkt.body.tm_los.channels[0].raw = {0.5, 0.5, 0.5};
  expect_struct_rejected(g_pkt, DecodeStatus::ValueOutOfRange);
}

TEST(Decoder, RejectsAnEventWithAnUnusedArgumentSet) {
  test::make_sample(8, 1.0, &g_pkt);
  g_pkt.body.tm_event.args[3] = -0.0;
  expect_struct_rejected(g_pkt, DecodeStatus::ValueOutOfRange);
}

TEST(Decoder, RejectsAnUnknownSeverity) {
  test::make_sample(8, 1.0, &g_pkt);
  g_pkt.body.tm_event.severity = 4;
  expect_struct_rejected(g_pkt, DecodeStatus::ValueOutOfRange);
}

// ---- time tags

TEST(Decoder, RejectsARepeatedMeasurementTime) {
  test::make_measurement(2, 100.0, &g_pkt);
  const std::size_t n = encode_packet(g_pkt, g_one);
  feed_bytes(g_one, n);
  UNSIGNED_LONGS_EQUAL(1, g_dec.accepted_total());
  g_got_len = 0;
  const std::size_t nf = follow_up(5000.0);
  feed_bytes(g_one, n);
  feed_bytes(g_follow, nf);
  UNSIGNED_LONGS_EQUAL(1, g_dec.rejections(DecodeStatus::TimeNotIncreasing));
  UNSIGNED_LONGS_EQUAL(1, g_dec.rejected_total());
  UNSIGNED_LONGS_EQUAL(2, g_dec.accepted_total());
}

TEST(Decoder, RejectsAMeasurementTimeGoingBackwards) {
  test::make_measurement(2, 100.0, &g_pkt);
  std::size_t n = encode_packet(g_pkt, g_one);
  feed_bytes(g_one, n);
  test::make_measurement(2, 99.999999999, &g_pkt);
  n = encode_packet(g_pkt, g_one);
  feed_bytes(g_one, n);
  UNSIGNED_LONGS_EQUAL(1, g_dec.rejections(DecodeStatus::TimeNotIncreasing));
  UNSIGNED_LONGS_EQUAL(1, g_dec.accepted_total());
}

TEST(Decoder, KeepsATimeHistoryPerApid) {
  test::make_measurement(2, 100.0, &g_pkt);
  std::size_t n = encode_packet(g_pkt, g_one);
  feed_bytes(g_one, n);
  test::make_sample(1, 50.0, &g_pkt);  // NAVIGATION earlier than the measurement: its own history
  n = encode_packet(g_pkt, g_one);
  feed_bytes(g_one, n);
  UNSIGNED_LONGS_EQUAL(2, g_dec.accepted_total());
  UNSIGNED_LONGS_EQUAL(0, g_dec.rejected_total());
}

TEST(Decoder, KeepsTheEphemerisTimeHistoryPerPrn) {
  test::make_sample(2, 100.0, &g_pkt);
  g_pkt.body.ephemeris.prn = 4;
  std::size_t n = encode_packet(g_pkt, g_one);
  feed_bytes(g_one, n);
  g_pkt.body.ephemeris.prn = 5;  // same time, other PRN: fine
  n = encode_packet(g_pkt, g_one);
  feed_bytes(g_one, n);
  UNSIGNED_LONGS_EQUAL(2, g_dec.accepted(Apid::Ephemeris));
  g_pkt.body.ephemeris.prn = 4;  // same time, same PRN: refused
  n = encode_packet(g_pkt, g_one);
  feed_bytes(g_one, n);
  UNSIGNED_LONGS_EQUAL(2, g_dec.accepted(Apid::Ephemeris));
  UNSIGNED_LONGS_EQUAL(1, g_dec.rejections(DecodeStatus::TimeNotIncreasing));
}

TEST(Decoder, AcceptsTelecommandsSharingAnInstantButNotGoingBack) {
  test::make_sample(4, 100.0, &g_pkt);
  std::size_t n = encode_packet(g_pkt, g_one);
  feed_bytes(g_one, n);
  feed_bytes(g_one, n);  // same instant: several commands at once are normal
  UNSIGNED_LONGS_EQUAL(2, g_dec.accepted(Apid::Telecommand));
  test::make_sample(4, 10.0, &g_pkt);
  n = encode_packet(g_pkt, g_one);
  feed_bytes(g_one, n);
  UNSIGNED_LONGS_EQUAL(2, g_dec.accepted(Apid::Telecommand));
  UNSIGNED_LONGS_EQUAL(1, g_dec.rejections(DecodeStatus::TimeNotIncreasing));
}

TEST(Decoder, ResetForgetsTheTimeHistoryButKeepsTheCounters) {
  test::make_measurement(2, 100.0, &g_pkt);
  const std::size_t n = encode_packet(g_pkt, g_one);
  feed_bytes(g_one, n);
  g_dec.reset();
  feed_bytes(g_one, n);
  UNSIGNED_LONGS_EQUAL(2, g_dec.accepted_total());
  UNSIGNED_LONGS_EQUAL(0, g_dec.rejected_total());
}

TEST(Decoder, NamesEveryStatus) {
  STRCMP_EQUAL("crc-mismatch", decode_status_name(DecodeStatus::CrcMismatch));
  STRCMP_EQUAL("time-not-increasing", decode_status_name(DecodeStatus::TimeNotIncreasing));
  UNSIGNED_LONGS_EQUAL(kRejectReasons - 1, reject_index(DecodeStatus::TimeNotIncreasing));
}

TEST(Decoder, UplinkCountersAreItsOwnByApidAndReason) {
  test::make_measurement(3, 1.0, &g_pkt);
  g_pkt.sequence_count = 5;
  std::size_t n = encode_packet(g_pkt, g_one);
  feed_bytes(g_one, n);
  g_pkt.sequence_count = 6;
  n = encode_packet(g_pkt, g_one);
  feed_bytes(g_one, n);  // repeated time
  g_pkt.body.measurement.channels[0].prn = 0;
  g_pkt.body.measurement.time = test::time_at(2.0);
  g_pkt.sequence_count = 9;  // 7 and 8 missing
  n = encode_packet(g_pkt, g_one);
  feed_bytes(g_one, n);  // PRN out of range
  g_pkt.body.measurement.channels[0].prn = 3;
  g_pkt.body.measurement.channels[0].sd_cycles[0] = kNaN;
  g_pkt.sequence_count = 10;
  n = encode_packet(g_pkt, g_one);
  feed_bytes(g_one, n);  // not finite
  const UplinkCounters c = uplink_counters(g_dec);
  UNSIGNED_LONGS_EQUAL(1, c.accepted[0]);  // MEASUREMENT first
  for (std::size_t i = 1; i < kUplinkApids; ++i) {
    UNSIGNED_LONGS_EQUAL(0, c.accepted[i]);
  }
  UNSIGNED_LONGS_EQUAL(1, c.rejected[reject_index(DecodeStatus::TimeNotIncreasing)]);
  UNSIGNED_LONGS_EQUAL(1, c.rejected[reject_index(DecodeStatus::PrnOutOfRange)]);
  UNSIGNED_LONGS_EQUAL(1, c.rejected[reject_index(DecodeStatus::NotFinite)]);
  UNSIGNED_LONGS_EQUAL(0, c.rejected[reject_index(DecodeStatus::CrcMismatch)]);
  UNSIGNED_LONGS_EQUAL(1, c.sequence[0].gaps);
  UNSIGNED_LONGS_EQUAL(2, c.sequence[0].missing);
  UNSIGNED_LONGS_EQUAL(0, c.sequence[0].repeats);
  UNSIGNED_LONGS_EQUAL(0, c.bytes_discarded);
}
