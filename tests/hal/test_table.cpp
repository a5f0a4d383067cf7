// The calibration table image (hal/table_image.hpp) and its segments
// (hal/table_transfer.hpp): round trips, every refusal reason, one flipped
// bit, out-of-order and conflicting segments. Flight tests.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "hal/bytes.hpp"
#include "hal/crc32.hpp"
#include "hal/table_image.hpp"
#include "hal/table_transfer.hpp"

#include "CppUTest/TestHarness.h"

using namespace gpsatt::hal;

namespace {

TableImage g_t;
TableImage g_back;
std::uint8_t g_buf[kMaxTableImageBytes + 8];

void make(std::uint8_t hidden) {
  g_t = TableImage{};
  g_t.hidden = hidden;
  g_t.source = TableSource::UnknownAttitude;
  g_t.samples = 2000;
  g_t.loss = 1.5e-5;
  g_t.validation_loss = 2.5e-5;
  g_t.lm_iterations = 224;
  g_t.outer_iterations = 8;
  for (std::size_t i = 0; i < g_t.parameter_count(); ++i) {
    g_t.params[i] = std::sin(0.37 * static_cast<double>(i) + hidden) * 3.0;
  }
}

// Re-seals the CRC after a deliberate change of the fields.
void reseal(std::size_t n) {
  const std::uint32_t c = crc32(g_buf, n - 4);
  detail::Writer w{g_buf, n - 4};
  w.u32(c);
}

}  // namespace

TEST_GROUP(TableImage){};

TEST(TableImage, RoundTripsAtEveryHiddenCount) {
  for (unsigned h = 1; h <= kMaxHiddenUnits; ++h) {
    make(static_cast<std::uint8_t>(h));
    const std::size_t n = encode_table(g_t, g_buf, sizeof g_buf);
    UNSIGNED_LONGS_EQUAL(44 + 8 * (5 * h + 2), n);
    CHECK(parse_table(g_buf, n, &g_back) == TableStatus::Ok);
    LONGS_EQUAL(h, g_back.hidden);
    CHECK(g_back.source == TableSource::UnknownAttitude);
    UNSIGNED_LONGS_EQUAL(2000, g_back.samples);
    DOUBLES_EQUAL(2.5e-5, g_back.validation_loss, 0.0);
    UNSIGNED_LONGS_EQUAL(224, g_back.lm_iterations);
    MEMCMP_EQUAL(g_t.params.data(), g_back.params.data(), 8 * g_t.parameter_count());
  }
  UNSIGNED_LONGS_EQUAL(3260, kMaxTableImageBytes);
}

TEST(TableImage, EveryFlippedBitIsRefused) {
  make(6);
  const std::size_t n = encode_table(g_t, g_buf, sizeof g_buf);
  for (std::size_t bit = 0; bit < 8 * n; ++bit) {
    g_buf[bit / 8] = static_cast<std::uint8_t>(g_buf[bit / 8] ^ (1U << (bit % 8)));
    CHECK_TEXT(parse_table(g_buf, n, &g_back) != TableStatus::Ok, "a flipped bit was accepted");
    g_buf[bit / 8] = static_cast<std::uint8_t>(g_buf[bit / 8] ^ (1U << (bit % 8)));
  }
  CHECK(parse_table(g_buf, n, &g_back) == TableStatus::Ok);
}

TEST(TableImage, EachBadFieldHasItsReasonEvenWithASoundCrc) {
  make(40);
  const std::size_t n = encode_table(g_t, g_buf, sizeof g_buf);
  g_back.hidden = 99;
  CHECK(parse_table(g_buf, 43, &g_back) == TableStatus::BadLength);
  CHECK(parse_table(g_buf, kMaxTableImageBytes + 1, &g_back) == TableStatus::BadLength);
  CHECK(parse_table(g_buf, n - 8, &g_back) == TableStatus::BadCrc);  // a cut image
  struct Case {
    std::size_t at;
    std::uint8_t value;
    TableStatus want;
  };
  const Case cases[] = {
      {0, 0x00, TableStatus::BadMagic},  {5, 2, TableStatus::BadVersion},
      {6, 0, TableStatus::BadHiddenCount},    {6, 81, TableStatus::BadHiddenCount},
      {6, 41, TableStatus::BadParameterCount},    {9, 0, TableStatus::BadParameterCount},
      {7, 3, TableStatus::BadField},     {11, 1, TableStatus::BadField},
      {39, 1, TableStatus::BadField},    {16, 0xBF, TableStatus::BadField},  // loss < 0
      {24, 0x7F, TableStatus::BadField},  // validation loss: exponent all ones
  };
  for (const Case& c : cases) {
    encode_table(g_t, g_buf, sizeof g_buf);
    g_buf[c.at] = c.value;
    if (c.at == 24) {
      g_buf[25] = 0xF8;  // 0x7FF8...: a NaN
    }
    reseal(n);
    CHECK_EQUAL(static_cast<int>(c.want), static_cast<int>(parse_table(g_buf, n, &g_back)));
  }
  // A parameter NaN, infinite, or absurd.
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(), 2.0e6};
  for (double v : bad) {
    g_t.params[17] = v;
    encode_table(g_t, g_buf, sizeof g_buf);
    CHECK(parse_table(g_buf, n, &g_back) == TableStatus::NotFinite);
  }
  UNSIGNED_LONGS_EQUAL(99, g_back.hidden);  // no refusal writes the output
}

