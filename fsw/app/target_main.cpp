// Entry point of the cortex-m7 flight image (gpsatt_flight_image).
//
// The start-up code (cmake/cortex-m7/startup.c) has copied .data, zeroed
// .bss, enabled the FPU and run the static constructors; main() owns the
// flight software from here. For now it installs the target's assertion
// handler and returns: the image exists to be measured (footprint check) and
// to prove the flight code links for the target without heap or exceptions.
#include "fsw/core/assert.hpp"

namespace {

// A failed invariant on the target stops the program (abort: semihosting
// reports a run-time error under QEMU).
[[noreturn]] void target_assert_handler(const char* file, int line, const char* expression) {
  gpsatt::core::default_assert_handler(file, line, expression);
}

}  // namespace

int main() {
  gpsatt::core::set_assert_handler(&target_assert_handler);
  return gpsatt::core::assert_failure_count() == 0UL ? 0 : 1;
}
