// Deliberately breaks every flight rule the symbol audit guards, so that a
// test proves the audit fails on it (tests/rules/CMakeLists.txt). Never
// linked into anything.
#include <cstdlib>
#include <stdexcept>
#include <typeinfo>

struct Base {
  virtual ~Base() = default;
};
struct Derived : Base {};

int* bad_heap() {
  return new int(42);
}
void* bad_malloc() {
  return std::malloc(16);
}
void bad_throw() {
  throw std::runtime_error("no exceptions in flight code");
}
const std::type_info& bad_rtti(const Base& b) {
  return typeid(b);
}
int bad_static_guard() {
  static int counter = std::rand();
  return counter;
}
