// The streaming packet decoder: bytes in any chunking -> checked packets.
//
// Flight code: no heap, bounded work per byte (at most kMaxPacketBytes
// re-examinations of each byte while hunting). A rejected candidate never
// reaches the consumer; an accepted packet is held until the consumer takes
// it: feed() stops right after the byte that completes an accepted packet,
// so the caller handles packet() before feeding the rest.
//
//   hal::Decoder dec;                       // static storage in flight code
//   dec.configure(hal::kReceiverAndGround);  // which APIDs this link may carry
//   std::size_t off = 0;
//   for (;;) {                              // ends: each call consumes a byte or yields a packet
//     hal::FeedResult r = dec.feed(buf + off, n - off);
//     off += r.consumed;
//     if (r.status != hal::DecodeStatus::Accepted) break;  // NeedMore: all n consumed
//     handle(dec.packet());
//   }
//
// Resynchronisation (ICD section 6): a header that fails the checks, or a
// CRC mismatch, drops one byte and hunts again from the next (bytes already
// buffered are re-examined, so a packet hidden behind garbage is not lost);
// a packet whose CRC passes but whose fields are refused is skipped whole.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/codec.hpp"
#include "hal/packets.hpp"

namespace gpsatt::hal {

enum class [[nodiscard]] DecodeStatus : std::uint8_t{
    NeedMore = 0,  // every byte given was consumed, no packet completed
    Accepted,      // packet() holds the latest checked packet
    // Rejection reasons (each with its counter, rejections()):
    BadHeader,        // version != 0, wrong type for the APID, no secondary header, not unsegmented
    UnknownApid,      // not an APID of the ICD, or not accepted on this link
    BadLength,        // data length outside the APID's range, or not matching the content count
    CrcMismatch,      // the trailer does not match
    PrnOutOfRange,    // a PRN outside 1..32
    DuplicatePrn,     // the same PRN twice in one packet
    TooManyChannels,  // a channel count above 12
    NotFinite,        // a NaN or infinity
    ValueOutOfRange,  // an absurd value (ICD section 5 limits), non-zero reserved bits
    TimeNotIncreasing,  // time tag backwards (or repeated where the APID forbids it)
};

constexpr std::size_t kRejectReasons = 10;  // BadHeader .. TimeNotIncreasing
// Dense index 0..kRejectReasons-1 of a rejection status.
constexpr std::size_t reject_index(DecodeStatus s) {
  return static_cast<std::size_t>(s) - static_cast<std::size_t>(DecodeStatus::BadHeader);
}
const char* decode_status_name(DecodeStatus s);

struct FeedResult {
  std::size_t consumed;  // bytes of the input taken (<= n)
  DecodeStatus status;   // Accepted or NeedMore
};

// Which APIDs a decoder accepts (a bit per apid_index()).
using ApidMask = std::uint16_t;
ApidMask apid_bit(Apid a);
ApidMask
receiver_and_ground_mask();  // MEASUREMENT NAVIGATION EPHEMERIS ATTITUDE_REFERENCE TELECOMMAND
ApidMask telemetry_mask();   // the five TM APIDs
ApidMask all_apids_mask();

class Decoder {
 public:
  Decoder();
  // Sets the accepted APIDs and clears everything (buffer, counters, times).
  void configure(ApidMask accepted);
  // Forgets the buffer and the time history; counters kept.
  void reset();

  // Consumes bytes until a packet is accepted or the input is exhausted.
  // data may be null when n == 0 (then only already-buffered bytes are examined).
  FeedResult feed(const std::uint8_t* data, std::size_t n);

  // At the end of a stream: examines what is still buffered, dropping the
  // bytes of a candidate that can never complete (counted as BadLength
  // unless hunting) so that a packet behind it is still found. Call until it
  // returns NeedMore; handle packet() after each Accepted.
  FeedResult flush();

  // The last accepted packet; valid after feed() returned Accepted until the next feed().
  const Packet& packet() const { return packet_; }

  // Counters (saturating at 2^32-1).
  std::uint32_t accepted(Apid a) const;
  std::uint32_t accepted_total() const;
  std::uint32_t rejections(DecodeStatus reason) const;
  std::uint32_t rejected_total() const;
  std::uint32_t bytes_discarded() const { return bytes_discarded_; }
  // The last rejection's reason (NeedMore if none yet), for events.
  DecodeStatus last_rejection() const { return last_rejection_; }

 private:
  void drop_front(std::size_t n);
  void count(DecodeStatus why);
  bool time_ok(const Packet& p);
  void record_time(const Packet& p);

  std::array<std::uint8_t, kMaxPacketBytes> buf_{};
  std::size_t len_ = 0;
  bool hunting_ = false;  // header failures are counted once per loss of sync
  ApidMask accepted_mask_ = 0;
  Packet packet_;
  Packet scratch_;  // a candidate is parsed here: a rejected one never touches packet_
  std::array<std::uint32_t, kApidCount> accepted_{};
  std::array<std::uint32_t, kRejectReasons> rejected_{};
  std::uint32_t bytes_discarded_ = 0;
  DecodeStatus last_rejection_ = DecodeStatus::NeedMore;
  // Time of the last accepted packet per APID, and per PRN for EPHEMERIS.
  std::array<GpsTime, kApidCount> last_time_{};
  std::array<bool, kApidCount> have_time_{};
  std::array<GpsTime, kMaxPrn> last_eph_time_{};
  std::array<bool, kMaxPrn> have_eph_time_{};
};

// Copies the decoder's counters into HEALTH counters 0..11 (ICD section
// 5.5; the five field reasons are summed into RejectedField). Counters
// 12..15 belong to the flight module and are left as they are.
void fill_health_counters(const Decoder& d, TmHealth* h);

// The time tag of a packet (its secondary header).
GpsTime packet_time(const Packet& p);

// Parses one complete candidate packet (header, CRC, fields) without any
// state: used by the Decoder and by tests. Returns Accepted or the reason.
DecodeStatus parse_packet(const std::uint8_t* bytes, std::size_t n, Packet* out);

}  // namespace gpsatt::hal
