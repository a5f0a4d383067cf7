#include "tests/support/assert_capture.hpp"

namespace gpsatt::test {

namespace {
unsigned long g_count = 0;
const char* g_last = "";
void record(const char* /*file*/, int /*line*/, const char* expression) {
  ++g_count;
  g_last = expression;
}
}  // namespace

AssertCapture::AssertCapture() {
  g_count = 0;
  g_last = "";
  core::set_assert_handler(&record);
}

AssertCapture::~AssertCapture() {
  core::set_assert_handler(nullptr);
}

unsigned long AssertCapture::failures() const {
  return g_count;
}

const char* AssertCapture::last_expression() const {
  return g_last;
}

}  // namespace gpsatt::test
