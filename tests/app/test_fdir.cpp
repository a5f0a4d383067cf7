// The channel FDIR (fsw/app/fdir.hpp) on scripted epochs: the chi-square
// thresholds, a consistent epoch passes whole, a wrong integer or a slip is
// isolated to its channel, a slip (counted or not) holds its baseline out
// until the channel is consistent again, an exclusion that leaves fewer
// than three channels makes the epoch suspect, fewer than two consistent
// channels write no slip history, a common step on one baseline keeps the
// epoch out of the window, and FDIR off changes nothing.
#include "fsw/app/fdir.hpp"
#include "fsw/app/stages.hpp"
#include "fsw/core/constants.hpp"
#include "hal/events.hpp"
#include "tests/support/fake_links.hpp"

#include <cmath>
#include <cstddef>

#include "CppUTest/TestHarness.h"

namespace app = gpsatt::app;
namespace los = gpsatt::los;
namespace hal = gpsatt::hal;
using gpsatt::Status;
using gpsatt::Vec3;

namespace {

constexpr double kLambda = gpsatt::constants::kL1Wavelength;

// Body LOS of the scripted sky (the attitude is the identity: ref = body).
const double kSky[][3] = {{0.1, 0.2, 0.97},   {0.6, -0.3, 0.74}, {-0.5, 0.4, 0.77},
                          {-0.3, -0.6, 0.74}, {0.7, 0.5, 0.5},   {-0.8, -0.1, 0.59}};
constexpr std::size_t kSkyN = sizeof(kSky) / sizeof(kSky[0]);

struct Rig {
  los::LosGeometry g;
  app::FdirThresholds th;
  app::FdirHistory h;
  app::FdirCounters counters;
  app::ChannelSet set;
  los::BaselineMask slip0 = 0;  // a slip the receiver reports on channel 0 (format 1)
  const double (*sky)[3] = kSky;  // the channels' directions
  gpsatt::test::BufferLink<1 << 16> link;
  gpsatt::telemetry::Telemetry tm;

  Rig() {
    los::ArrayParams a;
    a.baselines_m = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)};
    CHECK(los::make_geometry(a, &g) == Status::Ok);
    CHECK(app::make_fdir_thresholds(1e-6, 0.03, &th) == Status::Ok);
    tm.init(&link);
  }

  // One epoch of n channels of the sky, `offset[c][k]` cycles added to sd_k
  // of channel c, then the los stage and the screening.
  app::FdirOutcome epoch(std::size_t n, const double (*offset)[3]) {
    set = app::ChannelSet{};
    set.n = n;
    for (std::size_t c = 0; c < n; ++c) {
      app::ChannelData& ch = set.channel[c];
      ch.prn = static_cast<std::uint8_t>(c + 1);
      ch.ref = Vec3(sky[c][0], sky[c][1], sky[c][2]).normalized();
      for (std::size_t k = 0; k < 3; ++k) {
        const auto row = static_cast<Eigen::Index>(k);
        const double path = g.design(row, 0) * ch.ref.x() + g.design(row, 1) * ch.ref.y();
        ch.sd_cycles[k] = path / kLambda + (offset != nullptr ? offset[c][k] : 0.0);
      }
      ch.state = app::ChannelState::Ready;
    }
    // As measure does: a reported slip leaves its baselines out of this epoch.
    set.channel[0].slipped = slip0;
    set.channel[0].baselines = static_cast<los::BaselineMask>(los::kAllBaselines & ~slip0);
    set.channel[0].tracked = set.channel[0].baselines;
    los::LosCounters lc;
    app::compute_los(g, &set, &lc);
    app::FdirOutcome out;
    tm.begin_frame();
    const app::FdirContext fdir{g, th, &h, &counters, &tm};
    app::screen_channels(fdir, hal::GpsTime{1134, 0}, &set, &out);
    return out;
  }

  int usable() const {
    int n = 0;
    for (std::size_t c = 0; c < set.n; ++c) {
      n += set.channel[c].usable() ? 1 : 0;
    }
    return n;
  }
};

}  // namespace

TEST_GROUP(Fdir){};

TEST(Fdir, ChiSquareQuantilesAreTheTabulatedOnes) {
  DOUBLES_EQUAL(3.841459, app::chi2_upper_quantile(1, 0.05), 1e-5);
  DOUBLES_EQUAL(-2.0 * std::log(1e-6), app::chi2_upper_quantile(2, 1e-6), 1e-9);
  DOUBLES_EQUAL(11.344867, app::chi2_upper_quantile(3, 0.01), 1e-5);
  DOUBLES_EQUAL(23.928127, app::chi2_upper_quantile(1, 1e-6), 1e-5);
  DOUBLES_EQUAL(30.664, app::chi2_upper_quantile(3, 1e-6), 1e-3);
  DOUBLES_EQUAL(1e-6, app::chi2_survival(3, app::chi2_upper_quantile(3, 1e-6)), 1e-12);
  DOUBLES_EQUAL(1.0, app::chi2_survival(1, 0.0), 0.0);
}

