#include "hal/crc16.hpp"

#include <array>

namespace gpsatt::hal {
namespace {

constexpr std::array<std::uint16_t, 256> make_table() {
  std::array<std::uint16_t, 256> t{};
  for (std::uint32_t i = 0; i < 256U; ++i) {
    std::uint32_t c = i << 8U;
    for (int b = 0; b < 8; ++b) {
      c = ((c & 0x8000U) != 0U) ? ((c << 1U) ^ 0x1021U) : (c << 1U);
    }
    t[i] = static_cast<std::uint16_t>(c & 0xFFFFU);
  }
  return t;
}

constexpr std::array<std::uint16_t, 256> kTable = make_table();

}  // namespace

std::uint16_t crc16_update(std::uint16_t crc, const std::uint8_t* data, std::size_t n) {
  std::uint32_t c = crc;
  for (std::size_t i = 0; i < n; ++i) {  // bounded by n
    const std::uint32_t idx = ((c >> 8U) ^ data[i]) & 0xFFU;
    c = ((c << 8U) ^ kTable[idx]) & 0xFFFFU;
  }
  return static_cast<std::uint16_t>(c);
}

}  // namespace gpsatt::hal
