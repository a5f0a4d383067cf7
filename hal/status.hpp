// Status codes of the HAL. hal/ sits below fsw/ and cannot use fsw/core's
// Status; the flight code maps these where it needs to.
#pragma once

#include "hal/enum_names.hpp"

#include <cstdint>

namespace gpsatt::hal {

// Result of an encoder, link or clock call.
enum class [[nodiscard]] HalStatus : std::uint8_t{
    Ok = 0,
    BufferTooSmall,   // the output buffer cannot hold the packet
    InvalidArgument,  // a count beyond its capacity, an unknown APID or opcode
    WouldBlock,       // nothing available now (a link read), try later
    EndOfStream,      // the other end closed / the file ended
    IoError,          // the underlying device failed
    Overflow,         // a ring buffer was full: bytes were dropped (counted)
    NotReady,         // no time yet (clock), link not open
};
inline constexpr const char* kHalStatusNames[] = {
    "ok",       "buffer-too-small", "invalid-argument", "would-block", "end-of-stream",
    "io-error", "overflow",         "not-ready"};
static_assert(hal::names_cover<HalStatus::NotReady>(kHalStatusNames),
              "kHalStatusNames: one name a value, in value order");

constexpr const char* hal_status_name(HalStatus s) {
  return hal::enum_name(kHalStatusNames, s);
}

}  // namespace gpsatt::hal
