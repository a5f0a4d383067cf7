// Scheduler: stage timing with a fake clock, epoch classification, overruns,
// the stage table's limits, misuse caught by assertions.
#include "fsw/scheduler/scheduler.hpp"
#include "tests/support/assert_capture.hpp"

#include <array>
#include <cstdint>
#include <limits>

#include "CppUTest/TestHarness.h"

using namespace gpsatt;
using namespace gpsatt::scheduler;

namespace {

// The fake clock: a stage advances it by its cost; reading it costs nothing.
std::uint64_t g_now = 0;
std::uint64_t fake_tick(void* /*context*/) {
  return g_now;
}

constexpr double kT0 = 1134.0 * 604800.0;  // a continuous GPS time tag
constexpr StageSpec kStages[] = {{"a", 40}, {"b", 60}, {"c", 0}};

}  // namespace

// clang-format off
TEST_GROUP(Scheduler) {
  Scheduler s;
  std::array<std::uint64_t, 3> cost{30, 50, 20};
  std::array<Status, 3> result{Status::Ok, Status::Ok, Status::Ok};
  std::array<bool, 3> skip{false, false, false};
  SchedulerParams params;

  void setup() override {
    g_now = 1000;
    params.frame_budget_ticks = 200;
    CHECK(s.configure(params, &fake_tick, nullptr) == Status::Ok);
    CHECK(s.set_stages(kStages, 3) == Status::Ok);
  }

  // An epoch k periods after kT0: begin_frame, and for an accepted one every
  // stage not skipped (its cost on the clock), then end_frame.
  Status at(double periods) {
    const Status st = s.begin_frame(kT0 + 300.0 * periods);
    if (st != Status::Ok) {
      return st;
    }
    for (std::size_t i = 0; i < 3; ++i) {
      if (skip[i]) {
        continue;
      }
      s.begin_stage(i);
      g_now += cost[i];
      s.end_stage(i, result[i]);
    }
    (void)s.end_frame();
    return st;
  }
  const FrameReport& r() const { return s.report(); }
};
// clang-format on

TEST(Scheduler, TimesEachStageAndTheFrame) {
  CHECK(at(0) == Status::Ok);
  CHECK(r().epoch_class == EpochClass::First);
  CHECK(r().ran);
  UNSIGNED_LONGS_EQUAL(30, s.stats(0).last_ticks);
  UNSIGNED_LONGS_EQUAL(50, s.stats(1).last_ticks);
  UNSIGNED_LONGS_EQUAL(20, s.stats(2).last_ticks);
  UNSIGNED_LONGS_EQUAL(100, r().frame_ticks);
  cost[1] = 55;
  CHECK(at(1) == Status::Ok);
  CHECK(r().epoch_class == EpochClass::Nominal);
  UNSIGNED_LONGS_EQUAL(55, s.stats(1).max_ticks);
  UNSIGNED_LONGS_EQUAL(105, s.stats(1).total_ticks);
  UNSIGNED_LONGS_EQUAL(2, s.stats(1).runs);
  UNSIGNED_LONGS_EQUAL(2, s.counters().frames);
  STRCMP_EQUAL("b", s.stage(1).name);
  UNSIGNED_LONGS_EQUAL(60, s.stage(1).budget_ticks);
}

TEST(Scheduler, AStageLeftOutOfAFrameReadsZeroAndIsNotCountedAsARun) {
  CHECK(at(0) == Status::Ok);
  skip[1] = true;
  CHECK(at(1) == Status::Ok);
  UNSIGNED_LONGS_EQUAL(0, s.stats(1).last_ticks);
  UNSIGNED_LONGS_EQUAL(1, s.stats(1).runs);
  UNSIGNED_LONGS_EQUAL(50, s.stats(1).max_ticks);
  UNSIGNED_LONGS_EQUAL(2, s.stats(2).runs);
  UNSIGNED_LONGS_EQUAL(50, r().frame_ticks);
}

TEST(Scheduler, CountsMissingEpochsOfAGapAndRunsTheFrame) {
  CHECK(at(0) == Status::Ok);
  CHECK(at(3) == Status::Ok);  // epochs 1 and 2 never came
  CHECK(r().epoch_class == EpochClass::Gap);
  UNSIGNED_LONGS_EQUAL(2, r().missing_epochs);
  CHECK(at(5.003) == Status::Ok);  // two periods and 0.9 s (within the tolerance): one missing
  UNSIGNED_LONGS_EQUAL(1, r().missing_epochs);
  UNSIGNED_LONGS_EQUAL(2, s.counters().gaps);
  UNSIGNED_LONGS_EQUAL(3, s.counters().missing_epochs);
  UNSIGNED_LONGS_EQUAL(3, s.stats(0).runs);
}

