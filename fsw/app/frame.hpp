// What one major frame computes: each stage's output (fsw/app/stages.hpp).
// The pipeline (pipeline.cpp) gives each stage the parts it reads (const) and
// the part it writes (a pointer); nothing else carries data between stages.
// The record lives in the flight module's static storage, not on the stack:
// at about 2 KiB it would break the stack budget of a frame.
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

// Why an epoch gave no raw attitude; exactly one reason an unusable epoch
// (counted once, one event: pipeline.cpp).
enum class EpochUse : std::uint8_t {
  Usable = 0,       // a raw attitude was solved
  NoInertialEpoch,  // before SET_INERTIAL_EPOCH: no reference LOS can be formed
  NoNavigation,     // no receiver position fresh enough
  NoSolution,       // fewer than min_channels LOS, or a degenerate geometry
};
constexpr std::size_t kEpochUses = 4;

// The epoch as measure found it.
struct EpochData {
  hal::GpsTime time{};          // the measurement's time tag
  ephemeris::GpsTime t{};       // the same as week + seconds of week
  bool have_reference = false;  // an ATTITUDE_REFERENCE for this epoch
  Quat reference = Quat::Identity();
  double navigation_age_s = 0.0;  // |epoch - the receiver position's time|, s (0 if none)
};

// A channel's progress through the stages; a stage works on the channels its
// predecessor left Ready and moves each on or out.
enum class ChannelState : std::uint8_t {
  Empty = 0,    // beyond the measurement's channel count
  NotTracking,  // measure: not tracking (fewer than two usable baselines), or unresolved
  NoEphemeris,  // measure: no usable broadcast set for the PRN
  NoReference,  // measure: no reference LOS (degenerate user-satellite geometry)
  Ready,        // measure: reference LOS and single differences, awaiting the LOS stage
  LosRejected,  // los: eq. 3.9 refused the single differences (reason in `reject`)
  Usable,       // los: body LOS computed; used by the attitude stages
  Excluded,  // raw_attitude (FDIR, fdir.hpp): inconsistent, or its held-out baselines leave too few
};

struct ChannelData {
  std::uint8_t prn = 0;
  ChannelState state = ChannelState::Empty;
  // measure
  Vec3 ref = Vec3::UnitZ();                          // reference LOS s, inertial, unit
  std::array<double, cap::kBaselines> sd_cycles{};   // the channel's single differences
  los::BaselineMask baselines = los::kAllBaselines;  // those used (format 1, FDIR may drop one)
  los::BaselineMask tracked = los::kAllBaselines;    // measure's usable ones (FDIR tests them all)
  los::BaselineMask slipped = 0;  // format 1: a slip reported this epoch (count moved, lost lock)
  // los
  los::LosReject reject = los::LosReject::None;
  Vec3 raw = Vec3::UnitZ();  // body LOS from the raw single differences, unit
  double residual_m = 0.0;   // the three-baseline LOS's redundancy residual, m (0 for two)
  // correct
  bool cal_valid = false;
  Vec3 cal = Vec3::UnitZ();  // calibrated body LOS, unit

  bool usable() const { return state == ChannelState::Usable; }
};

struct ChannelSet {
  std::size_t n = 0;  // channels of the measurement (<= kMaxChannels)
  std::array<ChannelData, cap::kMaxChannels> channel{};
  std::size_t n_usable = 0;  // channels in state Usable
};

// An attitude stage's result.
struct Solution {
  bool valid = false;
  std::size_t n_los = 0;  // LOS given to Wahba's problem
  attitude::AttitudeSolution attitude{};
};

struct FrameData {
  EpochData epoch{};      // measure
  ChannelSet channels{};  // measure, los, correct
  EpochUse use = EpochUse::Usable;
  bool suspect = false;  // raw_attitude (FDIR): a channel excluded, too few left to cross-check
  Solution raw{};        // raw_attitude
  Solution cal{};        // correct

  // Back to the defaults in place (a FrameData temporary would be a 2 KiB
  // stack object).
  void reset() {
    epoch = EpochData{};
    channels.n = 0;
    for (ChannelData& c : channels.channel) {
      c = ChannelData{};
    }
    channels.n_usable = 0;
    use = EpochUse::Usable;
    suspect = false;
    raw = Solution{};
    cal = Solution{};
  }
};

}  // namespace gpsatt::app
