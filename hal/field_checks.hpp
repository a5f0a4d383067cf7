// The decoder's outcomes and the interface of its field checks.
//
// The framer (hal/decoder.hpp) checks the header, the CRC and the time rule;
// what each APID's user data may hold is checked by a set of field checks
// it is configured with:
//   - kUplinkChecks (hal/uplink_checks.hpp, flight library gpsatt_hal): the
//     receiver's and the ground's packets, what the flight module accepts;
//   - kGroundChecks (hal/tm_checks.hpp, ground library gpsatt_hal_tm): those
//     and the telemetry packets, for gpsatt-tm and the tests. The flight
//     library and image never contain the telemetry checks.
#pragma once

#include "hal/enum_names.hpp"

#include <cstddef>
#include <cstdint>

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
inline constexpr const char* kDecodeStatusNames[] = {
    "need-more",         "accepted",     "bad-header",         "unknown-apid",
    "bad-length",        "crc-mismatch", "prn-out-of-range",   "duplicate-prn",
    "too-many-channels", "not-finite",   "value-out-of-range", "time-not-increasing"};
static_assert(hal::names_cover<DecodeStatus::TimeNotIncreasing>(kDecodeStatusNames),
              "kDecodeStatusNames: one name a value, in value order");

constexpr std::size_t kRejectReasons = 10;  // BadHeader .. TimeNotIncreasing
// Dense index 0..kRejectReasons-1 of a rejection status.
constexpr std::size_t reject_index(DecodeStatus s) {
  return static_cast<std::size_t>(s) - static_cast<std::size_t>(DecodeStatus::BadHeader);
}
static_assert(reject_index(DecodeStatus::TimeNotIncreasing) == kRejectReasons - 1,
              "kRejectReasons counts every rejection reason");
const char* decode_status_name(DecodeStatus s);

// Which APIDs a decoder accepts (a bit per apid_index()).
using ApidMask = std::uint16_t;
ApidMask apid_bit(Apid a);
ApidMask
receiver_and_ground_mask();  // MEASUREMENT NAVIGATION EPHEMERIS ATTITUDE_REFERENCE TELECOMMAND
                             // TABLE_UPLOAD
ApidMask telemetry_mask();   // the six TM APIDs
ApidMask all_apids_mask();

// The user data of one packet whose header and CRC passed.
struct BodyInput {
  Apid apid;
  GpsTime time;              // from the secondary header
  const std::uint8_t* user;  // the user data
  std::size_t n;             // its length, within the APID's range (ICD section 2)
};

// Fills out->apid's body from the user data (the time tag included) and
// returns Accepted or the first reason the fields are refused.
using BodyCheck = DecodeStatus (*)(const BodyInput& in, Packet* out);

struct FieldChecks {
  ApidMask apids;  // the APIDs `check` knows; a decoder accepts no other
  BodyCheck check;
};

}  // namespace gpsatt::hal
