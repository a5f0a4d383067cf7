// The calibration table in segments (TABLE_UPLOAD from the ground, TM_TABLE
// to it; docs/faults.md, "Calibration table"): splitting an image into
// segments and putting one back together. Flight code: the assembler is a
// static object of the flight module, no heap.
//
// A segment: transaction id (all segments of one image share it), index
// 0..count-1, count 1..kMaxTableSegments, the image length, and
// min(kTableSegmentBytes, image length - kTableSegmentBytes * index) bytes of
// the image at offset kTableSegmentBytes * index.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/packets.hpp"
#include "hal/table_image.hpp"

namespace gpsatt::hal {

constexpr std::size_t kMaxTableSegments =
    (kMaxTableImageBytes + kTableSegmentBytes - 1) / kTableSegmentBytes;  // 7

// TableSegment and kTableSegmentBytes: hal/packets.hpp (the packets' body).

// Whether a segment is well formed on its own (the ICD's field checks).
bool table_segment_valid(const TableSegment& s);

// The segments of an image of n bytes (n <= kMaxTableImageBytes): segment i
// into *out; false when i is beyond the last.
bool table_segment(const std::uint8_t* image, std::size_t n, std::uint16_t transaction,
                   std::size_t i, const GpsTime& time, TableSegment* out);
constexpr std::size_t table_segment_count(std::size_t n) {
  return (n + kTableSegmentBytes - 1) / kTableSegmentBytes;
}

enum class AssemblyStatus : std::uint8_t {
  InProgress = 0,  // accepted, more segments to come
  Complete,        // the image is whole: image()/length(), then parse_table()
  Malformed,       // the segment's own fields are inconsistent (counted, dropped)
  Conflict,        // disagrees with the transaction in progress (count, length, or
                   // a repeated index with other bytes): the transaction is dropped
};

class TableAssembler {
 public:
  // A segment of a new transaction id starts over (the old one is dropped,
  // counted in abandoned()). A repeated identical segment is accepted again.
  AssemblyStatus add(const TableSegment& s);
  void reset();

  const std::uint8_t* image() const { return image_.data(); }
  std::size_t length() const { return length_; }
  std::uint16_t transaction() const { return transaction_; }
  std::uint32_t abandoned() const { return abandoned_; }

 private:
  bool active_ = false;
  std::uint16_t transaction_ = 0;
  std::uint8_t count_ = 0;
  std::size_t length_ = 0;
  std::uint32_t received_ = 0;  // bit i: segment i is in
  std::uint32_t abandoned_ = 0;
  std::array<std::uint8_t, kMaxTableSegments * kTableSegmentBytes> image_{};
};

}  // namespace gpsatt::hal
