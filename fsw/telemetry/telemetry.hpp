// Telemetry: the flight module's packets to the ground (hal/ICD.md section 5).
//
// Encodes each TM packet with the HAL codec into a member buffer and writes it
// to the telemetry link. Sequence counts are kept per APID. Events are
// throttled: at most kMaxEventsPerIdPerFrame of one id in a frame, the rest
// counted as suppressed (a flood of identical warnings helps nobody and would
// crowd the link).
#pragma once

#include "fsw/core/status.hpp"
#include "hal/codec.hpp"
#include "hal/events.hpp"
#include "hal/link.hpp"
#include "hal/packets.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace gpsatt::telemetry {

constexpr std::size_t kMaxEventIds = 32;  // ids 0..31 (hal/events.hpp)
constexpr std::uint8_t kMaxEventsPerIdPerFrame = 4;

struct TelemetryCounters {
  std::uint32_t packets_sent = 0;
  std::uint32_t encode_failures = 0;  // a packet the codec refused (a programming error)
  std::uint32_t write_failures = 0;   // the link refused the bytes
  std::uint32_t events_sent = 0;
  std::uint32_t events_suppressed = 0;  // throttled
};

class Telemetry {
 public:
  // The link may be null: packets are then counted as write failures.
  void init(hal::Link* link);

  // Starts a frame: resets the event throttle.
  void begin_frame();

  Status send(const hal::TmAttitude& p);
  Status send(const hal::TmLos& p);
  Status send(const hal::TmCalibration& p);
  Status send(const hal::TmHealth& p);

  // Raises an event with up to four numeric arguments.
  Status event(const hal::GpsTime& t, hal::EventId id, hal::Severity severity,
               std::uint8_t n_args = 0, double a0 = 0.0, double a1 = 0.0, double a2 = 0.0,
               double a3 = 0.0);

  const TelemetryCounters& counters() const { return counters_; }

 private:
  template <typename P>
  Status send_packet(const P& p, hal::Apid apid);

  hal::Link* link_ = nullptr;
  std::array<std::uint16_t, hal::kApidCount> sequence_{};
  std::array<std::uint8_t, kMaxEventIds> events_this_frame_{};
  std::array<std::uint8_t, hal::kMaxPacketBytes> buffer_{};
  TelemetryCounters counters_{};
};

}  // namespace gpsatt::telemetry
