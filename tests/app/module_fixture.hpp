// The flight-module tests' one module and its links (static storage: the
// module is 391 KiB, and one of it is all a target's RAM needs to hold).
#pragma once

#include "fsw/app/flight_module.hpp"
#include "hal/events.hpp"
#include "hal/packets.hpp"
#include "tests/support/fake_links.hpp"

#include <cstdint>

namespace gpsatt::test {

using ModuleLink = BufferLink<16384>;

app::FlightModule& flight_module();
ModuleLink& uplink();
ModuleLink& downlink();

// Empty links, the default parameter table, the module initialised on them
// with no tick source (timings 0). False if configure() or init() refused.
[[nodiscard]] bool start_module();

// The module rebuilt in place, as at power-on: never configured, never
// initialised (the links untouched).
void reset_module();

// Steps the module to the end of the uplink and finishes; false if the
// uplink did not end within 1000 steps.
[[nodiscard]] bool run_to_end();

// The same for any module: at most max_steps steps.
inline bool step_to_end(app::FlightModule* m, int max_steps) {
  for (int i = 0; i < max_steps; ++i) {
    if (m->step().end_of_stream) {
      (void)m->finish();
      return true;
    }
  }
  return false;
}

// GPS time `seconds` into week 1134.
hal::GpsTime at(std::uint64_t seconds);

// A MEASUREMENT at `seconds`: PRNs 1 and 2, each channel with `flags`,
// C/N0 45 dB-Hz and single differences (0.5, 0.5, 1.0) cycles.
hal::Measurement measurement_at(std::uint64_t seconds, std::uint8_t flags);

// The events of one id the ground decodes from the downlink; *last (if not
// null) gets the latest.
int downlink_events(hal::EventId id, hal::TmEvent* last);

}  // namespace gpsatt::test
