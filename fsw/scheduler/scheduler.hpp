// The cyclic executive: one major frame per measurement epoch (300 s), a
// static task table run in fixed order, each task's execution time measured.
#pragma once

#include "fsw/core/capacities.hpp"
#include "fsw/core/status.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace gpsatt::scheduler {

constexpr std::size_t kMaxTasks = 16;  // task table capacity

using TaskFn = Status (*)(void* context);
// Monotonic tick count (microseconds on the host, cycles on the target);
// differences are taken modulo 2^64, so a wrapping counter is fine.
using TickFn = std::uint64_t (*)(void* context);

struct Task {
  TaskFn fn = nullptr;
  void* context = nullptr;
  const char* name = "";           // static string, for telemetry
  std::uint64_t budget_ticks = 0;  // worst-case budget; 0 = none
};

struct TaskStats {
  std::uint64_t last_ticks = 0;  // execution time in the latest frame
  std::uint64_t max_ticks = 0;
  std::uint64_t total_ticks = 0;  // sum over runs (mean = total / runs)
  std::uint32_t runs = 0;
  std::uint32_t overruns = 0;  // runs over budget_ticks
  std::uint32_t failures = 0;  // runs that returned a Status other than Ok
};

// How an epoch's time tag relates to the previous accepted one (dt = t - t_prev).
enum class EpochClass : std::uint8_t {
  First,      // no previous epoch: the frame runs
  Nominal,    // |dt - period| <= tolerance: runs
  Late,       // period + tolerance < dt <= gap_factor * period: runs, counted
  Gap,        // dt > gap_factor * period: runs, the missing epochs counted
  Duplicate,  // |dt| <= tolerance: refused
  Backwards,  // dt < -tolerance: refused
  Early,      // tolerance < dt < period - tolerance: refused (not a frame boundary)
  Invalid,    // the tag is not finite: refused
};

struct SchedulerParams {
  double period_s = cap::kFramePeriodS;  // s, the major frame
  double tolerance_s = 1.0;              // s, on the frame boundary and for duplicates
  double gap_factor = 1.5;               // periods beyond which epochs are missing
  std::uint64_t frame_budget_ticks = 0;  // a frame's tasks together; 0 = none
};

struct SchedulerCounters {
  std::uint32_t frames = 0;  // frames run
  std::uint32_t nominal = 0;
  std::uint32_t late = 0;
  std::uint32_t gaps = 0;            // gap events
  std::uint32_t missing_epochs = 0;  // epochs missing in all gaps
  std::uint32_t duplicates = 0;
  std::uint32_t backwards = 0;
  std::uint32_t early = 0;
  std::uint32_t invalid = 0;
  std::uint32_t overruns = 0;  // frames over frame_budget_ticks
  std::uint32_t task_overruns = 0;
  std::uint32_t task_failures = 0;
};

// What one on_epoch() call did, for the frame's events.
struct FrameReport {
  EpochClass epoch_class = EpochClass::First;
  bool ran = false;
  std::uint32_t missing_epochs = 0;  // this gap's
  std::uint64_t frame_ticks = 0;     // first task start to last task end
  bool overrun = false;
  std::uint32_t task_overruns = 0;
  std::uint32_t task_failures = 0;
};

class Scheduler {
 public:
  // Status::InvalidArgument (nothing changed) unless period_s > 0,
  // 0 <= tolerance_s < period_s / 4, gap_factor > 1 + tolerance/period, all
  // finite, and tick is not null.
  [[nodiscard]] Status configure(const SchedulerParams& params, TickFn tick, void* tick_context);

  // Appends a task to the table (run order = order added). Status::Full past
  // kMaxTasks, InvalidArgument for a null function, Rejected once a frame
  // has run (the table is fixed at initialisation).
  [[nodiscard]] Status add_task(const Task& task);

  // Starts a major frame on a measurement epoch's time tag (continuous GPS
  // seconds): classifies it against the previous accepted tag, and for an
  // accepted one runs every task in order. Status::Ok if the frame ran,
  // Status::Rejected if the epoch was refused (duplicate, backwards, early,
  // invalid), Status::NotReady if not configured. *report may be null.
  [[nodiscard]] Status on_epoch(double time_tag_s, FrameReport* report);

  // Forgets the previous tag (the next epoch is First), e.g. after a restart.
  void reset_epoch() { have_last_ = false; }

  std::size_t task_count() const { return n_tasks_; }
  const Task& task(std::size_t i) const;
  const TaskStats& stats(std::size_t i) const;
  const SchedulerCounters& counters() const { return counters_; }
  bool configured() const { return configured_; }

 private:
  EpochClass classify(double time_tag_s, std::uint32_t* missing) const;
  void run_frame(FrameReport* report);

  std::array<Task, kMaxTasks> tasks_{};
  std::array<TaskStats, kMaxTasks> stats_{};
  std::size_t n_tasks_ = 0;
  SchedulerParams params_{};
  TickFn tick_ = nullptr;
  void* tick_context_ = nullptr;
  double last_tag_s_ = 0.0;
  bool have_last_ = false;
  bool configured_ = false;
  bool table_frozen_ = false;
  SchedulerCounters counters_{};
};

const char* epoch_class_name(EpochClass c);

}  // namespace gpsatt::scheduler
