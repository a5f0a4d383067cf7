// The link interface: a byte pipe to the receiver, the ground, or a file.
//
// read() returns what is available now, up to cap bytes (host drivers wait
// at most their read timeout for the first byte); write() takes all n bytes
// or fails. Implementations: hal/ring_link.hpp (UART ring buffers, flight),
// hal/semihost_link.hpp (file over semihosting, Cortex-M7 PIL run),
// hal/host/host_link.hpp (file, fd, pty, unix, tcp; host only).
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/status.hpp"

namespace gpsatt::hal {

struct [[nodiscard]] IoResult {
  HalStatus status;  // Ok (bytes may be 0: nothing yet), EndOfStream, IoError, Overflow
  std::size_t bytes;
  constexpr bool ok() const { return status == HalStatus::Ok; }
};

class Link {
 public:
  virtual IoResult read(std::uint8_t* buf, std::size_t cap) = 0;
  virtual IoResult write(const std::uint8_t* buf, std::size_t n) = 0;

 protected:
  Link() = default;
  ~Link() = default;  // not deleted through a Link*: flight links are static
  Link(const Link&) = default;
  Link& operator=(const Link&) = default;
};

}  // namespace gpsatt::hal
