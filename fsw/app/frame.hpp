// What one major frame computes, kept for telemetry and tests.
#pragma once

#include "fsw/attitude/attitude.hpp"
#include "fsw/core/capacities.hpp"
#include "fsw/core/types.hpp"
#include "fsw/ephemeris/gps_time.hpp"
#include "fsw/los/los.hpp"
#include "hal/packets.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace gpsatt::app {

struct ChannelData {
  std::uint8_t prn = 0;
  bool usable = false;  // reference and raw LOS both computed
  los::LosReject reject = los::LosReject::None;
  Vec3 ref = Vec3::UnitZ();  // reference LOS s, inertial, unit
  Vec3 raw = Vec3::UnitZ();  // body LOS from the raw single differences, unit
  std::array<double, cap::kBaselines> sd_cycles{};  // the channel's single differences
  bool cal_valid = false;
  Vec3 cal = Vec3::UnitZ();  // calibrated body LOS, unit
};

struct FrameData {
  hal::GpsTime time{};     // the measurement's time tag
  ephemeris::GpsTime t{};  // the same as week + seconds of week
  std::size_t n_channels = 0;
  std::array<ChannelData, cap::kMaxChannels> channels{};
  std::size_t n_usable = 0;
  bool raw_valid = false;
  attitude::AttitudeSolution raw{};
  bool cal_valid = false;
  attitude::AttitudeSolution cal{};
  bool have_reference = false;  // an ATTITUDE_REFERENCE for this epoch
  Quat reference = Quat::Identity();

  // Back to the defaults in place (a FrameData temporary would be a 2 KiB
  // stack object).
  void reset() {
    time = hal::GpsTime{};
    t = ephemeris::GpsTime{};
    n_channels = 0;
    for (ChannelData& c : channels) {
      c = ChannelData{};
    }
    n_usable = 0;
    raw_valid = false;
    raw = attitude::AttitudeSolution{};
    cal_valid = false;
    cal = attitude::AttitudeSolution{};
    have_reference = false;
    reference = Quat::Identity();
  }
};

}  // namespace gpsatt::app