TEST(Fdir, ThresholdsRefuseABadTable) {
  app::FdirThresholds th;
  CHECK(app::make_fdir_thresholds(-1e-6, 0.03, &th) == Status::InvalidArgument);
  CHECK(app::make_fdir_thresholds(0.6, 0.03, &th) == Status::InvalidArgument);
  CHECK(app::make_fdir_thresholds(1e-6, 0.0, &th) == Status::InvalidArgument);
  CHECK(app::make_fdir_thresholds(NAN, 0.03, &th) == Status::InvalidArgument);
  CHECK(app::make_fdir_thresholds(1e-6, 0.03, nullptr) == Status::InvalidArgument);
  CHECK(app::make_fdir_thresholds(0.0, 0.03, &th) == Status::Ok);
  CHECK_FALSE(th.enabled);
}

TEST(Fdir, AConsistentEpochPassesWhole) {
  Rig r;
  const app::FdirOutcome o = r.epoch(kSkyN, nullptr);
  CHECK_FALSE(o.suspect);
  LONGS_EQUAL(kSkyN, o.consistent);
  LONGS_EQUAL(kSkyN, r.usable());
  LONGS_EQUAL(0, r.counters.array_failures + r.counters.leave_one_out_failures);
}

TEST(Fdir, NoiseAtTheModelLevelPassesWhole) {
  Rig r;
  double off[kSkyN][3];
  for (std::size_t c = 0; c < kSkyN; ++c) {
    for (std::size_t k = 0; k < 3; ++k) {
      off[c][k] = 0.03 * ((c * 3 + k) % 2 == 0 ? 1.0 : -1.0);  // one sigma each
    }
  }
  const app::FdirOutcome o = r.epoch(kSkyN, off);
  CHECK_FALSE(o.suspect);
  LONGS_EQUAL(kSkyN, r.usable());
}

// A step of a tenth of a cycle on one baseline of every channel (a
// line-bias step): under every channel's own test, but their sum is not;
// the epoch is suspect (none of its samples trains), every channel stays
// usable on all its baselines, and the next epoch without it trains again.
TEST(Fdir, AStepOnOneBaselineOfEveryChannelKeepsTheEpochOutOfTheWindow) {
  for (std::size_t k = 0; k < 3; ++k) {
    Rig r;
    double off[kSkyN][3] = {};
    for (std::size_t c = 0; c < kSkyN; ++c) {
      off[c][k] = 0.1;
    }
    CHECK_FALSE(r.epoch(kSkyN, nullptr).suspect);
    const app::FdirOutcome o = r.epoch(kSkyN, off);
    CHECK_TRUE(o.suspect);
    LONGS_EQUAL(kSkyN, o.consistent);
    LONGS_EQUAL(kSkyN, r.usable());
    for (std::size_t c = 0; c < kSkyN; ++c) {
      LONGS_EQUAL(los::kAllBaselines, r.set.channel[c].baselines);
    }
    LONGS_EQUAL(0, r.counters.array_failures + r.counters.leave_one_out_failures +
                       r.counters.slips_detected + r.counters.common_faults);
    LONGS_EQUAL(1, r.counters.array_steps);
    LONGS_EQUAL(0, r.counters.epochs_suspect);  // that one counts exclusions
    CHECK_FALSE(r.epoch(kSkyN, nullptr).suspect);
    LONGS_EQUAL(1, r.counters.array_steps);
  }
}

// A common step of one sigma is within the noise of the sum: not a step.
TEST(Fdir, ACommonStepOfOneSigmaIsNoStep) {
  Rig r;
  double off[kSkyN][3] = {};
  for (std::size_t c = 0; c < kSkyN; ++c) {
    off[c][1] = 0.03;
  }
  CHECK_FALSE(r.epoch(kSkyN, off).suspect);
  LONGS_EQUAL(0, r.counters.array_steps);
}

// A line-bias step while a channel flies on two baselines (a slip the
// receiver reports on its baseline 3): the three-baseline channels all
// fail the rigid-array test, the two-baseline one is taken as it is, and
// the stepped baseline is held out on every channel.
TEST(Fdir, ACommonFaultWithATwoBaselineChannelHoldsOutTheSteppedBaseline) {
  Rig r;
  r.slip0 = 0x04;
  double off[kSkyN][3] = {};
  for (std::size_t c = 0; c < kSkyN; ++c) {
    off[c][0] = 0.5;
  }
  (void)r.epoch(kSkyN, off);
  LONGS_EQUAL(1, r.counters.common_faults);
  LONGS_EQUAL(0x01, r.h.common);
  for (std::size_t c = 1; c < kSkyN; ++c) {
    CHECK(r.set.channel[c].usable());
    LONGS_EQUAL(0x06, r.set.channel[c].baselines);
  }
}

