// The tests' fake links (hal::Link), the one place they are written:
//
//   BufferLink<N>  fixed storage (flight tests, every target): an uplink read
//                  back in chunks (packets straddle reads) whose reads can be
//                  made to fail, a downlink that records what is written and
//                  can refuse it; put() encodes
//                  a packet with its APID's next CCSDS sequence count, as a
//                  real sender does (put_with() chooses the count).
//   VectorLink     a growing sink (host tests of the simulator's writer).
//
// No CppUTest in here: put() returns whether the packet fitted, the caller
// checks it.
#pragma once

#include "hal/codec.hpp"
#include "hal/link.hpp"
#include "hal/packets.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace gpsatt::test {

// The APID each packet struct is sent under.
inline hal::Apid apid_of(const hal::Measurement&) {
  return hal::Apid::Measurement;
}
inline hal::Apid apid_of(const hal::Navigation&) {
  return hal::Apid::Navigation;
}
inline hal::Apid apid_of(const hal::Ephemeris&) {
  return hal::Apid::Ephemeris;
}
inline hal::Apid apid_of(const hal::AttitudeReference&) {
  return hal::Apid::AttitudeReference;
}
inline hal::Apid apid_of(const hal::Telecommand&) {
  return hal::Apid::Telecommand;
}
inline hal::Apid apid_of(const hal::TmAttitude&) {
  return hal::Apid::TmAttitude;
}
inline hal::Apid apid_of(const hal::TmLos&) {
  return hal::Apid::TmLos;
}
inline hal::Apid apid_of(const hal::TmCalibration&) {
  return hal::Apid::TmCalibration;
}
inline hal::Apid apid_of(const hal::TmEvent&) {
  return hal::Apid::TmEvent;
}
inline hal::Apid apid_of(const hal::TableUpload&) {
  return hal::Apid::TableUpload;
}
inline hal::Apid apid_of(const hal::TmTable&) {
  return hal::Apid::TmTable;
}
inline hal::Apid apid_of(const hal::TmHealth&) {
  return hal::Apid::TmHealth;
}

template <std::size_t N>
class BufferLink final : public hal::Link {
 public:
  // The bytes not yet read, at most `chunk` a call; EndOfStream after the
  // last. While failing_reads > 0, a read gives read_failure and no bytes
  // (and counts failing_reads down) instead.
  hal::IoResult read(std::uint8_t* buf, std::size_t cap) override {
    if (failing_reads > 0) {
      --failing_reads;
      return {read_failure, 0};
    }
    if (pos == size) {
      return {hal::HalStatus::EndOfStream, 0};
    }
    std::size_t n = size - pos < cap ? size - pos : cap;
    n = n < chunk ? n : chunk;
    std::memcpy(buf, bytes.data() + pos, n);
    pos += n;
    return {hal::HalStatus::Ok, n};
  }
  // Appends, or refuses (IoError) when `refuse` is set or the storage is full.
  hal::IoResult write(const std::uint8_t* buf, std::size_t n) override {
    if (refuse || n > N - size) {
      return {hal::HalStatus::IoError, 0};
    }
    std::memcpy(bytes.data() + size, buf, n);
    size += n;
    return {hal::HalStatus::Ok, n};
  }

  // Encodes p with its APID's next sequence count (from 0, per APID).
  template <typename P>
  [[nodiscard]] bool put(const P& p) {
    std::uint16_t& next = seq[hal::apid_index(apid_of(p))];
    const bool ok = put_with(p, next);
    next = static_cast<std::uint16_t>((next + 1U) % 16384U);
    return ok;
  }
  // Encodes p with sequence count `count` (the APID's counter untouched).
  template <typename P>
  [[nodiscard]] bool put_with(const P& p, std::uint16_t count) {
    const hal::EncodeResult r = hal::encode(p, count, bytes.data() + size, N - size);
    if (!r.ok()) {
      return false;
    }
    last_packet = size;
    size += r.size;
    return true;
  }
  // Raw bytes (garbage, or a packet damaged on purpose).
  [[nodiscard]] bool put_raw(const std::uint8_t* b, std::size_t n) {
    if (n > N - size) {
      return false;
    }
    std::memcpy(bytes.data() + size, b, n);
    size += n;
    return true;
  }

  std::array<std::uint8_t, N> bytes{};
  std::size_t size = 0;                              // bytes written
  std::size_t pos = 0;                               // bytes read back
  std::size_t chunk = 97;                            // an odd chunk size: packets straddle reads
  bool refuse = false;                               // write() refuses everything
  std::size_t failing_reads = 0;                     // reads still to fail
  hal::HalStatus read_failure = hal::HalStatus::IoError;  // what they give
  std::size_t last_packet = 0;                       // where the latest put() packet starts
  std::array<std::uint16_t, hal::kApidCount> seq{};  // next count per APID
};

// A sink that keeps everything written; reading gives EndOfStream.
class VectorLink final : public hal::Link {
 public:
  hal::IoResult read(std::uint8_t*, std::size_t) override {
    return {hal::HalStatus::EndOfStream, 0};
  }
  hal::IoResult write(const std::uint8_t* buf, std::size_t n) override {
    bytes.insert(bytes.end(), buf, buf + n);
    return {hal::HalStatus::Ok, n};
  }
  std::vector<std::uint8_t> bytes;
};

}  // namespace gpsatt::test
