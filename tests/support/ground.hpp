// The ground's view of a downlink in a test: every packet the ground
// decoder (hal::kGroundChecks, library gpsatt_hal_tm) accepts.
#pragma once

#include "hal/decoder.hpp"
#include "hal/events.hpp"
#include "hal/tm_checks.hpp"

#include <cstddef>
#include <cstdint>

namespace gpsatt::test {

// Decodes bytes[0, n) from scratch with *dec (static storage: a decoder is
// large) and calls f(packet) for each accepted packet, in order. Returns
// the number of packets.
template <typename F>
std::size_t for_each_tm_packet(hal::Decoder* dec, const std::uint8_t* bytes, std::size_t n, F f) {
  dec->configure(hal::telemetry_mask(), hal::kGroundChecks);
  std::size_t off = 0;
  std::size_t packets = 0;
  for (std::size_t guard = 0; guard <= n; ++guard) {  // a packet or the end each pass
    const hal::FeedResult r = dec->feed(bytes + off, n - off);
    off += r.consumed;
    if (r.status != hal::DecodeStatus::Accepted) {
      break;
    }
    ++packets;
    f(dec->packet());
  }
  return packets;
}

// The TM_EVENT packets of one id in bytes[0, n); *last (if not null) gets
// the latest.
inline int events_in(hal::Decoder* dec, const std::uint8_t* bytes, std::size_t n, hal::EventId id,
                     hal::TmEvent* last) {
  int count = 0;
  (void)for_each_tm_packet(dec, bytes, n, [&](const hal::Packet& p) {
    if (p.apid == hal::Apid::TmEvent && p.body.tm_event.id == static_cast<std::uint16_t>(id)) {
      ++count;
      if (last != nullptr) {
        *last = p.body.tm_event;
      }
    }
  });
  return count;
}

}  // namespace gpsatt::test