TEST(Scheduler, EpochsOffTheGridAreRefusedUntilItIsMet) {
  CHECK(at(0) == Status::Ok);
  CHECK(at(1) == Status::Ok);
  CHECK(at(2.2) == Status::Rejected);  // a time tag 60 s ahead
  CHECK(r().epoch_class == EpochClass::OffGrid);
  CHECK_FALSE(r().ran);
  DOUBLES_EQUAL(60.0, r().grid_offset_s, 1e-6);
  UNSIGNED_LONGS_EQUAL(1, r().off_grid_run);
  CHECK(at(3.2) == Status::Rejected);  // still ahead: on the grid of the one before, not the old one
  UNSIGNED_LONGS_EQUAL(2, r().off_grid_run);
  CHECK(at(3.8) == Status::Rejected);  // 60 s behind
  DOUBLES_EQUAL(-60.0, r().grid_offset_s, 1e-6);
  UNSIGNED_LONGS_EQUAL(1, r().off_grid_run);  // not one period after the one before: a new run
  CHECK(at(5) == Status::Ok);  // the old grid again: a gap of three epochs
  CHECK(r().epoch_class == EpochClass::Gap);
  UNSIGNED_LONGS_EQUAL(3, r().missing_epochs);
  CHECK(at(6.0031) == Status::Ok);  // 0.93 s late: within the tolerance
  CHECK(r().epoch_class == EpochClass::Nominal);
  UNSIGNED_LONGS_EQUAL(3, s.counters().off_grid);
  UNSIGNED_LONGS_EQUAL(0, s.counters().regrids);
  UNSIGNED_LONGS_EQUAL(4, s.stats(0).runs);
}

TEST(Scheduler, EpochsThatStayOffTheGridMoveItAfterRegridEpochs) {
  SchedulerParams p = params;
  p.regrid_epochs = 3;
  CHECK(s.configure(p, &fake_tick, nullptr) == Status::Ok);
  CHECK(at(0) == Status::Ok);
  CHECK(at(1.2) == Status::Rejected);
  CHECK(at(1.6) == Status::Rejected);  // 0.4 periods after the one before: a new run
  CHECK(at(2.6) == Status::Rejected);
  UNSIGNED_LONGS_EQUAL(2, r().off_grid_run);
  CHECK(at(3.6) == Status::Ok);  // the third in a row one period apart: the grid moves
  CHECK(r().epoch_class == EpochClass::Regrid);
  CHECK(r().ran);
  DOUBLES_EQUAL(-120.0, r().grid_offset_s, 1e-6);  // 0.4 periods before the old grid's fourth epoch
  UNSIGNED_LONGS_EQUAL(3, r().off_grid_run);
  CHECK(at(4.6) == Status::Ok);
  CHECK(r().epoch_class == EpochClass::Nominal);
  CHECK(at(5) == Status::Rejected);  // the old grid is off the new one
  UNSIGNED_LONGS_EQUAL(1, s.counters().regrids);
  UNSIGNED_LONGS_EQUAL(4, s.counters().off_grid);
}

TEST(Scheduler, RegridEpochsZeroNeverMovesTheGrid) {
  SchedulerParams p = params;
  p.regrid_epochs = 0;
  CHECK(s.configure(p, &fake_tick, nullptr) == Status::Ok);
  CHECK(at(0) == Status::Ok);
  for (int i = 1; i <= 30; ++i) {
    CHECK(at(i + 0.5) == Status::Rejected);
  }
  UNSIGNED_LONGS_EQUAL(30, r().off_grid_run);
  UNSIGNED_LONGS_EQUAL(30, s.counters().off_grid);
  CHECK(at(31) == Status::Ok);
  CHECK(r().epoch_class == EpochClass::Gap);
}

TEST(Scheduler, RefusesDuplicatedBackwardsEarlyAndInvalidEpochs) {
  CHECK(at(0) == Status::Ok);
  CHECK(at(1) == Status::Ok);
  CHECK(at(1) == Status::Rejected);
  CHECK(r().epoch_class == EpochClass::Duplicate);
  CHECK_FALSE(r().ran);
  CHECK(at(0) == Status::Rejected);
  CHECK(r().epoch_class == EpochClass::Backwards);
  CHECK(at(1.5) == Status::Rejected);
  CHECK(r().epoch_class == EpochClass::OffGrid);
  CHECK(s.begin_frame(std::numeric_limits<double>::quiet_NaN()) == Status::Rejected);
  CHECK(r().epoch_class == EpochClass::Invalid);
  UNSIGNED_LONGS_EQUAL(2, s.stats(0).runs);  // none of the refused ran a frame
  UNSIGNED_LONGS_EQUAL(2, s.counters().frames);
  // The next epoch is judged against the last accepted one.
  CHECK(at(2) == Status::Ok);
  CHECK(r().epoch_class == EpochClass::Nominal);
  const auto& n = s.counters();
  UNSIGNED_LONGS_EQUAL(1, n.duplicates);
  UNSIGNED_LONGS_EQUAL(1, n.backwards);
  UNSIGNED_LONGS_EQUAL(1, n.off_grid);
  UNSIGNED_LONGS_EQUAL(1, n.invalid);
}

