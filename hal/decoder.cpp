// The streaming decoder of hal/ICD.md section 6.
#include "hal/decoder.hpp"

#include <cmath>
#include <cstring>

#include "hal/apid_table.hpp"
#include "hal/bytes.hpp"
#include "hal/crc16.hpp"

namespace gpsatt::hal {
namespace {

using detail::kApids;
using detail::Reader;

constexpr double kTwoPi = 6.283185307179586;
constexpr double kUnitTolerance = 1e-6;

void bump(std::uint32_t* c) {
  if (*c != 0xFFFFFFFFU) {
    ++*c;
  }
}

// Primary-header checks on the first 6 bytes. On success *total is the
// packet length and *index the APID's table index.
DecodeStatus check_header(const std::uint8_t* b, ApidMask mask, std::size_t* total,
                          std::size_t* index) {
  const auto word0 = static_cast<std::uint16_t>((b[0] << 8U) | b[1]);
  const auto word1 = static_cast<std::uint16_t>((b[2] << 8U) | b[3]);
  const auto length = static_cast<std::uint16_t>((b[4] << 8U) | b[5]);
  const unsigned version = (word0 >> 13U) & 0x7U;
  const bool tc = ((word0 >> 12U) & 0x1U) != 0U;
  const bool secondary = ((word0 >> 11U) & 0x1U) != 0U;
  const auto raw_apid = static_cast<std::uint16_t>(word0 & 0x07FFU);
  const unsigned seq_flags = (word1 >> 14U) & 0x3U;
  if (version != 0U || !secondary || seq_flags != 3U) {
    return DecodeStatus::BadHeader;
  }
  const std::size_t i = detail::find_apid(raw_apid);
  if (i >= kApidCount || (mask & static_cast<ApidMask>(1U << i)) == 0U) {
    return DecodeStatus::UnknownApid;
  }
  if (tc != kApids[i].telecommand) {
    return DecodeStatus::BadHeader;
  }
  const std::size_t n = kPrimaryHeaderBytes + static_cast<std::size_t>(length) + 1U;
  const std::size_t min = kHeaderBytes + kApids[i].min_user + kCrcBytes;
  const std::size_t max = kHeaderBytes + kApids[i].max_user + kCrcBytes;
  if (n < min || n > max) {
    return DecodeStatus::BadLength;
  }
  *total = n;
  *index = i;
  return DecodeStatus::Accepted;
}

// ---- field checks: each returns Accepted or the reason

bool finite(double v) {
  return std::isfinite(v);
}

template <std::size_t N>
bool all_finite(const std::array<double, N>& v) {
  for (std::size_t i = 0; i < N; ++i) {
    if (!finite(v[i])) {
      return false;
    }
  }
  return true;
}

template <std::size_t N>
bool all_within(const std::array<double, N>& v, double limit) {
  for (std::size_t i = 0; i < N; ++i) {
    if (std::fabs(v[i]) > limit) {
      return false;
    }
  }
  return true;
}

template <std::size_t N>
void get_all(Reader* r, std::array<double, N>* v) {
  for (std::size_t i = 0; i < N; ++i) {
    (*v)[i] = r->f64();
  }
}

template <std::size_t N>
bool is_unit(const std::array<double, N>& v) {
  if (!all_within(v, 2.0)) {
    return false;  // not unit, and squaring it could overflow
  }
  double s = 0.0;
  for (std::size_t i = 0; i < N; ++i) {
    s += v[i] * v[i];
  }
  return std::fabs(std::sqrt(s) - 1.0) <= kUnitTolerance;
}

bool is_bool(std::uint8_t b) {
  return b <= 1U;
}

bool prn_ok(std::uint8_t prn) {
  return prn >= 1U && prn <= kMaxPrn;
}

// PRN checks shared by MEASUREMENT and TM_LOS: seen is a bit per PRN.
DecodeStatus check_prn(std::uint8_t prn, std::uint32_t* seen) {
  if (!prn_ok(prn)) {
    return DecodeStatus::PrnOutOfRange;
  }
  const std::uint32_t bit = 1U << (prn - 1U);
  if ((*seen & bit) != 0U) {
    return DecodeStatus::DuplicatePrn;
  }
  *seen |= bit;
  return DecodeStatus::Accepted;
}

DecodeStatus parse_measurement(Reader* r, std::size_t user, Measurement* m) {
  m->n_channels = r->u8();
  const std::uint8_t reserved = r->u8();
  if (m->n_channels > kMaxChannels) {
    return DecodeStatus::TooManyChannels;
  }
  if (user != detail::kMeasurementFixed + m->n_channels * kMeasurementChannelBytes) {
    return DecodeStatus::BadLength;
  }
  if (reserved != 0U) {
    return DecodeStatus::ValueOutOfRange;
  }
  std::uint32_t seen = 0;
  for (std::size_t i = 0; i < m->n_channels; ++i) {  // bounded by kMaxChannels
    MeasurementChannel& c = m->channels[i];
    c.prn = r->u8();
    c.flags = r->u8();
    c.cycle_slips = r->u8();
    const std::uint8_t res = r->u8();
    get_all(r, &c.cn0_dbhz);
    get_all(r, &c.sd_cycles);
    const DecodeStatus p = check_prn(c.prn, &seen);
    if (p != DecodeStatus::Accepted) {
      return p;
    }
    if ((c.flags & static_cast<std::uint8_t>(~kChannelFlagsMask)) != 0U || res != 0U) {
      return DecodeStatus::ValueOutOfRange;
    }
    if (!all_finite(c.cn0_dbhz) || !all_finite(c.sd_cycles)) {
      return DecodeStatus::NotFinite;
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
  for (std::size_t i = m->n_channels; i < kMaxChannels; ++i) {  // unused slots zero
    m->channels[i] = MeasurementChannel{};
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
  if (!prn_ok(m->prn)) {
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
  return is_unit(m->q) ? DecodeStatus::Accepted : DecodeStatus::ValueOutOfRange;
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

DecodeStatus parse_tm_attitude(Reader* r, TmAttitude* m) {
  m->mode = r->u8();
  m->n_sv = r->u8();
  m->raw_valid = r->u8();
  get_all(r, &m->raw_q);
  m->raw_loss = r->f64();
  m->cal_valid = r->u8();
  get_all(r, &m->cal_q);
  m->cal_loss = r->f64();
  if (m->n_sv > kMaxChannels) {
    return DecodeStatus::TooManyChannels;
  }
  if (!all_finite(m->raw_q) || !all_finite(m->cal_q) || !finite(m->raw_loss) ||
      !finite(m->cal_loss)) {
    return DecodeStatus::NotFinite;
  }
  const bool ok = m->mode <= 1U && is_bool(m->raw_valid) && is_bool(m->cal_valid) &&
                  m->raw_loss >= 0.0 && m->cal_loss >= 0.0 &&
                  (m->raw_valid == 0U || is_unit(m->raw_q)) &&
                  (m->cal_valid == 0U || is_unit(m->cal_q));
  return ok ? DecodeStatus::Accepted : DecodeStatus::ValueOutOfRange;
}

DecodeStatus parse_tm_los(Reader* r, std::size_t user, TmLos* m) {
  m->n_channels = r->u8();
  if (m->n_channels > kMaxChannels) {
    return DecodeStatus::TooManyChannels;
  }
  if (user != detail::kLosFixed + m->n_channels * kLosChannelBytes) {
    return DecodeStatus::BadLength;
  }
  std::uint32_t seen = 0;
  for (std::size_t i = 0; i < m->n_channels; ++i) {  // bounded by kMaxChannels
    TmLosChannel& c = m->channels[i];
    c.prn = r->u8();
    get_all(r, &c.raw);
    c.cal_valid = r->u8();
    get_all(r, &c.cal);
    const DecodeStatus p = check_prn(c.prn, &seen);
    if (p != DecodeStatus::Accepted) {
      return p;
    }
    if (!all_finite(c.raw) || !all_finite(c.cal)) {
      return DecodeStatus::NotFinite;
    }
    if (!is_unit(c.raw) || !is_bool(c.cal_valid) || (c.cal_valid != 0U && !is_unit(c.cal))) {
      return DecodeStatus::ValueOutOfRange;
    }
  }
  for (std::size_t i = m->n_channels; i < kMaxChannels; ++i) {
    m->channels[i] = TmLosChannel{};
  }
  return DecodeStatus::Accepted;
}

DecodeStatus parse_tm_calibration(Reader* r, TmCalibration* m) {
  m->mode = r->u8();
  m->state = r->u8();
  m->window_epochs = r->u16();
  m->outer_iteration = r->u16();
  m->lm_iteration = r->u16();
  m->loss = r->f64();
  m->mu = r->f64();
  if (!finite(m->loss) || !finite(m->mu)) {
    return DecodeStatus::NotFinite;
  }
  const bool ok = m->mode <= 1U &&
                  m->state <= static_cast<std::uint8_t>(CalibrationState::Correct) &&
                  m->loss >= 0.0 && m->mu >= 0.0;
  return ok ? DecodeStatus::Accepted : DecodeStatus::ValueOutOfRange;
}

DecodeStatus parse_tm_event(Reader* r, TmEvent* m) {
  m->id = r->u16();
  m->severity = r->u8();
  m->n_args = r->u8();
  get_all(r, &m->args);
  if (!all_finite(m->args)) {
    return DecodeStatus::NotFinite;
  }
  if (m->severity > static_cast<std::uint8_t>(Severity::Fatal) || m->n_args > kMaxEventArgs) {
    return DecodeStatus::ValueOutOfRange;
  }
  for (std::size_t i = m->n_args; i < kMaxEventArgs; ++i) {
    // The exact bit pattern of +0.0: a -0.0 in an unused slot is corruption too.
    std::uint64_t bits = 0;
    std::memcpy(&bits, &m->args[i], sizeof(bits));
    if (bits != 0U) {
      return DecodeStatus::ValueOutOfRange;
    }
  }
  return DecodeStatus::Accepted;
}

DecodeStatus parse_tm_health(Reader* r, TmHealth* m) {
  for (std::size_t i = 0; i < kHealthCounters; ++i) {
    m->counters[i] = r->u32();
  }
  return DecodeStatus::Accepted;
}

DecodeStatus parse_body(Apid apid, Reader* r, std::size_t user, Packet* out) {
  switch (apid) {
    case Apid::Measurement:
      out->body.measurement = Measurement{};
      return parse_measurement(r, user, &out->body.measurement);
    case Apid::Navigation:
      out->body.navigation = Navigation{};
      return parse_navigation(r, &out->body.navigation);
    case Apid::Ephemeris:
      out->body.ephemeris = Ephemeris{};
      return parse_ephemeris(r, &out->body.ephemeris);
    case Apid::AttitudeReference:
      out->body.attitude_reference = AttitudeReference{};
      return parse_attitude_reference(r, &out->body.attitude_reference);
    case Apid::Telecommand:
      out->body.telecommand = Telecommand{};
      return parse_telecommand(r, &out->body.telecommand);
    case Apid::TmAttitude:
      out->body.tm_attitude = TmAttitude{};
      return parse_tm_attitude(r, &out->body.tm_attitude);
    case Apid::TmLos:
      out->body.tm_los = TmLos{};
      return parse_tm_los(r, user, &out->body.tm_los);
    case Apid::TmCalibration:
      out->body.tm_calibration = TmCalibration{};
      return parse_tm_calibration(r, &out->body.tm_calibration);
    case Apid::TmEvent:
      out->body.tm_event = TmEvent{};
      return parse_tm_event(r, &out->body.tm_event);
    case Apid::TmHealth:
      out->body.tm_health = TmHealth{};
      return parse_tm_health(r, &out->body.tm_health);
  }
  return DecodeStatus::UnknownApid;
}

// The time tag every body starts with.
GpsTime* time_slot(Packet* p) {
  switch (p->apid) {
    case Apid::Measurement:
      return &p->body.measurement.time;
    case Apid::Navigation:
      return &p->body.navigation.time;
    case Apid::Ephemeris:
      return &p->body.ephemeris.time;
    case Apid::AttitudeReference:
      return &p->body.attitude_reference.time;
    case Apid::Telecommand:
      return &p->body.telecommand.time;
    case Apid::TmAttitude:
      return &p->body.tm_attitude.time;
    case Apid::TmLos:
      return &p->body.tm_los.time;
    case Apid::TmCalibration:
      return &p->body.tm_calibration.time;
    case Apid::TmEvent:
      return &p->body.tm_event.time;
    case Apid::TmHealth:
      return &p->body.tm_health.time;
  }
  return &p->body.measurement.time;
}

// CRC and fields of a candidate whose header passed (index = APID table index).
DecodeStatus parse_checked(const std::uint8_t* bytes, std::size_t n, std::size_t index,
                           Packet* out) {
  const std::uint16_t crc = crc16(bytes, n - kCrcBytes);
  const auto sent = static_cast<std::uint16_t>((bytes[n - 2] << 8U) | bytes[n - 1]);
  if (crc != sent) {
    return DecodeStatus::CrcMismatch;
  }
  Reader r{bytes, 2};
  const std::uint16_t word1 = r.u16();
  (void)r.u16();  // data length, checked by check_header
  GpsTime t{};
  t.week = r.u16();
  t.tow_ns = r.u64();
  out->apid = kApids[index].apid;
  out->sequence_count = static_cast<std::uint16_t>(word1 & 0x3FFFU);
  const DecodeStatus s = parse_body(out->apid, &r, n - kHeaderBytes - kCrcBytes, out);
  *time_slot(out) = t;
  if (s != DecodeStatus::Accepted) {
    return s;
  }
  return (t.tow_ns < kNanosecondsPerWeek) ? DecodeStatus::Accepted : DecodeStatus::ValueOutOfRange;
}

}  // namespace

GpsTime packet_time(const Packet& p) {
  switch (p.apid) {
    case Apid::Measurement:
      return p.body.measurement.time;
    case Apid::Navigation:
      return p.body.navigation.time;
    case Apid::Ephemeris:
      return p.body.ephemeris.time;
    case Apid::AttitudeReference:
      return p.body.attitude_reference.time;
    case Apid::Telecommand:
      return p.body.telecommand.time;
    case Apid::TmAttitude:
      return p.body.tm_attitude.time;
    case Apid::TmLos:
      return p.body.tm_los.time;
    case Apid::TmCalibration:
      return p.body.tm_calibration.time;
    case Apid::TmEvent:
      return p.body.tm_event.time;
    case Apid::TmHealth:
      return p.body.tm_health.time;
  }
  return GpsTime{};
}

const char* decode_status_name(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::NeedMore:
      return "need-more";
    case DecodeStatus::Accepted:
      return "accepted";
    case DecodeStatus::BadHeader:
      return "bad-header";
    case DecodeStatus::UnknownApid:
      return "unknown-apid";
    case DecodeStatus::BadLength:
      return "bad-length";
    case DecodeStatus::CrcMismatch:
      return "crc-mismatch";
    case DecodeStatus::PrnOutOfRange:
      return "prn-out-of-range";
    case DecodeStatus::DuplicatePrn:
      return "duplicate-prn";
    case DecodeStatus::TooManyChannels:
      return "too-many-channels";
    case DecodeStatus::NotFinite:
      return "not-finite";
    case DecodeStatus::ValueOutOfRange:
      return "value-out-of-range";
    case DecodeStatus::TimeNotIncreasing:
      return "time-not-increasing";
  }
  return "unknown";
}

ApidMask apid_bit(Apid a) {
  return static_cast<ApidMask>(1U << apid_index(a));
}

ApidMask receiver_and_ground_mask() {
  return static_cast<ApidMask>(apid_bit(Apid::Measurement) | apid_bit(Apid::Navigation) |
                               apid_bit(Apid::Ephemeris) | apid_bit(Apid::AttitudeReference) |
                               apid_bit(Apid::Telecommand));
}

ApidMask telemetry_mask() {
  return static_cast<ApidMask>(apid_bit(Apid::TmAttitude) | apid_bit(Apid::TmLos) |
                               apid_bit(Apid::TmCalibration) | apid_bit(Apid::TmEvent) |
                               apid_bit(Apid::TmHealth));
}

ApidMask all_apids_mask() {
  return static_cast<ApidMask>(receiver_and_ground_mask() | telemetry_mask());
}

DecodeStatus parse_packet(const std::uint8_t* bytes, std::size_t n, Packet* out) {
  if (bytes == nullptr || out == nullptr || n < kPrimaryHeaderBytes) {
    return DecodeStatus::BadLength;
  }
  std::size_t total = 0;
  std::size_t index = 0;
  const DecodeStatus h = check_header(bytes, all_apids_mask(), &total, &index);
  if (h != DecodeStatus::Accepted) {
    return h;
  }
  if (total != n) {
    return DecodeStatus::BadLength;
  }
  return parse_checked(bytes, n, index, out);
}

Decoder::Decoder() {
  configure(all_apids_mask());
}

void Decoder::configure(ApidMask accepted) {
  accepted_mask_ = accepted;
  accepted_.fill(0);
  rejected_.fill(0);
  bytes_discarded_ = 0;
  last_rejection_ = DecodeStatus::NeedMore;
  reset();
}

void Decoder::reset() {
  len_ = 0;
  hunting_ = false;
  have_time_.fill(false);
  have_eph_time_.fill(false);
}

std::uint32_t Decoder::accepted(Apid a) const {
  return accepted_[apid_index(a)];
}

std::uint32_t Decoder::accepted_total() const {
  std::uint32_t s = 0;
  for (std::size_t i = 0; i < kApidCount; ++i) {
    s += accepted_[i];
  }
  return s;
}

std::uint32_t Decoder::rejections(DecodeStatus reason) const {
  const std::size_t i = reject_index(reason);
  return i < kRejectReasons ? rejected_[i] : 0U;
}

std::uint32_t Decoder::rejected_total() const {
  std::uint32_t s = 0;
  for (std::size_t i = 0; i < kRejectReasons; ++i) {
    s += rejected_[i];
  }
  return s;
}

void Decoder::drop_front(std::size_t n) {
  if (n >= len_) {
    len_ = 0;
    return;
  }
  std::memmove(buf_.data(), buf_.data() + n, len_ - n);
  len_ -= n;
}

void Decoder::count(DecodeStatus why) {
  const std::size_t i = reject_index(why);
  if (i < kRejectReasons) {
    bump(&rejected_[i]);
    last_rejection_ = why;
  }
}

bool Decoder::time_ok(const Packet& p) {
  const std::size_t a = apid_index(p.apid);
  const GpsTime t = packet_time(p);
  const bool strict = kApids[a].strict_time;
  const GpsTime* last = &last_time_[a];
  bool have = have_time_[a];
  if (p.apid == Apid::Ephemeris) {
    const std::size_t k = static_cast<std::size_t>(p.body.ephemeris.prn) - 1U;  // 1..32 checked
    last = &last_eph_time_[k];
    have = have_eph_time_[k];
  }
  if (!have) {
    return true;
  }
  return strict ? (*last < t) : !(t < *last);
}

void Decoder::record_time(const Packet& p) {
  const std::size_t a = apid_index(p.apid);
  const GpsTime t = packet_time(p);
  if (p.apid == Apid::Ephemeris) {
    const std::size_t k = static_cast<std::size_t>(p.body.ephemeris.prn) - 1U;
    last_eph_time_[k] = t;
    have_eph_time_[k] = true;
  }
  last_time_[a] = t;
  have_time_[a] = true;
}

FeedResult Decoder::feed(const std::uint8_t* data, std::size_t n) {
  if (data == nullptr) {
    n = 0;
  }
  std::size_t used = 0;
  // Each pass consumes input, drops buffered bytes, or returns: the bound
  // below is never reached, it only makes the loop's limit explicit.
  const std::size_t limit = 2U * (n + kMaxPacketBytes) + 2U;
  for (std::size_t pass = 0; pass < limit; ++pass) {
    std::size_t want = kPrimaryHeaderBytes;
    if (len_ >= kPrimaryHeaderBytes) {
      std::size_t total = 0;
      std::size_t index = 0;
      const DecodeStatus h = check_header(buf_.data(), accepted_mask_, &total, &index);
      if (h != DecodeStatus::Accepted) {
        if (!hunting_) {
          count(h);
        }
        hunting_ = true;
        bump(&bytes_discarded_);
        drop_front(1);
        continue;
      }
      if (len_ >= total) {
        const DecodeStatus s = parse_checked(buf_.data(), total, index, &scratch_);
        if (s == DecodeStatus::CrcMismatch) {
          count(s);
          hunting_ = true;
          bump(&bytes_discarded_);
          drop_front(1);
          continue;
        }
        hunting_ = false;  // the CRC passed: the framing is sound
        drop_front(total);
        if (s != DecodeStatus::Accepted) {
          count(s);
          continue;
        }
        if (!time_ok(scratch_)) {
          count(DecodeStatus::TimeNotIncreasing);
          continue;
        }
        record_time(scratch_);
        bump(&accepted_[index]);
        packet_ = scratch_;
        return FeedResult{used, DecodeStatus::Accepted};
      }
      want = total;
    }
    if (used == n) {
      return FeedResult{used, DecodeStatus::NeedMore};
    }
    const std::size_t room = want - len_;
    const std::size_t k = (n - used < room) ? (n - used) : room;
    std::memcpy(buf_.data() + len_, data + used, k);
    len_ += k;
    used += k;
  }
  return FeedResult{used, DecodeStatus::NeedMore};
}

FeedResult Decoder::flush() {
  for (std::size_t pass = 0; pass < kMaxPacketBytes + 2U;
       ++pass) {  // a drop a pass: bounded by the buffer
    const FeedResult r = feed(nullptr, 0);
    if (r.status == DecodeStatus::Accepted || len_ == 0) {
      return r;
    }
    // What is left can never complete: a truncated packet, or a fake header
    // whose length runs past the end. Drop a byte and look again behind it.
    if (!hunting_) {
      count(DecodeStatus::BadLength);
    }
    hunting_ = true;
    bump(&bytes_discarded_);
    drop_front(1);
  }
  return FeedResult{0, DecodeStatus::NeedMore};
}

void fill_health_counters(const Decoder& d, TmHealth* h) {
  auto at = [h](HealthCounter c) -> std::uint32_t& {
    return h->counters[static_cast<std::size_t>(c)];
  };
  at(HealthCounter::AcceptedMeasurement) = d.accepted(Apid::Measurement);
  at(HealthCounter::AcceptedNavigation) = d.accepted(Apid::Navigation);
  at(HealthCounter::AcceptedEphemeris) = d.accepted(Apid::Ephemeris);
  at(HealthCounter::AcceptedAttitudeReference) = d.accepted(Apid::AttitudeReference);
  at(HealthCounter::AcceptedTelecommand) = d.accepted(Apid::Telecommand);
  at(HealthCounter::RejectedHeader) = d.rejections(DecodeStatus::BadHeader);
  at(HealthCounter::RejectedUnknownApid) = d.rejections(DecodeStatus::UnknownApid);
  at(HealthCounter::RejectedLength) = d.rejections(DecodeStatus::BadLength);
  at(HealthCounter::RejectedCrc) = d.rejections(DecodeStatus::CrcMismatch);
  std::uint64_t field = 0;
  const DecodeStatus reasons[] = {DecodeStatus::PrnOutOfRange, DecodeStatus::DuplicatePrn,
                                  DecodeStatus::TooManyChannels, DecodeStatus::NotFinite,
                                  DecodeStatus::ValueOutOfRange};
  for (const DecodeStatus r : reasons) {
    field += d.rejections(r);
  }
  at(HealthCounter::RejectedField) =
      field > 0xFFFFFFFFU ? 0xFFFFFFFFU : static_cast<std::uint32_t>(field);
  at(HealthCounter::RejectedTime) = d.rejections(DecodeStatus::TimeNotIncreasing);
  at(HealthCounter::BytesDiscarded) = d.bytes_discarded();
}

}  // namespace gpsatt::hal
