// A test-side assertion handler: records the failure and fails the test.
// Include after the project headers, before CppUTest's (see docs/testing.md).
#pragma once

#include "fsw/core/assert.hpp"

namespace gpsatt::test {

// Installs a handler that counts failures instead of aborting; the previous
// behaviour is restored by the destructor.
class AssertCapture {
 public:
  AssertCapture();
  ~AssertCapture();
  AssertCapture(const AssertCapture&) = delete;
  AssertCapture& operator=(const AssertCapture&) = delete;
  unsigned long failures() const;
  const char* last_expression() const;
};

}  // namespace gpsatt::test
