// The ARM semihosting calls (BKPT 0xAB, Thumb), for the bare-metal
// Cortex-M7 build only (QEMU -semihosting-config enable=on).
#include <cstdint>

#include "hal/semihost_link.hpp"

namespace gpsatt::hal {
namespace {

constexpr std::uint32_t kSysOpen = 0x01;
constexpr std::uint32_t kSysClose = 0x02;
constexpr std::uint32_t kSysWrite = 0x05;
constexpr std::uint32_t kSysRead = 0x06;

std::int32_t trap(std::uint32_t op, const void* args) {
  register std::uint32_t r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = args;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return static_cast<std::int32_t>(r0);
}

class ArmOps final : public SemihostOps {
 public:
  std::int32_t open(const char* path, std::size_t path_len, std::int32_t mode) override {
    const std::uintptr_t a[3] = {reinterpret_cast<std::uintptr_t>(path),
                                 static_cast<std::uintptr_t>(mode),
                                 static_cast<std::uintptr_t>(path_len)};
    return trap(kSysOpen, a);
  }
  std::int32_t read(std::int32_t handle, std::uint8_t* buf, std::size_t n) override {
    const std::uintptr_t a[3] = {static_cast<std::uintptr_t>(handle),
                                 reinterpret_cast<std::uintptr_t>(buf),
                                 static_cast<std::uintptr_t>(n)};
    return trap(kSysRead, a);
  }
  std::int32_t write(std::int32_t handle, const std::uint8_t* buf, std::size_t n) override {
    const std::uintptr_t a[3] = {static_cast<std::uintptr_t>(handle),
                                 reinterpret_cast<std::uintptr_t>(buf),
                                 static_cast<std::uintptr_t>(n)};
    return trap(kSysWrite, a);
  }
  std::int32_t close(std::int32_t handle) override {
    const std::uintptr_t a[1] = {static_cast<std::uintptr_t>(handle)};
    return trap(kSysClose, a);
  }
};

ArmOps g_ops;  // constant-initialised: no constructor runs at start-up

}  // namespace

SemihostOps& semihost_arm_ops() {
  return g_ops;
}

}  // namespace gpsatt::hal