// Two channels failing the rigid-array test on different pairs of
// baselines: no baseline held out on all leaves more channels consistent,
// so none is (both stay excluded).
TEST(Fdir, TwoChannelsBadOnDifferentBaselinesAreNoCommonFault) {
  Rig r;
  const double off[kSkyN][3] = {{0.0, 0.0, 0.0}, {0.5, 0.3, 0.0}, {0.0, 0.5, -0.4}};
  const app::FdirOutcome o = r.epoch(kSkyN, off);
  CHECK_FALSE(o.suspect);
  LONGS_EQUAL(2, r.counters.array_failures);
  LONGS_EQUAL(0, r.counters.common_faults);
  LONGS_EQUAL(0, r.h.common);
  LONGS_EQUAL(kSkyN - 2, r.usable());
}

// Three channels, two of them in one direction: a channel whose others are
// collinear is not tested (no attitude from them), the rest are, and the
// epoch passes whole.
TEST(Fdir, AChannelWhoseOthersAreCollinearIsNotTestedAlone) {
  const double sky[][3] = {{0.1, 0.2, 0.97}, {0.6, -0.3, 0.74}, {0.6, -0.3, 0.74}};
  Rig r;
  r.sky = sky;
  const app::FdirOutcome o = r.epoch(3, nullptr);
  CHECK_FALSE(o.suspect);
  LONGS_EQUAL(3, o.consistent);
  LONGS_EQUAL(0, r.counters.leave_one_out_failures + r.counters.slips_detected);
  double off[3][3] = {};
  off[0][1] = 0.5;  // channel 0 wrong: untestable alone, but the rigid array sees it
  (void)r.epoch(3, off);
  CHECK(r.set.channel[0].state == app::ChannelState::Excluded);
  LONGS_EQUAL(1, r.counters.array_failures);
}

// Two channels, one on two baselines (its third reported slipped every
// epoch): a jump on one of its two is a slip by the epoch-to-epoch test
// (no leave-one-out test with two channels), and a channel left with one
// baseline has no LOS: excluded, the epoch suspect.
TEST(Fdir, ATwoBaselineChannelThatSlipsAgainIsExcluded) {
  Rig r;
  r.slip0 = 0x04;
  CHECK_FALSE(r.epoch(2, nullptr).suspect);
  LONGS_EQUAL(2, r.usable());
  double off[2][3] = {};
  off[0][0] = 1.0;
  const app::FdirOutcome o = r.epoch(2, off);
  CHECK(r.set.channel[0].state == app::ChannelState::Excluded);
  // With two LOS the attitude takes the jump of baseline 1 up and it shows
  // on baseline 2: that one is held out (with the reported 3), which leaves
  // one baseline. A slip is not always put on its own baseline with two LOS.
  LONGS_EQUAL(0x06, r.h.suspect[1]);
  CHECK(r.counters.slips_detected >= 1);
  CHECK_TRUE(o.suspect);
  LONGS_EQUAL(1, o.consistent);
}

TEST(Fdir, AWrongIntegerIsIsolatedToItsChannel) {
  Rig r;
  double off[kSkyN][3] = {};
  off[2][0] = 1.0;  // baseline 1 of the third channel one cycle off
  (void)r.epoch(kSkyN, nullptr);
  const app::FdirOutcome o = r.epoch(kSkyN, off);
  CHECK_FALSE(o.suspect);
  LONGS_EQUAL(kSkyN - 1, r.usable());
  CHECK(r.set.channel[2].state == app::ChannelState::Excluded);
  LONGS_EQUAL(1, r.counters.array_failures);
  // The jump from the consistent epoch before: baseline 1 held out.
  LONGS_EQUAL(1, r.counters.slips_detected);
  LONGS_EQUAL(0x01, r.h.suspect[3]);
}

TEST(Fdir, ALeaveOneOutFailureOnTwoBaselinesIsIsolated) {
  Rig r;
  // A half cycle on both baselines of a channel keeps the rigid-array
  // residual (1, 1, -1)/sqrt(3) at zero when baseline 3 moves by their sum.
  double off[kSkyN][3] = {};
  off[0][0] = 0.5;
  off[0][1] = 0.5;
  off[0][2] = 1.0;
  const app::FdirOutcome o = r.epoch(kSkyN, off);
  CHECK_FALSE(o.suspect);
  LONGS_EQUAL(0, r.counters.array_failures);
  LONGS_EQUAL(1, r.counters.leave_one_out_failures);
  CHECK(r.set.channel[0].state == app::ChannelState::Excluded);
  LONGS_EQUAL(kSkyN - 1, r.usable());
}

