// The CppUTest runner of every test executable.
//
// The memory-leak detector stays on (CppUTest's default). The IEEE-754
// plugin fails any test that raises a floating-point exception (invalid,
// divide by zero, overflow); targets without <fenv.h> support build with
// CPPUTEST_NO_FENV and run without it.
#include "CppUTest/CommandLineTestRunner.h"
#include "CppUTest/TestRegistry.h"
#if !defined(CPPUTEST_NO_FENV)
#include "CppUTestExt/IEEE754ExceptionsPlugin.h"
#endif

int main(int argc, char** argv) {
#if !defined(CPPUTEST_NO_FENV)
  IEEE754ExceptionsPlugin ieee754("IEEE754");
  TestRegistry::getCurrentRegistry()->installPlugin(&ieee754);
#endif
  return CommandLineTestRunner::RunAllTests(argc, argv);
}
