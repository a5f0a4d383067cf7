#include "fsw/core/assert.hpp"

namespace gpsatt::core {

namespace {
AssertHandler g_handler = nullptr;
unsigned long g_failures = 0;
}  // namespace

void set_assert_handler(AssertHandler handler) {
  g_handler = handler;
}

unsigned long assert_failure_count() {
  return g_failures;
}

void default_assert_handler(const char* /*file*/, int /*line*/, const char* /*expression*/) {
  // No I/O here: flight code owns no console. A target's fault handler (or a
  // debugger on this trap) reads the location from its arguments. A trap
  // instruction, not std::abort(): newlib's abort() drags its heap (malloc,
  // sbrk) into the flight image.
  __builtin_trap();
}

void assert_failed(const char* file, int line, const char* expression) {
  ++g_failures;
  if (g_handler != nullptr) {
    g_handler(file, line, expression);
  } else {
    default_assert_handler(file, line, expression);
  }
}

}  // namespace gpsatt::core
