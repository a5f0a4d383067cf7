// Scheduler: task order and timing with a fake clock, epoch classification,
// overruns, the task table's limits.
#include "fsw/scheduler/scheduler.hpp"

#include <cstdint>
#include <limits>

#include "CppUTest/TestHarness.h"

using gpsatt::Status;
using gpsatt::scheduler::EpochClass;
using gpsatt::scheduler::FrameReport;
using gpsatt::scheduler::Scheduler;
using gpsatt::scheduler::SchedulerParams;
using gpsatt::scheduler::Task;

namespace {

// The fake clock: tasks advance it by their cost; reading it costs nothing.
std::uint64_t g_now = 0;
std::uint64_t fake_tick(void* /*context*/) {
  return g_now;
}

// A fake task: records its turn and consumes its cost.
struct FakeTask {
  std::uint64_t cost = 0;
  Status result = Status::Ok;
  int runs = 0;
  int order = -1;  // the position in the frame of its last run
};
int g_position = 0;

Status run_fake(void* context) {
  FakeTask* t = static_cast<FakeTask*>(context);
  g_now += t->cost;
  ++t->runs;
  t->order = g_position++;
  return t->result;
}

constexpr double kT0 = 1134.0 * 604800.0;  // a continuous GPS time tag

}  // namespace

TEST_GROUP(Scheduler) {
  Scheduler s;
  FakeTask a, b, c;
  FrameReport r;
  SchedulerParams params;

  void setup() override {
    g_now = 1000;
    g_position = 0;
    a.cost = 30;
    b.cost = 50;
    c.cost = 20;
    params.frame_budget_ticks = 200;
    CHECK(s.configure(params, &fake_tick, nullptr) == Status::Ok);
    CHECK(s.add_task(Task{&run_fake, &a, "a", 40}) == Status::Ok);
    CHECK(s.add_task(Task{&run_fake, &b, "b", 60}) == Status::Ok);
    CHECK(s.add_task(Task{&run_fake, &c, "c", 0}) == Status::Ok);
  }

  // Runs a frame at k periods after kT0, returning its status.
  Status at(double periods) {
    g_position = 0;
    return s.on_epoch(kT0 + 300.0 * periods, &r);
  }
};

TEST(Scheduler, RunsEveryTaskOnceAFrameInTableOrderAndTimesEach) {
  CHECK(at(0) == Status::Ok);
  CHECK(r.epoch_class == EpochClass::First);
  CHECK(r.ran);
  LONGS_EQUAL(0, a.order);
  LONGS_EQUAL(1, b.order);
  LONGS_EQUAL(2, c.order);
  UNSIGNED_LONGS_EQUAL(30, s.stats(0).last_ticks);
  UNSIGNED_LONGS_EQUAL(50, s.stats(1).last_ticks);
  UNSIGNED_LONGS_EQUAL(20, s.stats(2).last_ticks);
  UNSIGNED_LONGS_EQUAL(100, r.frame_ticks);
  b.cost = 55;
  CHECK(at(1) == Status::Ok);
  CHECK(r.epoch_class == EpochClass::Nominal);
  UNSIGNED_LONGS_EQUAL(55, s.stats(1).max_ticks);
  UNSIGNED_LONGS_EQUAL(105, s.stats(1).total_ticks);
  UNSIGNED_LONGS_EQUAL(2, s.stats(1).runs);
  UNSIGNED_LONGS_EQUAL(2, s.counters().frames);
  STRCMP_EQUAL("b", s.task(1).name);
}

TEST(Scheduler, CountsMissingEpochsOfAGapAndRunsTheFrame) {
  CHECK(at(0) == Status::Ok);
  CHECK(at(3) == Status::Ok);  // epochs 1 and 2 never came
  CHECK(r.epoch_class == EpochClass::Gap);
  UNSIGNED_LONGS_EQUAL(2, r.missing_epochs);
  CHECK(at(4.51) == Status::Ok);  // 1.51 periods: one missing
  UNSIGNED_LONGS_EQUAL(1, r.missing_epochs);
  UNSIGNED_LONGS_EQUAL(2, s.counters().gaps);
  UNSIGNED_LONGS_EQUAL(3, s.counters().missing_epochs);
  LONGS_EQUAL(3, a.runs);
}

TEST(Scheduler, ALateEpochRunsAndIsCounted) {
  CHECK(at(0) == Status::Ok);
  CHECK(at(1.1) == Status::Ok);  // 30 s late, within 1.5 periods
  CHECK(r.epoch_class == EpochClass::Late);
  CHECK(at(2.59) == Status::Ok);  // 1.49 periods after: still late, not a gap
  CHECK(r.epoch_class == EpochClass::Late);
  UNSIGNED_LONGS_EQUAL(2, s.counters().late);
  UNSIGNED_LONGS_EQUAL(0, s.counters().missing_epochs);
}

