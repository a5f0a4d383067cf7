// Field checks of the packets the flight module accepts (hal/ICD.md
// sections 3 and 4): MEASUREMENT, NAVIGATION, EPHEMERIS from the receiver,
// ATTITUDE_REFERENCE, TELECOMMAND and TABLE_UPLOAD from the ground. Flight code.
#pragma once

#include "hal/field_checks.hpp"

namespace gpsatt::hal {

// The six uplink APIDs; any other APID is refused as UnknownApid.
DecodeStatus check_uplink_body(const BodyInput& in, Packet* out);

// A table segment's user data of n bytes (TABLE_UPLOAD, TM_TABLE; ICD 4.3):
// BadLength unless n is 8 + its length, ValueOutOfRange for a segment
// table_segment_valid() refuses (hal/table_transfer.hpp).
DecodeStatus parse_table_segment(const std::uint8_t* user, std::size_t n, TableSegment* out);

// receiver_and_ground_mask() with check_uplink_body: the flight decoder's checks.
extern const FieldChecks kUplinkChecks;

}  // namespace gpsatt::hal
