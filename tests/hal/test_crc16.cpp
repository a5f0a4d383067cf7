#include <cstdint>
#include <cstring>

#include "hal/crc16.hpp"

#include "CppUTest/TestHarness.h"

using gpsatt::hal::crc16;
using gpsatt::hal::crc16_update;

TEST_GROUP(Crc16){};

TEST(Crc16, MatchesTheCcittFalseCheckValue) {
  const char* s = "123456789";
  UNSIGNED_LONGS_EQUAL(0x29B1, crc16(reinterpret_cast<const std::uint8_t*>(s), std::strlen(s)));
}

TEST(Crc16, OfNothingIsTheInitialValue) {
  UNSIGNED_LONGS_EQUAL(0xFFFF, crc16(nullptr, 0));
}

TEST(Crc16, InPiecesEqualsInOneGo) {
  std::uint8_t b[64];
  for (int i = 0; i < 64; ++i) {
    b[i] = static_cast<std::uint8_t>(i * 37 + 11);
  }
  const std::uint16_t whole = crc16(b, 64);
  std::uint16_t c = gpsatt::hal::kCrcInit;
  c = crc16_update(c, b, 10);
  c = crc16_update(c, b + 10, 1);
  c = crc16_update(c, b + 11, 53);
  UNSIGNED_LONGS_EQUAL(whole, c);
}

TEST(Crc16, MatchesABitwiseReferenceOnEveryByteValue) {
  for (unsigned v = 0; v < 256; ++v) {
    // Bitwise MSB-first reference, poly 0x1021, init 0xFFFF.
    unsigned ref = 0xFFFF ^ (v << 8);
    for (int k = 0; k < 8; ++k) {
      ref = (ref & 0x8000) ? ((ref << 1) ^ 0x1021) : (ref << 1);
      ref &= 0xFFFF;
    }
    const auto byte = static_cast<std::uint8_t>(v);
    UNSIGNED_LONGS_EQUAL(ref, crc16(&byte, 1));
  }
}
