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

Status Scheduler::set_stages(const StageSpec* stages, std::size_t n) {
  if (table_frozen_) {
    return Status::Rejected;
  }
  if (stages == nullptr) {
    return Status::InvalidArgument;
  }
  if (n > kMaxStages) {
    return Status::Full;
  }
  for (std::size_t i = 0; i < n; ++i) {
    stages_[i] = stages[i];
    if (stages_[i].name == nullptr) {
      stages_[i].name = "";
    }
    stats_[i] = StageStats{};
  }
  n_stages_ = n;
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

Status Scheduler::begin_frame(double time_tag_s) {
  GPSATT_ASSERT(!in_frame_);  // end_frame() closes every frame
  report_ = FrameReport{};
  if (!configured_) {
    return Status::NotReady;
  }
  std::uint32_t missing = 0;
  report_.epoch_class = classify(time_tag_s, &missing);
  switch (report_.epoch_class) {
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
      report_.missing_epochs = missing;
      break;
  }
  last_tag_s_ = time_tag_s;
  have_last_ = true;
  table_frozen_ = true;
  in_frame_ = true;
  for (std::size_t i = 0; i < n_stages_; ++i) {
    stats_[i].last_ticks = 0;
  }
  frame_start_ = now();
  return Status::Ok;
}

void Scheduler::begin_stage(std::size_t i) {
  GPSATT_ASSERT(in_frame_ && i < n_stages_ && open_stage_ == kMaxStages);
  open_stage_ = i < n_stages_ ? i : kMaxStages;
  stage_start_ = now();
}

void Scheduler::end_stage(std::size_t i, Status result) {
  const std::uint64_t ticks = now() - stage_start_;  // modulo 2^64
  GPSATT_ASSERT(in_frame_ && i == open_stage_);
  open_stage_ = kMaxStages;
  if (!in_frame_ || i >= n_stages_) {
    return;  // a programming error, reported by the assertion
  }
  StageStats& s = stats_[i];
  s.last_ticks = ticks;
  s.max_ticks = ticks > s.max_ticks ? ticks : s.max_ticks;
  s.total_ticks += ticks;
  ++s.runs;
  if (stages_[i].budget_ticks != 0 && ticks > stages_[i].budget_ticks) {
    ++s.overruns;
    ++counters_.stage_overruns;
    ++report_.stage_overruns;
  }
  if (result != Status::Ok) {
    ++s.failures;
    ++counters_.stage_failures;
    ++report_.stage_failures;
  }
}

bool Scheduler::watchdog_expired(std::size_t next) {
  if (!in_frame_ || params_.watchdog_ticks == 0) {
    return false;
  }
  if (report_.watchdog) {
    return true;
  }
  const std::uint64_t ticks = now() - frame_start_;  // modulo 2^64
  if (ticks <= params_.watchdog_ticks) {
    return false;
  }
  report_.watchdog = true;
  report_.watchdog_stage = next;
  report_.watchdog_ticks = ticks;
  ++counters_.watchdog_expiries;
  return true;
}

const FrameReport& Scheduler::end_frame() {
  GPSATT_ASSERT(in_frame_ && open_stage_ == kMaxStages);
  if (!in_frame_) {
    return report_;
  }
  in_frame_ = false;
  report_.frame_ticks = now() - frame_start_;
  report_.ran = true;
  ++counters_.frames;
  if (params_.frame_budget_ticks != 0 && report_.frame_ticks > params_.frame_budget_ticks) {
    report_.overrun = true;
    ++counters_.overruns;
  }
  return report_;
}

const StageSpec& Scheduler::stage(std::size_t i) const {
  GPSATT_ASSERT(i < n_stages_);
  return stages_[i < kMaxStages ? i : 0];
}

const StageStats& Scheduler::stats(std::size_t i) const {
  GPSATT_ASSERT(i < n_stages_);
  return stats_[i < kMaxStages ? i : 0];
}

const char* epoch_class_name(EpochClass c) {
  return hal::enum_name(kEpochClassNames, c);
}

}  // namespace gpsatt::scheduler
