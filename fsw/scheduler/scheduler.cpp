#include "fsw/scheduler/scheduler.hpp"

#include "fsw/core/assert.hpp"

#include <cmath>

namespace gpsatt::scheduler {

namespace {

// A gap of more missing epochs than this is counted as this many.
constexpr double kMaxCountedMissing = 1.0e6;

}  // namespace

Status Scheduler::configure(const SchedulerParams& params, TickFn tick, void* tick_context) {
  const bool finite = std::isfinite(params.period_s) && std::isfinite(params.tolerance_s) &&
                      std::isfinite(params.gap_factor);
  if (!finite || tick == nullptr || params.period_s <= 0.0 || params.tolerance_s < 0.0 ||
      params.tolerance_s >= 0.25 * params.period_s ||
      params.gap_factor <= 1.0 + params.tolerance_s / params.period_s) {
    return Status::InvalidArgument;
  }
  params_ = params;
  tick_ = tick;
  tick_context_ = tick_context;
  configured_ = true;
  return Status::Ok;
}

Status Scheduler::add_task(const Task& task) {
  if (table_frozen_) {
    return Status::Rejected;
  }
  if (task.fn == nullptr) {
    return Status::InvalidArgument;
  }
  if (n_tasks_ == kMaxTasks) {
    return Status::Full;
  }
  tasks_[n_tasks_] = task;
  if (tasks_[n_tasks_].name == nullptr) {
    tasks_[n_tasks_].name = "";
  }
  stats_[n_tasks_] = TaskStats{};
  ++n_tasks_;
  return Status::Ok;
}

EpochClass Scheduler::classify(double time_tag_s, std::uint32_t* missing) const {
  *missing = 0;
  if (!std::isfinite(time_tag_s)) {
    return EpochClass::Invalid;
  }
  if (!have_last_) {
    return EpochClass::First;
  }
  const double dt = time_tag_s - last_tag_s_;
  const double p = params_.period_s;
  const double tol = params_.tolerance_s;
  if (dt < -tol) {
    return EpochClass::Backwards;
  }
  if (dt <= tol) {
    return EpochClass::Duplicate;
  }
  if (dt < p - tol) {
    return EpochClass::Early;
  }
  if (dt <= p + tol) {
    return EpochClass::Nominal;
  }
  if (dt <= params_.gap_factor * p) {
    return EpochClass::Late;
  }
  double n = std::floor(dt / p + 0.5) - 1.0;  // epochs that should have come between
  n = n < 1.0 ? 1.0 : (n > kMaxCountedMissing ? kMaxCountedMissing : n);
  *missing = static_cast<std::uint32_t>(n);
  return EpochClass::Gap;
}

void Scheduler::run_frame(FrameReport* report) {
  table_frozen_ = true;
  const std::uint64_t frame_start = tick_(tick_context_);
  for (std::size_t i = 0; i < n_tasks_; ++i) {
    const Task& t = tasks_[i];
    TaskStats& s = stats_[i];
    const std::uint64_t t0 = tick_(tick_context_);
    const Status result = t.fn(t.context);
    const std::uint64_t ticks = tick_(tick_context_) - t0;  // modulo 2^64
    s.last_ticks = ticks;
    s.max_ticks = ticks > s.max_ticks ? ticks : s.max_ticks;
    s.total_ticks += ticks;
    ++s.runs;
    if (t.budget_ticks != 0 && ticks > t.budget_ticks) {
      ++s.overruns;
      ++counters_.task_overruns;
      ++report->task_overruns;
    }
    if (result != Status::Ok) {
      ++s.failures;
      ++counters_.task_failures;
      ++report->task_failures;
    }
  }
  report->frame_ticks = tick_(tick_context_) - frame_start;
  report->ran = true;
  ++counters_.frames;
  if (params_.frame_budget_ticks != 0 && report->frame_ticks > params_.frame_budget_ticks) {
    report->overrun = true;
    ++counters_.overruns;
  }
}

Status Scheduler::on_epoch(double time_tag_s, FrameReport* report) {
  FrameReport local;
  FrameReport* r = report != nullptr ? report : &local;
  *r = FrameReport{};
  if (!configured_) {
    return Status::NotReady;
  }
  std::uint32_t missing = 0;
  r->epoch_class = classify(time_tag_s, &missing);
  switch (r->epoch_class) {
    case EpochClass::Invalid:
      ++counters_.invalid;
      return Status::Rejected;
    case EpochClass::Duplicate:
      ++counters_.duplicates;
      return Status::Rejected;
    case EpochClass::Backwards:
      ++counters_.backwards;
      return Status::Rejected;
    case EpochClass::Early:
      ++counters_.early;
      return Status::Rejected;
    case EpochClass::First:
      break;
    case EpochClass::Nominal:
      ++counters_.nominal;
      break;
    case EpochClass::Late:
      ++counters_.late;
      break;
    case EpochClass::Gap:
      ++counters_.gaps;
      counters_.missing_epochs += missing;
      r->missing_epochs = missing;
      break;
  }
  last_tag_s_ = time_tag_s;
  have_last_ = true;
  run_frame(r);
  return Status::Ok;
}

const Task& Scheduler::task(std::size_t i) const {
  GPSATT_ASSERT(i < n_tasks_);
  return tasks_[i < kMaxTasks ? i : 0];
}

const TaskStats& Scheduler::stats(std::size_t i) const {
  GPSATT_ASSERT(i < n_tasks_);
  return stats_[i < kMaxTasks ? i : 0];
}

const char* epoch_class_name(EpochClass c) {
  switch (c) {
    case EpochClass::First:
      return "first";
    case EpochClass::Nominal:
      return "nominal";
    case EpochClass::Late:
      return "late";
    case EpochClass::Gap:
      return "gap";
    case EpochClass::Duplicate:
      return "duplicate";
    case EpochClass::Backwards:
      return "backwards";
    case EpochClass::Early:
      return "early";
    case EpochClass::Invalid:
      return "invalid";
  }
  return "unknown";
}

}  // namespace gpsatt::scheduler
