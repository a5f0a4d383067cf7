// Names of the decoder's outcomes and the APID masks (hal/field_checks.hpp).
#include "hal/field_checks.hpp"

#include "hal/apid_table.hpp"

namespace gpsatt::hal {

const char* decode_status_name(DecodeStatus s) {
  return hal::enum_name(kDecodeStatusNames, s);
}

ApidMask apid_bit(Apid a) {
  return detail::mask_of(a);
}

ApidMask receiver_and_ground_mask() {
  return detail::kReceiverAndGroundMask;
}

ApidMask telemetry_mask() {
  return detail::kTelemetryMask;
}

ApidMask all_apids_mask() {
  return static_cast<ApidMask>(detail::kReceiverAndGroundMask | detail::kTelemetryMask);
}

}  // namespace gpsatt::hal
