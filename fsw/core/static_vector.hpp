// A vector with a compile-time capacity and no heap.
#pragma once

#include "fsw/core/assert.hpp"
#include "fsw/core/status.hpp"

#include <array>
#include <cstddef>

namespace gpsatt {

template <typename T, std::size_t N>
class StaticVector {
 public:
  static_assert(N > 0, "a StaticVector needs a capacity");
  using value_type = T;

  static constexpr std::size_t capacity() { return N; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == N; }

  // Appends a copy; Status::Full (and no change) when at capacity.
  Status push_back(const T& value) {
    if (size_ == N) {
      return Status::Full;
    }
    items_[size_] = value;
    ++size_;
    return Status::Ok;
  }

  // Removes the last element; Status::Empty when there is none.
  Status pop_back() {
    if (size_ == 0) {
      return Status::Empty;
    }
    --size_;
    return Status::Ok;
  }

  void clear() { size_ = 0; }

  // Removes element i, keeping the order of the rest.
  Status erase(std::size_t i) {
    if (i >= size_) {
      return Status::OutOfRange;
    }
    for (std::size_t k = i + 1; k < size_; ++k) {
      items_[k - 1] = items_[k];
    }
    --size_;
    return Status::Ok;
  }

  T& operator[](std::size_t i) {
    GPSATT_ASSERT(i < size_);
    return items_[i];
  }
  const T& operator[](std::size_t i) const {
    GPSATT_ASSERT(i < size_);
    return items_[i];
  }

  T* begin() { return items_.data(); }
  T* end() { return items_.data() + size_; }
  const T* begin() const { return items_.data(); }
  const T* end() const { return items_.data() + size_; }

 private:
  std::array<T, N> items_{};
  std::size_t size_ = 0;
};

}  // namespace gpsatt