TEST(TableImage, TheEncoderRefusesWhatItCannotFrame) {
  make(10);
  UNSIGNED_LONGS_EQUAL(0, encode_table(g_t, g_buf, 100));
  g_t.hidden = 0;
  UNSIGNED_LONGS_EQUAL(0, encode_table(g_t, g_buf, sizeof g_buf));
  g_t.hidden = 81;
  UNSIGNED_LONGS_EQUAL(0, encode_table(g_t, g_buf, sizeof g_buf));
}

TEST_GROUP(TableTransfer){};

TEST(TableTransfer, SegmentsReassembleInAnyOrderWithRepeats) {
  make(80);
  const std::size_t n = encode_table(g_t, g_buf, sizeof g_buf);
  UNSIGNED_LONGS_EQUAL(7, table_segment_count(n));
  static TableAssembler a;
  a.reset();
  const std::size_t order[] = {6, 2, 2, 0, 5, 1, 4, 3};
  static TableSegment s;
  for (std::size_t k = 0; k < 8; ++k) {
    CHECK(table_segment(g_buf, n, 77, order[k], GpsTime{1134, 0}, &s));
    CHECK(table_segment_valid(s));
    const AssemblyStatus st = a.add(s);
    CHECK(st == (k == 7 ? AssemblyStatus::Complete : AssemblyStatus::InProgress));
  }
  UNSIGNED_LONGS_EQUAL(n, a.length());
  MEMCMP_EQUAL(g_buf, a.image(), n);
  CHECK(parse_table(a.image(), a.length(), &g_back) == TableStatus::Ok);
  CHECK_FALSE(table_segment(g_buf, n, 77, 7, GpsTime{}, &s));
}

TEST(TableTransfer, MalformedAndConflictingSegmentsAreRefused) {
  make(6);
  const std::size_t n = encode_table(g_t, g_buf, sizeof g_buf);  // 300 bytes: one segment
  static TableSegment s;
  static TableAssembler a;
  a.reset();
  CHECK(table_segment(g_buf, n, 1, 0, GpsTime{}, &s));
  s.length = static_cast<std::uint16_t>(s.length - 1);
  CHECK(a.add(s) == AssemblyStatus::Malformed);
  s.length = static_cast<std::uint16_t>(s.length + 1);
  s.count = 2;
  CHECK(a.add(s) == AssemblyStatus::Malformed);  // 300 bytes are one segment
  s.count = 1;
  s.index = 1;
  CHECK(a.add(s) == AssemblyStatus::Malformed);
  s.index = 0;
  s.image_length = kMaxTableImageBytes + 1;
  CHECK(a.add(s) == AssemblyStatus::Malformed);
  // Two segments of one transaction disagreeing, and a new transaction
  // abandoning an unfinished one.
  make(80);
  const std::size_t m = encode_table(g_t, g_buf, sizeof g_buf);
  CHECK(table_segment(g_buf, m, 5, 0, GpsTime{}, &s));
  CHECK(a.add(s) == AssemblyStatus::InProgress);
  s.data[3] ^= 1;
  CHECK(a.add(s) == AssemblyStatus::Conflict);
  UNSIGNED_LONGS_EQUAL(1, a.abandoned());
  CHECK(table_segment(g_buf, m, 5, 1, GpsTime{}, &s));
  CHECK(a.add(s) == AssemblyStatus::InProgress);
  CHECK(table_segment(g_buf, m, 6, 0, GpsTime{}, &s));
  CHECK(a.add(s) == AssemblyStatus::InProgress);
  UNSIGNED_LONGS_EQUAL(2, a.abandoned());
  UNSIGNED_LONGS_EQUAL(6, a.transaction());
}

// parse_table with no output image is the check alone: the same verdict,
// nothing written.
TEST(TableImage, ACheckWithoutAnOutputImageGivesTheSameVerdict) {
  make(10);
  const std::size_t n = encode_table(g_t, g_buf, sizeof g_buf);
  CHECK(parse_table(g_buf, n, nullptr) == TableStatus::Ok);
  g_buf[50] = static_cast<std::uint8_t>(g_buf[50] ^ 0x01U);  // a parameter's byte: the CRC no longer holds
  CHECK(parse_table(g_buf, n, nullptr) == TableStatus::BadCrc);
}
