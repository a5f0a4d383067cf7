#include "fsw/telemetry/telemetry.hpp"

namespace gpsatt::telemetry {

void Telemetry::init(hal::Link* link) {
  link_ = link;
  sequence_.fill(0);
  events_this_frame_.fill(0);
  counters_ = TelemetryCounters{};
}

void Telemetry::begin_frame() {
  events_this_frame_.fill(0);
}

template <typename P>
Status Telemetry::send_packet(const P& p, hal::Apid apid) {
  const std::size_t index = hal::apid_index(apid);
  const hal::EncodeResult enc = hal::encode(p, sequence_[index], buffer_.data(), buffer_.size());
  if (!enc.ok()) {
    ++counters_.encode_failures;
    return Status::InvalidArgument;
  }
  sequence_[index] = static_cast<std::uint16_t>((sequence_[index] + 1U) & 0x3FFFU);
  if (link_ == nullptr) {
    ++counters_.write_failures;
    return Status::NotReady;
  }
  const hal::IoResult io = link_->write(buffer_.data(), enc.size);
  if (!io.ok()) {
    ++counters_.write_failures;
    return Status::Rejected;
  }
  ++counters_.packets_sent;
  return Status::Ok;
}

Status Telemetry::send(const hal::TmAttitude& p) {
  return send_packet(p, hal::Apid::TmAttitude);
}
Status Telemetry::send(const hal::TmLos& p) {
  return send_packet(p, hal::Apid::TmLos);
}
Status Telemetry::send(const hal::TmCalibration& p) {
  return send_packet(p, hal::Apid::TmCalibration);
}
Status Telemetry::send(const hal::TmHealth& p) {
  return send_packet(p, hal::Apid::TmHealth);
}

Status Telemetry::event(const hal::GpsTime& t, hal::EventId id, hal::Severity severity,
                        std::uint8_t n_args, double a0, double a1, double a2, double a3) {
  const auto raw = static_cast<std::size_t>(id);
  if (raw < kMaxEventIds) {
    if (events_this_frame_[raw] >= kMaxEventsPerIdPerFrame) {
      ++counters_.events_suppressed;
      return Status::Ok;
    }
    ++events_this_frame_[raw];
  }
  hal::TmEvent e;
  e.time = t;
  e.id = static_cast<std::uint16_t>(id);
  e.severity = static_cast<std::uint8_t>(severity);
  e.n_args = n_args > hal::kMaxEventArgs ? static_cast<std::uint8_t>(hal::kMaxEventArgs) : n_args;
  e.args = {a0, a1, a2, a3};
  for (std::size_t i = e.n_args; i < hal::kMaxEventArgs; ++i) {
    e.args[i] = 0.0;
  }
  const Status s = send_packet(e, hal::Apid::TmEvent);
  if (ok(s)) {
    ++counters_.events_sent;
  }
  return s;
}

}  // namespace gpsatt::telemetry
