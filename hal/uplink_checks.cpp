// The uplink field checks of hal/ICD.md sections 3 and 4. Each parser reads
// the whole body, then checks in the order PRN range, duplicate PRN,
// non-finite, then ranges, so that a NaN is never compared.
#include "hal/uplink_checks.hpp"

#include <cmath>

#include "hal/apid_table.hpp"
#include "hal/check_helpers.hpp"
#include "hal/codec.hpp"
#include "hal/table_transfer.hpp"

namespace gpsatt::hal {
namespace {

using detail::all_finite;
using detail::all_within;
using detail::get_all;
using detail::Reader;

constexpr double kTwoPi = 6.283185307179586;

// Format 0 (version 1): reads one channel and converts it to the
// per-antenna fields (ICD section 3.1, "Conversion of a format-0 packet").
DecodeStatus parse_channel_v1(Reader* r, MeasurementChannel* c) {
  c->prn = r->u8();
  c->flags = r->u8();
  c->cycle_slips = r->u8();
  const std::uint8_t res = r->u8();
  get_all(r, &c->cn0_dbhz);
  get_all(r, &c->sd_cycles);
  if ((c->flags & static_cast<std::uint8_t>(~kChannelFlagsMask)) != 0U || res != 0U) {
    return DecodeStatus::ValueOutOfRange;
  }
  const std::uint8_t status = (c->flags & kChannelTracking) != 0U ? kAntennaTracking : 0U;
  c->antenna_status.fill(status);
  c->antenna_slips = {c->cycle_slips, 0, 0, 0};  // the master's slip moves every sd
  return DecodeStatus::Accepted;
}

bool tracks(const MeasurementChannel& c, std::size_t a) {
  return (c.antenna_status[a] & kAntennaTracking) != 0U;
}

// Formats 1 and 2: the per-antenna block and the format's values, then
// every range of ICD section 3.1 (finiteness before any comparison).
DecodeStatus parse_channel_v2(Reader* r, std::uint8_t format, MeasurementChannel* c) {
  c->prn = r->u8();
  c->flags = r->u8();
  for (std::size_t a = 0; a < kAntennas; ++a) {
    c->antenna_status[a] = r->u8();
  }
  for (std::size_t a = 0; a < kAntennas; ++a) {
    c->antenna_slips[a] = r->u8();
  }
  for (std::size_t a = 0; a < kAntennas; ++a) {
    c->lock_time_s[a] = r->u16();
  }
  const std::uint16_t res = r->u16();
  get_all(r, &c->cn0_dbhz);
  const bool sd = format == kFormatSingleDifferences;
  if (sd) {
    get_all(r, &c->sd_cycles);
  } else {
    get_all(r, &c->phase_cycles);
    get_all(r, &c->pseudorange_m);
  }
  const std::uint8_t flags_mask = sd ? kChannelAmbiguityResolved : 0U;
  if ((c->flags & static_cast<std::uint8_t>(~flags_mask)) != 0U || res != 0U) {
    return DecodeStatus::ValueOutOfRange;
  }
  for (std::size_t a = 0; a < kAntennas; ++a) {
    if ((c->antenna_status[a] & static_cast<std::uint8_t>(~kAntennaStatusMask)) != 0U) {
      return DecodeStatus::ValueOutOfRange;
    }
  }
  if (!all_finite(c->cn0_dbhz) || !all_finite(c->sd_cycles) || !all_finite(c->phase_cycles) ||
      !all_finite(c->pseudorange_m)) {
    return DecodeStatus::NotFinite;
  }
  for (std::size_t a = 0; a < kAntennas; ++a) {
    const bool on = tracks(*c, a);
    if (!on && (c->cn0_dbhz[a] != 0.0 || c->phase_cycles[a] != 0.0)) {
      return DecodeStatus::ValueOutOfRange;  // a value from an antenna that does not track
    }
    const double pr = c->pseudorange_m[a];
    if (pr != 0.0 && (pr < kMinPseudorangeM || pr > kMaxPseudorangeM)) {
      return DecodeStatus::ValueOutOfRange;
    }
  }
  for (std::size_t k = 0; k < kBaselines; ++k) {
    if (c->sd_cycles[k] != 0.0 && !(tracks(*c, 0) && tracks(*c, k + 1U))) {
      return DecodeStatus::ValueOutOfRange;  // a difference without both antennas
    }
  }
  return all_within(c->phase_cycles, 1e12) ? DecodeStatus::Accepted : DecodeStatus::ValueOutOfRange;
}

DecodeStatus parse_measurement(Reader* r, std::size_t user, Measurement* m) {
  m->n_channels = r->u8();
  m->format = r->u8();
  if (m->n_channels > kMaxChannels) {
    return DecodeStatus::TooManyChannels;
  }
  if (m->format >= kMeasurementFormats) {
    return DecodeStatus::ValueOutOfRange;  // a format this decoder does not know
  }
  if (user != detail::kMeasurementFixed + m->n_channels * measurement_channel_bytes(m->format)) {
    return DecodeStatus::BadLength;
  }
  std::uint32_t seen = 0;
  for (std::size_t i = 0; i < m->n_channels; ++i) {  // bounded by kMaxChannels
    MeasurementChannel& c = m->channels[i];
    const DecodeStatus f =
        m->format == kFormatV1 ? parse_channel_v1(r, &c) : parse_channel_v2(r, m->format, &c);
    const DecodeStatus p = detail::check_prn(c.prn, &seen);
    if (p != DecodeStatus::Accepted) {
      return p;
    }
    if (f != DecodeStatus::Accepted) {
      return f;
    }
    if (!all_finite(c.cn0_dbhz) || !all_finite(c.sd_cycles)) {
      return DecodeStatus::NotFinite;  // format 0 (formats 1 and 2: already refused)
    }
    for (std::size_t a = 0; a < kAntennas; ++a) {
      if (c.cn0_dbhz[a] < 0.0 || c.cn0_dbhz[a] > 100.0) {
        return DecodeStatus::ValueOutOfRange;
      }
    }
    if (!all_within(c.sd_cycles, 1e6)) {
      return DecodeStatus::ValueOutOfRange;
    }
  }
  return DecodeStatus::Accepted;
}

DecodeStatus parse_navigation(Reader* r, Navigation* m) {
  m->valid = r->u8();
  get_all(r, &m->position_m);
  get_all(r, &m->velocity_mps);
  if (!all_finite(m->position_m) || !all_finite(m->velocity_mps)) {
    return DecodeStatus::NotFinite;
  }
  if ((m->valid & static_cast<std::uint8_t>(~kNavValidMask)) != 0U ||
      !all_within(m->position_m, 1e8) || !all_within(m->velocity_mps, 2e4)) {
    return DecodeStatus::ValueOutOfRange;
  }
  return DecodeStatus::Accepted;
}

DecodeStatus parse_ephemeris(Reader* r, Ephemeris* m) {
  m->prn = r->u8();
  m->health = r->u8();
  m->iode = r->u8();
  m->toe_week = r->u16();
  std::array<double, 16> v{};
  get_all(r, &v);
  m->toe_s = v[0];
  m->sqrt_a = v[1];
  m->e = v[2];
  m->i0 = v[3];
  m->omega0 = v[4];
  m->omega_dot = v[5];
  m->omega = v[6];
  m->m0 = v[7];
  m->delta_n = v[8];
  m->idot = v[9];
  m->cuc = v[10];
  m->cus = v[11];
  m->crc = v[12];
  m->crs = v[13];
  m->cic = v[14];
  m->cis = v[15];
  if (!detail::prn_ok(m->prn)) {
    return DecodeStatus::PrnOutOfRange;
  }
  if (!all_finite(v)) {
    return DecodeStatus::NotFinite;
  }
  const bool ok = m->health <= 63U && m->toe_s >= 0.0 && m->toe_s < 604800.0 && m->sqrt_a > 0.0 &&
                  m->sqrt_a <= 1e4 && m->e >= 0.0 && m->e < 1.0 && std::fabs(m->i0) <= kTwoPi &&
                  std::fabs(m->omega0) <= kTwoPi && std::fabs(m->omega) <= kTwoPi &&
                  std::fabs(m->m0) <= kTwoPi && std::fabs(m->omega_dot) <= 1e-5 &&
                  std::fabs(m->delta_n) <= 1e-5 && std::fabs(m->idot) <= 1e-5 &&
                  std::fabs(m->cuc) <= 1e-3 && std::fabs(m->cus) <= 1e-3 &&
                  std::fabs(m->cic) <= 1e-3 && std::fabs(m->cis) <= 1e-3 &&
                  std::fabs(m->crc) <= 2000.0 && std::fabs(m->crs) <= 2000.0;
  return ok ? DecodeStatus::Accepted : DecodeStatus::ValueOutOfRange;
}

DecodeStatus parse_attitude_reference(Reader* r, AttitudeReference* m) {
  get_all(r, &m->q);
  if (!all_finite(m->q)) {
    return DecodeStatus::NotFinite;
  }
  return detail::is_unit(m->q) ? DecodeStatus::Accepted : DecodeStatus::ValueOutOfRange;
}

DecodeStatus parse_telecommand(Reader* r, Telecommand* m) {
  const std::uint8_t op = r->u8();
  m->arg = r->u8();
  m->epoch.week = r->u16();
  m->epoch.tow_ns = r->u64();
  const bool no_epoch = m->epoch.week == 0U && m->epoch.tow_ns == 0U;
  bool ok = false;
  switch (op) {
    case static_cast<std::uint8_t>(Opcode::SetCalibrationMode):
      ok = m->arg <= 1U && no_epoch;
      break;
    case static_cast<std::uint8_t>(Opcode::RestartCalibration):
      ok = m->arg == 0U && no_epoch;
      break;
    case static_cast<std::uint8_t>(Opcode::SetHiddenUnits):
      ok = m->arg >= kMinHiddenUnits && m->arg <= kMaxHiddenUnits && no_epoch;
      break;
    case static_cast<std::uint8_t>(Opcode::SetInertialEpoch):
      ok = m->arg == 0U && m->epoch.tow_ns < kNanosecondsPerWeek;
      break;
    case static_cast<std::uint8_t>(Opcode::DumpTable):
      ok = m->arg == 0U && no_epoch;
      break;
    default:
      ok = false;
      break;
  }
  if (!ok) {
    return DecodeStatus::ValueOutOfRange;
  }
  m->opcode = static_cast<Opcode>(op);
  return DecodeStatus::Accepted;
}

}  // namespace

DecodeStatus parse_table_segment(const std::uint8_t* user, std::size_t n, TableSegment* out) {
  if (n < detail::kTableSegmentFixed) {
    return DecodeStatus::BadLength;
  }
  Reader r{user, 0};
  out->transaction = r.u16();
  out->index = r.u8();
  out->count = r.u8();
  out->image_length = r.u16();
  out->length = r.u16();
  if (out->length > kTableSegmentBytes || n != detail::kTableSegmentFixed + out->length) {
    return DecodeStatus::BadLength;
  }
  for (std::size_t i = 0; i < out->length && i < kTableSegmentBytes; ++i) {
    out->data[i] = r.u8();
  }
  return table_segment_valid(*out) ? DecodeStatus::Accepted : DecodeStatus::ValueOutOfRange;
}

DecodeStatus check_uplink_body(const BodyInput& in, Packet* out) {
  Reader r{in.user, 0};
  out->apid = in.apid;
  switch (in.apid) {
    case Apid::Measurement:
      out->body.measurement = Measurement{};
      out->body.measurement.time = in.time;
      return parse_measurement(&r, in.n, &out->body.measurement);
    case Apid::Navigation:
      out->body.navigation = Navigation{};
      out->body.navigation.time = in.time;
      return parse_navigation(&r, &out->body.navigation);
    case Apid::Ephemeris:
      out->body.ephemeris = Ephemeris{};
      out->body.ephemeris.time = in.time;
      return parse_ephemeris(&r, &out->body.ephemeris);
    case Apid::AttitudeReference:
      out->body.attitude_reference = AttitudeReference{};
      out->body.attitude_reference.time = in.time;
      return parse_attitude_reference(&r, &out->body.attitude_reference);
    case Apid::Telecommand:
      out->body.telecommand = Telecommand{};
      out->body.telecommand.time = in.time;
      return parse_telecommand(&r, &out->body.telecommand);
    case Apid::TableUpload:
      out->body.table_upload = TableUpload{};
      out->body.table_upload.time = in.time;
      return parse_table_segment(in.user, in.n, &out->body.table_upload);
    default:
      return DecodeStatus::UnknownApid;
  }
}

constexpr FieldChecks kUplinkChecks{detail::kReceiverAndGroundMask, &check_uplink_body};

}  // namespace gpsatt::hal
