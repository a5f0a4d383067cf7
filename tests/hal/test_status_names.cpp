// The HAL's status names, as the ground tools and events print them; a byte
// that is no status reads "unknown".
#include "hal/events.hpp"
#include "hal/field_checks.hpp"
#include "hal/nv_store.hpp"
#include "hal/status.hpp"
#include "hal/table_image.hpp"

#include "CppUTest/TestHarness.h"

using gpsatt::hal::HalStatus;
using gpsatt::hal::NvStatus;
using gpsatt::hal::TableStatus;

TEST_GROUP(HalStatusNames){};

TEST(HalStatusNames, EveryHalStatusHasItsName) {
  STRCMP_EQUAL("ok", gpsatt::hal::hal_status_name(HalStatus::Ok));
  STRCMP_EQUAL("buffer-too-small", gpsatt::hal::hal_status_name(HalStatus::BufferTooSmall));
  STRCMP_EQUAL("invalid-argument", gpsatt::hal::hal_status_name(HalStatus::InvalidArgument));
  STRCMP_EQUAL("would-block", gpsatt::hal::hal_status_name(HalStatus::WouldBlock));
  STRCMP_EQUAL("end-of-stream", gpsatt::hal::hal_status_name(HalStatus::EndOfStream));
  STRCMP_EQUAL("io-error", gpsatt::hal::hal_status_name(HalStatus::IoError));
  STRCMP_EQUAL("overflow", gpsatt::hal::hal_status_name(HalStatus::Overflow));
  STRCMP_EQUAL("not-ready", gpsatt::hal::hal_status_name(HalStatus::NotReady));
  STRCMP_EQUAL("unknown", gpsatt::hal::hal_status_name(static_cast<HalStatus>(200)));
}

TEST(HalStatusNames, EveryNvStatusHasItsName) {
  STRCMP_EQUAL("ok", gpsatt::hal::nv_status_name(NvStatus::Ok));
  STRCMP_EQUAL("empty", gpsatt::hal::nv_status_name(NvStatus::Empty));
  STRCMP_EQUAL("corrupt", gpsatt::hal::nv_status_name(NvStatus::Corrupt));
  STRCMP_EQUAL("foreign", gpsatt::hal::nv_status_name(NvStatus::Foreign));
  STRCMP_EQUAL("too-large", gpsatt::hal::nv_status_name(NvStatus::TooLarge));
  STRCMP_EQUAL("device-error", gpsatt::hal::nv_status_name(NvStatus::DeviceError));
  STRCMP_EQUAL("not-configured", gpsatt::hal::nv_status_name(NvStatus::NotConfigured));
  STRCMP_EQUAL("bad-record", gpsatt::hal::nv_status_name(NvStatus::BadRecord));
  STRCMP_EQUAL("unknown", gpsatt::hal::nv_status_name(static_cast<NvStatus>(200)));
}

TEST(HalStatusNames, EveryTableStatusHasItsName) {
  STRCMP_EQUAL("ok", gpsatt::hal::table_status_name(TableStatus::Ok));
  STRCMP_EQUAL("bad-length", gpsatt::hal::table_status_name(TableStatus::BadLength));
  STRCMP_EQUAL("bad-magic", gpsatt::hal::table_status_name(TableStatus::BadMagic));
  STRCMP_EQUAL("bad-version", gpsatt::hal::table_status_name(TableStatus::BadVersion));
  STRCMP_EQUAL("bad-crc", gpsatt::hal::table_status_name(TableStatus::BadCrc));
  STRCMP_EQUAL("bad-hidden-count", gpsatt::hal::table_status_name(TableStatus::BadHiddenCount));
  STRCMP_EQUAL("bad-parameter-count", gpsatt::hal::table_status_name(TableStatus::BadParameterCount));
  STRCMP_EQUAL("bad-field", gpsatt::hal::table_status_name(TableStatus::BadField));
  STRCMP_EQUAL("not-finite", gpsatt::hal::table_status_name(TableStatus::NotFinite));
  STRCMP_EQUAL("unknown", gpsatt::hal::table_status_name(static_cast<TableStatus>(200)));
}

TEST(HalStatusNames, EveryDecodeStatusAndSeverityHasItsName) {
  using gpsatt::hal::decode_status_name;
  using gpsatt::hal::DecodeStatus;
  STRCMP_EQUAL("need-more", decode_status_name(DecodeStatus::NeedMore));
  STRCMP_EQUAL("accepted", decode_status_name(DecodeStatus::Accepted));
  STRCMP_EQUAL("bad-header", decode_status_name(DecodeStatus::BadHeader));
  STRCMP_EQUAL("unknown-apid", decode_status_name(DecodeStatus::UnknownApid));
  STRCMP_EQUAL("bad-length", decode_status_name(DecodeStatus::BadLength));
  STRCMP_EQUAL("crc-mismatch", decode_status_name(DecodeStatus::CrcMismatch));
  STRCMP_EQUAL("prn-out-of-range", decode_status_name(DecodeStatus::PrnOutOfRange));
  STRCMP_EQUAL("duplicate-prn", decode_status_name(DecodeStatus::DuplicatePrn));
  STRCMP_EQUAL("too-many-channels", decode_status_name(DecodeStatus::TooManyChannels));
  STRCMP_EQUAL("not-finite", decode_status_name(DecodeStatus::NotFinite));
  STRCMP_EQUAL("value-out-of-range", decode_status_name(DecodeStatus::ValueOutOfRange));
  STRCMP_EQUAL("time-not-increasing", decode_status_name(DecodeStatus::TimeNotIncreasing));
  STRCMP_EQUAL("unknown", decode_status_name(static_cast<DecodeStatus>(200)));
  using gpsatt::hal::Severity;
  using gpsatt::hal::severity_name;
  STRCMP_EQUAL("info", severity_name(Severity::Info));
  STRCMP_EQUAL("warning", severity_name(Severity::Warning));
  STRCMP_EQUAL("error", severity_name(Severity::Error));
  STRCMP_EQUAL("fatal", severity_name(Severity::Fatal));
  STRCMP_EQUAL("unknown", severity_name(static_cast<Severity>(9)));
}

TEST(HalStatusNames, TheUplinkMaskIsTheReceiverAndGroundApidsAndNoTelemetry) {
  using gpsatt::hal::Apid;
  using gpsatt::hal::apid_bit;
  const auto mask = gpsatt::hal::receiver_and_ground_mask();
  const Apid uplink[] = {Apid::Measurement, Apid::Navigation, Apid::Ephemeris,
                         Apid::AttitudeReference, Apid::Telecommand, Apid::TableUpload};
  unsigned expected = 0;
  for (Apid a : uplink) {
    CHECK(apid_bit(a) != 0);
    CHECK((expected & apid_bit(a)) == 0);  // one bit an APID
    expected |= apid_bit(a);
  }
  UNSIGNED_LONGS_EQUAL(expected, mask);
  const Apid downlink[] = {Apid::TmAttitude, Apid::TmLos, Apid::TmCalibration, Apid::TmEvent,
                           Apid::TmHealth,   Apid::TmTable};
  for (Apid a : downlink) {
    CHECK((mask & apid_bit(a)) == 0);
  }
}