TEST(Scheduler, RefusesDuplicatedBackwardsEarlyAndInvalidEpochs) {
  CHECK(at(0) == Status::Ok);
  CHECK(at(1) == Status::Ok);
  CHECK(at(1) == Status::Rejected);
  CHECK(r.epoch_class == EpochClass::Duplicate);
  CHECK_FALSE(r.ran);
  CHECK(at(0) == Status::Rejected);
  CHECK(r.epoch_class == EpochClass::Backwards);
  CHECK(at(1.5) == Status::Rejected);
  CHECK(r.epoch_class == EpochClass::Early);
  CHECK(s.on_epoch(std::numeric_limits<double>::quiet_NaN(), &r) == Status::Rejected);
  CHECK(r.epoch_class == EpochClass::Invalid);
  LONGS_EQUAL(2, a.runs);  // none of the refused ran a frame
  // The next epoch is judged against the last accepted one.
  CHECK(at(2) == Status::Ok);
  CHECK(r.epoch_class == EpochClass::Nominal);
  const auto& n = s.counters();
  UNSIGNED_LONGS_EQUAL(1, n.duplicates);
  UNSIGNED_LONGS_EQUAL(1, n.backwards);
  UNSIGNED_LONGS_EQUAL(1, n.early);
  UNSIGNED_LONGS_EQUAL(1, n.invalid);
}

TEST(Scheduler, AFrameOverItsBudgetIsAnOverrunEvent) {
  CHECK(at(0) == Status::Ok);
  CHECK_FALSE(r.overrun);
  b.cost = 170;  // 30 + 170 + 20 > 200, and b over its own 60
  CHECK(at(1) == Status::Ok);
  CHECK(r.overrun);
  UNSIGNED_LONGS_EQUAL(1, r.task_overruns);
  UNSIGNED_LONGS_EQUAL(1, s.counters().overruns);
  UNSIGNED_LONGS_EQUAL(1, s.stats(1).overruns);
  UNSIGNED_LONGS_EQUAL(0, s.stats(2).overruns);  // no budget: never over
}

TEST(Scheduler, AFailingTaskIsCountedAndTheRestStillRun) {
  a.result = Status::NotConverged;
  CHECK(at(0) == Status::Ok);
  UNSIGNED_LONGS_EQUAL(1, r.task_failures);
  UNSIGNED_LONGS_EQUAL(1, s.stats(0).failures);
  LONGS_EQUAL(1, c.runs);
}

TEST(Scheduler, TimesAcrossATickCounterWrap) {
  g_now = std::numeric_limits<std::uint64_t>::max() - 40;
  CHECK(at(0) == Status::Ok);
  UNSIGNED_LONGS_EQUAL(50, s.stats(1).last_ticks);
  UNSIGNED_LONGS_EQUAL(100, r.frame_ticks);
}

TEST(Scheduler, ResetMakesTheNextEpochFirst) {
  CHECK(at(5) == Status::Ok);
  s.reset_epoch();
  CHECK(at(0) == Status::Ok);
  CHECK(r.epoch_class == EpochClass::First);
}

TEST(Scheduler, TheTaskTableIsBoundedAndFixedOnceRunning) {
  FakeTask extra;
  CHECK(s.add_task(Task{nullptr, &extra, "null", 0}) == Status::InvalidArgument);
  for (std::size_t i = s.task_count(); i < gpsatt::scheduler::kMaxTasks; ++i) {
    CHECK(s.add_task(Task{&run_fake, &extra, "x", 0}) == Status::Ok);
  }
  CHECK(s.add_task(Task{&run_fake, &extra, "x", 0}) == Status::Full);
  CHECK(at(0) == Status::Ok);
  CHECK(s.add_task(Task{&run_fake, &extra, "x", 0}) == Status::Rejected);
  LONGS_EQUAL(13, extra.runs);
}

TEST(Scheduler, AnUnconfiguredSchedulerRunsNothing) {
  Scheduler fresh;
  CHECK(fresh.add_task(Task{&run_fake, &a, "a", 0}) == Status::Ok);
  CHECK(fresh.on_epoch(kT0, &r) == Status::NotReady);
  CHECK_FALSE(r.ran);
  LONGS_EQUAL(0, a.runs);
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
  p.gap_factor = 1.0;
  CHECK(fresh.configure(p, &fake_tick, nullptr) == Status::InvalidArgument);
  p = SchedulerParams{};
  p.period_s = std::numeric_limits<double>::infinity();
  CHECK(fresh.configure(p, &fake_tick, nullptr) == Status::InvalidArgument);
  CHECK_FALSE(fresh.configured());
  CHECK(fresh.configure(SchedulerParams{}, &fake_tick, nullptr) == Status::Ok);
}
