// A file link over ARM semihosting, for the processor-in-the-loop run on
// the emulated Cortex-M7 (QEMU -semihosting): the flight image reads the
// receiver stream from a host file and writes telemetry to another.
//
// The link logic (open, partial reads, end of file) is written against
// SemihostOps so that host tests can drive it with a fake; the real
// operations (the BKPT 0xAB trap) are in semihost_arm.cpp, compiled only for
// the bare-metal target (semihost_arm_ops()).
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/link.hpp"

namespace gpsatt::hal {

// The semihosting calls used, with the ARM semihosting return conventions:
// open -> handle or -1; read/write -> number of bytes NOT transferred;
// close -> 0 or -1.
class SemihostOps {
 public:
  virtual std::int32_t open(const char* path, std::size_t path_len, std::int32_t mode) = 0;
  virtual std::int32_t read(std::int32_t handle, std::uint8_t* buf, std::size_t n) = 0;
  virtual std::int32_t write(std::int32_t handle, const std::uint8_t* buf, std::size_t n) = 0;
  virtual std::int32_t close(std::int32_t handle) = 0;

 protected:
  SemihostOps() = default;
  ~SemihostOps() = default;
  SemihostOps(const SemihostOps&) = default;
  SemihostOps& operator=(const SemihostOps&) = default;
};

// SYS_OPEN modes (ARM semihosting specification): "rb" and "wb".
constexpr std::int32_t kSemihostModeReadBinary = 1;
constexpr std::int32_t kSemihostModeWriteBinary = 5;

class SemihostFileLink final : public Link {
 public:
  enum class Access : std::uint8_t { Read, Write };
  // path: NUL-terminated, at most kMaxPath characters.
  static constexpr std::size_t kMaxPath = 200;
  HalStatus open(SemihostOps* ops, const char* path, Access access);
  HalStatus close();
  bool is_open() const { return handle_ >= 0; }

  IoResult read(std::uint8_t* buf, std::size_t cap) override;
  IoResult write(const std::uint8_t* buf, std::size_t n) override;

 private:
  SemihostOps* ops_ = nullptr;
  std::int32_t handle_ = -1;
  Access access_ = Access::Read;
  bool eof_ = false;
};

#if defined(GPSATT_HAL_SEMIHOSTING)
// The target's semihosting operations (BKPT 0xAB).
SemihostOps& semihost_arm_ops();
#endif

}  // namespace gpsatt::hal
