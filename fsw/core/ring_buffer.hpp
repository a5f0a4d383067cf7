// A first-in first-out ring with a compile-time capacity and no heap.
//
// push() refuses when full (Status::Full); push_overwrite() drops the oldest
// element instead, for windows that keep the latest N entries. Element 0 of
// at() is the oldest.
#pragma once

#include "fsw/core/assert.hpp"
#include "fsw/core/status.hpp"

#include <array>
#include <cstddef>

namespace gpsatt {

template <typename T, std::size_t N>
class RingBuffer {
 public:
  static_assert(N > 0, "a RingBuffer needs a capacity");

  static constexpr std::size_t capacity() { return N; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == N; }

  Status push(const T& value) {
    if (size_ == N) {
      return Status::Full;
    }
    items_[index(size_)] = value;
    ++size_;
    return Status::Ok;
  }

  // Appends; when full, the oldest element is dropped. Returns true if one was.
  bool push_overwrite(const T& value) {
    if (size_ == N) {
      items_[head_] = value;
      head_ = (head_ + 1) % N;
      return true;
    }
    items_[index(size_)] = value;
    ++size_;
    return false;
  }

  // Takes the oldest element out into *out.
  Status pop(T* out) {
    if (size_ == 0) {
      return Status::Empty;
    }
    if (out != nullptr) {
      *out = items_[head_];
    }
    head_ = (head_ + 1) % N;
    --size_;
    return Status::Ok;
  }

  void clear() {
    head_ = 0;
    size_ = 0;
  }

  // i-th element from the oldest (0) to the newest (size() - 1).
  T& at(std::size_t i) {
    GPSATT_ASSERT(i < size_);
    return items_[index(i)];
  }
  const T& at(std::size_t i) const {
    GPSATT_ASSERT(i < size_);
    return items_[index(i)];
  }

  T& newest() { return at(size_ - 1); }
  const T& newest() const { return at(size_ - 1); }

 private:
  std::size_t index(std::size_t i) const { return (head_ + i) % N; }

  std::array<T, N> items_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace gpsatt
