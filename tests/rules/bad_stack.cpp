// Deliberately breaks the stack rules (a frame over budget, a variable-size
// frame), so that a test proves the stack check fails on it. Never linked.
#include <cstddef>

extern void consume(volatile char* p, std::size_t n);

void bad_large_frame() {
  volatile char big[8192];
  consume(big, sizeof big);
}

void bad_dynamic_frame(std::size_t n) {
  volatile char* p = static_cast<volatile char*>(__builtin_alloca(n));
  consume(p, n);
}
