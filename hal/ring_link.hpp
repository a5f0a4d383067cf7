// A link over two single-producer single-consumer byte rings: the UART
// receive interrupt pushes into rx (isr_rx_push), the flight code reads; the
// flight code writes into tx, the transmit interrupt drains it (isr_tx_pop).
// Lock-free: one index is written by each side only (acquire/release).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "hal/link.hpp"

namespace gpsatt::hal {

template <std::size_t N>
class ByteRing {
  static_assert(N >= 2 && (N & (N - 1)) == 0, "ring capacity must be a power of two");

 public:
  // Producer side. False (byte dropped) when full.
  bool push(std::uint8_t b) {
    const std::uint32_t head = head_.load(std::memory_order_relaxed);
    const std::uint32_t tail = tail_.load(std::memory_order_acquire);
    if (head - tail >= N) {
      return false;
    }
    data_[head & (N - 1)] = b;
    head_.store(head + 1U, std::memory_order_release);
    return true;
  }
  // Consumer side. False when empty.
  bool pop(std::uint8_t* b) {
    const std::uint32_t tail = tail_.load(std::memory_order_relaxed);
    const std::uint32_t head = head_.load(std::memory_order_acquire);
    if (head == tail) {
      return false;
    }
    *b = data_[tail & (N - 1)];
    tail_.store(tail + 1U, std::memory_order_release);
    return true;
  }
  std::size_t size() const {
    return static_cast<std::size_t>(head_.load(std::memory_order_acquire) -
                                    tail_.load(std::memory_order_acquire));
  }
  static constexpr std::size_t capacity() { return N; }

 private:
  std::uint8_t data_[N] = {};
  std::atomic<std::uint32_t> head_{0};
  std::atomic<std::uint32_t> tail_{0};
};

template <std::size_t RxN, std::size_t TxN>
class RingLink final : public Link {
 public:
  // Interrupt side.
  void isr_rx_push(std::uint8_t b) {
    if (!rx_.push(b)) {
      rx_dropped_.store(rx_dropped_.load(std::memory_order_relaxed) + 1U,
                        std::memory_order_relaxed);
    }
  }
  bool isr_tx_pop(std::uint8_t* b) { return tx_.pop(b); }

  // Flight side. Reports Overflow once after the ISR dropped bytes (the
  // bytes read are still returned).
  IoResult read(std::uint8_t* buf, std::size_t cap) override {
    std::size_t n = 0;
    while (n < cap && rx_.pop(&buf[n])) {  // bounded by cap
      ++n;
    }
    const std::uint32_t dropped = rx_dropped_.load(std::memory_order_relaxed);
    if (dropped != rx_dropped_seen_) {
      rx_dropped_seen_ = dropped;
      return IoResult{HalStatus::Overflow, n};
    }
    return IoResult{HalStatus::Ok, n};
  }
  // All or nothing: Overflow (nothing written) if tx lacks room.
  IoResult write(const std::uint8_t* buf, std::size_t n) override {
    if (TxN - tx_.size() < n) {
      return IoResult{HalStatus::Overflow, 0};
    }
    for (std::size_t i = 0; i < n; ++i) {  // bounded by n <= TxN
      (void)tx_.push(buf[i]);              // room checked above; single producer
    }
    return IoResult{HalStatus::Ok, n};
  }
  std::uint32_t rx_dropped() const { return rx_dropped_.load(std::memory_order_relaxed); }

 private:
  ByteRing<RxN> rx_;
  ByteRing<TxN> tx_;
  std::atomic<std::uint32_t> rx_dropped_{0};
  std::uint32_t rx_dropped_seen_ = 0;
};

}  // namespace gpsatt::hal