TEST(Scheduler, AFrameOverItsBudgetIsAnOverrunEvent) {
  CHECK(at(0) == Status::Ok);
  CHECK_FALSE(r().overrun);
  cost[1] = 170;  // 30 + 170 + 20 > 200, and b over its own 60
  CHECK(at(1) == Status::Ok);
  CHECK(r().overrun);
  UNSIGNED_LONGS_EQUAL(1, r().stage_overruns);
  UNSIGNED_LONGS_EQUAL(1, s.counters().overruns);
  UNSIGNED_LONGS_EQUAL(1, s.counters().stage_overruns);
  UNSIGNED_LONGS_EQUAL(1, s.stats(1).overruns);
  UNSIGNED_LONGS_EQUAL(0, s.stats(2).overruns);  // no budget: never over
}

TEST(Scheduler, AFailingStageIsCountedAndTheFrameGoesOn) {
  result[0] = Status::NotConverged;
  CHECK(at(0) == Status::Ok);
  UNSIGNED_LONGS_EQUAL(1, r().stage_failures);
  UNSIGNED_LONGS_EQUAL(1, s.stats(0).failures);
  UNSIGNED_LONGS_EQUAL(0, s.stats(1).failures);
  UNSIGNED_LONGS_EQUAL(1, s.counters().stage_failures);
  UNSIGNED_LONGS_EQUAL(1, s.stats(2).runs);
}

TEST(Scheduler, TimesAcrossATickCounterWrap) {
  g_now = std::numeric_limits<std::uint64_t>::max() - 40;
  CHECK(at(0) == Status::Ok);
  UNSIGNED_LONGS_EQUAL(50, s.stats(1).last_ticks);
  UNSIGNED_LONGS_EQUAL(100, r().frame_ticks);
}

TEST(Scheduler, ResetMakesTheNextEpochFirst) {
  CHECK(at(5) == Status::Ok);
  s.reset_epoch();
  CHECK(at(0) == Status::Ok);
  CHECK(r().epoch_class == EpochClass::First);
}

TEST(Scheduler, TheStageTableIsBoundedAndFixedOnceRunning) {
  std::array<StageSpec, gpsatt::scheduler::kMaxStages + 1> many{};
  CHECK(s.set_stages(nullptr, 1) == Status::InvalidArgument);
  CHECK(s.set_stages(many.data(), many.size()) == Status::Full);
  UNSIGNED_LONGS_EQUAL(3, s.stage_count());  // a refused table changes nothing
  CHECK(s.set_stages(many.data(), gpsatt::scheduler::kMaxStages) == Status::Ok);
  UNSIGNED_LONGS_EQUAL(gpsatt::scheduler::kMaxStages, s.stage_count());
  STRCMP_EQUAL("", s.stage(0).name);
  CHECK(s.set_stages(kStages, 3) == Status::Ok);
  CHECK(at(0) == Status::Ok);
  CHECK(s.set_stages(kStages, 2) == Status::Rejected);
  UNSIGNED_LONGS_EQUAL(3, s.stage_count());
}

TEST(Scheduler, AnUnconfiguredSchedulerOpensNoFrame) {
  Scheduler fresh;
  CHECK(fresh.set_stages(kStages, 3) == Status::Ok);
  CHECK(fresh.begin_frame(kT0) == Status::NotReady);
  CHECK_FALSE(fresh.report().ran);
  UNSIGNED_LONGS_EQUAL(0, fresh.counters().frames);
}

TEST(Scheduler, StagesOutsideAFrameOrOutOfTurnAreCaughtByAssertions) {
  gpsatt::test::AssertCapture capture;
  s.begin_stage(0);  // no frame open
  UNSIGNED_LONGS_EQUAL(1, capture.failures());
  s.end_stage(0, Status::Ok);  // no frame open, no stage open
  CHECK(capture.failures() >= 2);
  UNSIGNED_LONGS_EQUAL(0, s.stats(0).runs);
  CHECK(s.begin_frame(kT0) == Status::Ok);
  const unsigned long before = capture.failures();
  s.begin_stage(7);  // beyond the table
  CHECK(capture.failures() > before);
}

TEST(Scheduler, ConfigureRefusesBadParameters) {
  Scheduler fresh;
  SchedulerParams p;
  CHECK(fresh.configure(p, nullptr, nullptr) == Status::InvalidArgument);
  p.period_s = 0.0;
  CHECK(fresh.configure(p, &fake_tick, nullptr) == Status::InvalidArgument);
  p = SchedulerParams{};
  p.tolerance_s = 100.0;
  CHECK(fresh.configure(p, &fake_tick, nullptr) == Status::InvalidArgument);
  p = SchedulerParams{};
  p.period_s = std::numeric_limits<double>::infinity();
  CHECK(fresh.configure(p, &fake_tick, nullptr) == Status::InvalidArgument);
  CHECK_FALSE(fresh.configured());
  CHECK(fresh.configure(SchedulerParams{}, &fake_tick, nullptr) == Status::Ok);
}
