// The one assertion hook of the flight code.
//
// GPSATT_ASSERT checks a programming invariant (never an input from outside:
// bad input is counted and dropped). A failed check calls the installed
// handler; the default handler stops the program. A target routes it to its
// fault handler with set_assert_handler(); tests install a recording one.
// The check is compiled in every build type: flight code runs with it on.
#pragma once

namespace gpsatt::core {

using AssertHandler = void (*)(const char* file, int line, const char* expression);

// Installs the handler called on a failed assertion; nullptr restores the default.
void set_assert_handler(AssertHandler handler);

// Number of failed assertions since start (a handler may return).
unsigned long assert_failure_count();

[[noreturn]] void default_assert_handler(const char* file, int line, const char* expression);

void assert_failed(const char* file, int line, const char* expression);

}  // namespace gpsatt::core

#define GPSATT_ASSERT(cond) \
  ((cond) ? static_cast<void>(0) : ::gpsatt::core::assert_failed(__FILE__, __LINE__, #cond))
