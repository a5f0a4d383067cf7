// Big-endian field writers and readers of the codec (internal to hal/).
// Bounds are the caller's: the codec checks the total size once per packet.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace gpsatt::hal::detail {

struct Writer {
  std::uint8_t* p;
  std::size_t pos;

  void u8(std::uint8_t v) { p[pos++] = v; }
  void u16(std::uint16_t v) {
    p[pos++] = static_cast<std::uint8_t>(v >> 8U);
    p[pos++] = static_cast<std::uint8_t>(v & 0xFFU);
  }
  void u32(std::uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) {  // 4 bytes
      p[pos++] = static_cast<std::uint8_t>((v >> static_cast<unsigned>(s)) & 0xFFU);
    }
  }
  void u64(std::uint64_t v) {
    for (int s = 56; s >= 0; s -= 8) {  // 8 bytes
      p[pos++] = static_cast<std::uint8_t>((v >> static_cast<unsigned>(s)) & 0xFFU);
    }
  }
  void f64(double v) {
    std::uint64_t bits = 0;
    static_assert(sizeof(bits) == sizeof(v), "binary64");
    std::memcpy(&bits, &v, sizeof(bits));
    u64(bits);
  }
};

struct Reader {
  const std::uint8_t* p;
  std::size_t pos;

  std::uint8_t u8() { return p[pos++]; }
  std::uint16_t u16() {
    const auto hi = static_cast<std::uint16_t>(p[pos] << 8U);
    const auto v = static_cast<std::uint16_t>(hi | p[pos + 1]);
    pos += 2;
    return v;
  }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      v = (v << 8U) | p[pos++];
    }
    return v;
  }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) {
      v = (v << 8U) | p[pos++];
    }
    return v;
  }
  double f64() {
    const std::uint64_t bits = u64();
    double v = 0.0;
    std::memcpy(&v, &bits, sizeof(v));
    return v;
  }
};

}  // namespace gpsatt::hal::detail
