// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final xor
// (check value of "123456789" is 0x29B1). The packet error control field of
// every packet in the ICD.
#pragma once

#include <cstddef>
#include <cstdint>

namespace gpsatt::hal {

constexpr std::uint16_t kCrcInit = 0xFFFF;

// Continues a CRC over n more bytes (start with kCrcInit). Table driven.
std::uint16_t crc16_update(std::uint16_t crc, const std::uint8_t* data, std::size_t n);

inline std::uint16_t crc16(const std::uint8_t* data, std::size_t n) {
  return crc16_update(kCrcInit, data, n);
}

}  // namespace gpsatt::hal
