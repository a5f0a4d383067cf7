#include "tests/app/module_fixture.hpp"

#include "hal/decoder.hpp"
#include "tests/support/ground.hpp"

#include <new>

namespace gpsatt::test {
namespace {

app::FlightModule g_module;
ModuleLink g_up;
ModuleLink g_down;
hal::Decoder g_ground;  // the ground's decoder of the downlink

}  // namespace

app::FlightModule& flight_module() {
  return g_module;
}
ModuleLink& uplink() {
  return g_up;
}
ModuleLink& downlink() {
  return g_down;
}

bool start_module() {
  g_up = ModuleLink{};
  g_down = ModuleLink{};
  param::Id bad = param::Id::None;
  return g_module.configure(app::Params{}, &bad) == Status::Ok &&
         g_module.init(&g_up, &g_down, nullptr, nullptr) == Status::Ok;
}

void reset_module() {
  g_module.~FlightModule();
  new (&g_module) app::FlightModule();  // placement: no heap (the module has no const members)
}

bool run_to_end() {
  return step_to_end(&g_module, 1000);
}

hal::GpsTime at(std::uint64_t seconds) {
  return {1134, seconds * 1000000000ULL};
}

hal::Measurement measurement_at(std::uint64_t seconds, std::uint8_t flags) {
  hal::Measurement m;
  m.time = at(seconds);
  m.n_channels = 2;
  for (std::uint8_t c = 0; c < 2; ++c) {
    m.channels[c].prn = static_cast<std::uint8_t>(c + 1);
    m.channels[c].flags = flags;
    m.channels[c].cn0_dbhz = {45.0, 45.0, 45.0, 45.0};
    m.channels[c].sd_cycles = {0.5, 0.5, 1.0};
  }
  return m;
}

int downlink_events(hal::EventId id, hal::TmEvent* last) {
  return events_in(&g_ground, g_down.bytes.data(), g_down.size, id, last);
}

}  // namespace gpsatt::test