TEST(Fdir, AnUncountedSlipIsHeldOutUntilTheChannelIsConsistentAgain) {
  Rig r;
  double off[kSkyN][3] = {};
  (void)r.epoch(kSkyN, nullptr);
  off[1][1] = 0.5;  // half a cycle on baseline 2 (slave antenna 2)
  (void)r.epoch(kSkyN, off);
  CHECK(r.set.channel[1].state == app::ChannelState::Excluded);
  LONGS_EQUAL(1, r.counters.slips_detected);
  // The slip stays: the channel flies on baselines 1 and 3.
  for (int k = 0; k < 3; ++k) {
    (void)r.epoch(kSkyN, off);
    CHECK(r.set.channel[1].usable());
    LONGS_EQUAL(0x05, r.set.channel[1].baselines);
    LONGS_EQUAL(0, r.counters.baselines_restored);
  }
  // The receiver fixes the integer: restored, then on three baselines again.
  (void)r.epoch(kSkyN, nullptr);
  LONGS_EQUAL(1, r.counters.baselines_restored);
  LONGS_EQUAL(0, r.h.suspect[2]);
  (void)r.epoch(kSkyN, nullptr);
  LONGS_EQUAL(los::kAllBaselines, r.set.channel[1].baselines);
  LONGS_EQUAL(kSkyN, r.usable());
}

TEST(Fdir, ACountedSlipIsHeldOutUntilConsistent) {
  Rig r;
  double off[kSkyN][3] = {};
  (void)r.epoch(kSkyN, nullptr);
  // The receiver reports a slip of slave antenna 1 of PRN 1 (one cycle).
  r.slip0 = 0x01;
  off[0][0] = 1.0;
  (void)r.epoch(kSkyN, off);
  LONGS_EQUAL(1, r.counters.slips_counted);
  LONGS_EQUAL(0x01, r.h.suspect[1]);
  r.slip0 = 0;
  for (int k = 0; k < 3; ++k) {  // the count no longer moves, the slip stays: held out
    (void)r.epoch(kSkyN, off);
    CHECK(r.set.channel[0].usable());
    LONGS_EQUAL(0x06, r.set.channel[0].baselines);
  }
  LONGS_EQUAL(0, r.counters.baselines_restored);
  (void)r.epoch(kSkyN, nullptr);  // the integer fixed: consistent, restored
  LONGS_EQUAL(1, r.counters.baselines_restored);
  (void)r.epoch(kSkyN, nullptr);
  LONGS_EQUAL(los::kAllBaselines, r.set.channel[0].baselines);
}

TEST(Fdir, TwoChannelsAreNotCrossCheckedButStillTrain) {
  Rig r;
  double off[kSkyN][3] = {};
  off[0][0] = 0.1;  // below the rigid-array test's threshold, and no one to compare with
  const app::FdirOutcome o = r.epoch(2, off);
  CHECK_FALSE(o.suspect);
  LONGS_EQUAL(2, r.usable());
  LONGS_EQUAL(0, r.counters.epochs_suspect);
}

TEST(Fdir, AnExclusionThatLeavesTwoMakesTheEpochSuspect) {
  Rig r;
  double off[kSkyN][3] = {};
  off[1][2] = 1.0;
  const app::FdirOutcome o = r.epoch(3, off);
  CHECK(o.suspect);
  LONGS_EQUAL(2, r.usable());
  CHECK(r.set.channel[1].state == app::ChannelState::Excluded);
  LONGS_EQUAL(1, r.counters.epochs_suspect);
}

TEST(Fdir, OffChangesNothing) {
  Rig r;
  CHECK(app::make_fdir_thresholds(0.0, 0.03, &r.th) == Status::Ok);
  double off[kSkyN][3] = {};
  off[2][0] = 1.0;
  const app::FdirOutcome o = r.epoch(kSkyN, off);
  CHECK_FALSE(o.suspect);
  LONGS_EQUAL(kSkyN, r.usable());
}

// Fewer than two consistent channels give no attitude to test a slip
// against: no channel's residual history is written (the next epoch does
// not compare with it).
TEST(Fdir, WithoutTwoConsistentChannelsNoSlipHistoryIsWritten) {
  Rig r;
  double off[kSkyN][3] = {};
  off[1][0] = 1.0;  // the second of two channels fails the rigid-array test
  (void)r.epoch(2, off);
  CHECK(r.set.channel[1].state == app::ChannelState::Excluded);
  LONGS_EQUAL(1, r.usable());
  LONGS_EQUAL(0, r.h.seen[1]);
  LONGS_EQUAL(0, r.h.seen[2]);
  (void)r.epoch(2, nullptr);  // both consistent: the history starts
  LONGS_EQUAL(2, r.h.seen[1]);
  LONGS_EQUAL(2, r.h.seen[2]);
}
