// Fault detection, isolation and recovery of the channels (issue 11 item 2;
// docs/faults.md "FDIR"), run by the raw_attitude stage before Wahba:
//   - the rigid-array test: a three-baseline LOS's redundant degree of
//     freedom (los::LosEstimate::residual_m) against the single-difference
//     noise, chi-square with 1 degree of freedom;
//   - the leave-one-out test: each channel's single differences against
//     those predicted from the attitude of the other channels (its
//     reference LOS through that attitude, onto its baselines),
//     chi-square with as many degrees of freedom as baselines; the worst
//     channel over its threshold is excluded and the test repeated (at most
//     kMaxChannels times), while three or more channels are left;
//   - a common baseline: when two or more channels fail the rigid-array
//     test, the baseline whose removal from every channel leaves the most
//     channels consistent (and more than without) is held out on all of
//     them (a line-bias step) until every channel's residual on it passes;
//   - a small step common to every channel on one baseline: the sum of
//     the channels' residuals on it against the attitude from their other
//     two baselines, chi-square with 1 degree of freedom; the epoch is
//     suspect (kept out of the window), no baseline held out (which one
//     stepped is barely observable: docs/faults.md "FDIR" 3c);
//   - cycle slips: a baseline the receiver says slipped (format 1: slip
//     count, lost-lock bit) or whose residual jumped since the previous
//     epoch while the channel was consistent is held out (`suspect`) until
//     its residual against the attitude of the consistent channels passes
//     the 1-degree test again: recovery without a telecommand.
// Thresholds: the chi-square quantiles at fdir.false_alarm for the noise
// fdir.sd_sigma_cycles of the parameter table. Pure data in, data out; the
// caller keeps the history and the counters.
#pragma once

#include "fsw/app/counters.hpp"
#include "fsw/app/frame.hpp"
#include "fsw/core/capacities.hpp"
#include "fsw/core/status.hpp"
#include "fsw/los/los.hpp"
#include "fsw/telemetry/telemetry.hpp"
#include "hal/packets.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace gpsatt::app {

// The thresholds of one parameter table (make_fdir_thresholds).
struct FdirThresholds {
  bool enabled = false;       // fdir.false_alarm = 0: no test (every channel passes)
  double sigma_cycles = 0.0;  // single-difference error, 1 sigma, cycles
  // chi2[d]: the chi-square quantile with d degrees of freedom at the false
  // alarm probability (d = 1..3; chi2[0] unused).
  std::array<double, cap::kBaselines + 1> chi2{};
};

// The upper quantile of the chi-square distribution with dof = 1..3 degrees
// of freedom: x with P(X > x) = p, p in (0, 0.5]. Bisection (bounded).
[[nodiscard]] double chi2_upper_quantile(std::size_t dof, double p);

// P(X > x) for X chi-square with dof = 1..3 degrees of freedom, x >= 0.
[[nodiscard]] double chi2_survival(std::size_t dof, double x);

// From the table's two rows: InvalidArgument (and *out unchanged) unless
// false_alarm is 0 (off) or in (0, 0.5] and sigma_cycles > 0, both finite.
[[nodiscard]] Status make_fdir_thresholds(double false_alarm, double sigma_cycles,
                                          FdirThresholds* out);

// Per PRN, what the epochs before this one left.
struct FdirHistory {
  std::uint32_t epochs = 0;  // epochs screened
  // `epochs` when the PRN last had residuals against an attitude, and
  // whether it was consistent then (the epoch-to-epoch test needs both).
  std::array<std::uint32_t, cap::kMaxPrn + 1> seen{};
  std::array<std::uint8_t, cap::kMaxPrn + 1> consistent{};
  std::array<std::array<double, cap::kBaselines>, cap::kMaxPrn + 1> residual{};  // cycles
  std::array<std::array<double, cap::kBaselines>, cap::kMaxPrn + 1> variance{};  // theirs, cycles^2
  std::array<los::BaselineMask, cap::kMaxPrn + 1> measured{};  // the baselines of `residual`

  // Back to no epoch, in place (a temporary would be a 2 KiB stack object).
  void reset();
  std::array<los::BaselineMask, cap::kMaxPrn + 1> suspect{};  // held out until consistent
  los::BaselineMask common = 0;  // held out on every channel (a line-bias step)
};

// What the screening says of the epoch.
struct FdirOutcome {
  std::size_t consistent = 0;  // channels left Usable
  // A suspect attitude: the screening excluded a channel and left fewer
  // than three, which cannot be cross-checked; the epoch must not train.
  bool suspect = false;
};

// What the screening reads and keeps: the array, the thresholds, the
// history, the counters and the telemetry for its events. (One argument:
// a call with more than six pushes the rest, a dynamic stack frame.)
struct FdirContext {
  const los::LosGeometry& geometry;
  const FdirThresholds& thresholds;
  FdirHistory* history;
  FdirCounters* counters;
  telemetry::Telemetry* tm;
};

// Screens the Usable channels of the epoch (states Usable -> Excluded; a
// channel whose held-out baselines leave two may stay Usable on those),
// updates the history and counts; raises ChannelInconsistent,
// CycleSlipDetected, BaselinesRestored and ArrayStepDetected. With fewer
// than three Usable channels no leave-one-out test runs (the rigid-array
// test and the held-out baselines still apply).
void screen_channels(const FdirContext& fdir, const hal::GpsTime& t, ChannelSet* channels,
                     FdirOutcome* out);

}  // namespace gpsatt::app
