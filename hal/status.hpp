// Status codes of the HAL. hal/ sits below fsw/ and cannot use fsw/core's
// Status; the flight code maps these where it needs to.
#pragma once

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

constexpr const char* hal_status_name(HalStatus s) {
  switch (s) {
    case HalStatus::Ok:
      return "ok";
    case HalStatus::BufferTooSmall:
      return "buffer-too-small";
    case HalStatus::InvalidArgument:
      return "invalid-argument";
    case HalStatus::WouldBlock:
      return "would-block";
    case HalStatus::EndOfStream:
      return "end-of-stream";
    case HalStatus::IoError:
      return "io-error";
    case HalStatus::Overflow:
      return "overflow";
    case HalStatus::NotReady:
      return "not-ready";
  }
  return "unknown";
}

}  // namespace gpsatt::hal
