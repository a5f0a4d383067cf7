/* CppUTest's heap, 16-byte aligned, in the Cortex-M7 test images.
 *
 * CppUTest's `new` (its leak detector) allocates through the function
 * pointers PlatformSpecificMalloc/Realloc/Free, malloc by default.
 * newlib-nano's malloc aligns to 8 bytes, but Eigen's fixed-size types
 * (Vector2d, Matrix4d, ...) require 16 (EIGEN_MAX_STATIC_ALIGN_BYTES), so a
 * test group holding one, created by CppUTest with `new`, failed Eigen's
 * unaligned-array assertion depending on where the heap happened to be.
 * (glibc's malloc aligns to 16: the host never sees it.) This file points
 * CppUTest at 16-byte aligned allocation before any test runs. Test images
 * only: flight code has no heap. */
#include <malloc.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>

#include "CppUTest/PlatformSpecificFunctions_c.h"

enum { GPSATT_TEST_HEAP_ALIGN = 16 };

static void* gpsatt_aligned_malloc(size_t size) {
  return memalign(GPSATT_TEST_HEAP_ALIGN, size != 0 ? size : 1);
}

static void* gpsatt_aligned_realloc(void* memory, size_t size) {
  if (memory == NULL) {
    return gpsatt_aligned_malloc(size);
  }
  void* moved = gpsatt_aligned_malloc(size);
  if (moved != NULL) {
    size_t old_size = malloc_usable_size(memory);
    memcpy(moved, memory, old_size < size ? old_size : size);
    free(memory);
  }
  return moved;
}

__attribute__((constructor(101))) static void gpsatt_install_aligned_test_heap(void) {
  PlatformSpecificMalloc = gpsatt_aligned_malloc;
  PlatformSpecificRealloc = gpsatt_aligned_realloc;
}
