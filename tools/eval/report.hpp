// The evaluation of one run (docs/evaluation.md): the figures of method.md
// section 7 over the evaluation phase, before (raw) and after (calibrated),
// and their report.json, report.md and per-sample CSVs.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "tools/eval/figures.hpp"
#include "tools/eval/run_data.hpp"
#include "tools/eval/thesis.hpp"

namespace gpsatt::eval {

// One side (raw or calibrated) over one set of epochs. Arc-minutes.
struct Side {
  std::size_t epochs = 0;                       // epochs whose attitude enters the attitude error
  std::size_t los_samples = 0;                  // LOS that enter the LOS figures
  std::optional<Eigen::Vector3d> misalignment;  // per body axis
  std::optional<Eigen::Vector3d> distortion;
  std::optional<Distribution> los_error;              // angle(u_hat, u_true)
  std::optional<Distribution> attitude_error;         // angle of A_hat A_true^T
  std::optional<Eigen::Vector3d> los_error_axis_rms;  // RMS of (u_hat - u_true) per body axis
  std::optional<Eigen::Vector3d>
      attitude_error_axis_rms;  // RMS of the error rotation vector per axis
  // The error rotation vector split into its mean over the epochs (the
  // constant part: in the unknown mode the rotation GPS LOS cannot observe)
  // and the total RMS about that mean.
  std::optional<Eigen::Vector3d> attitude_error_axis_mean;
  std::optional<double> attitude_error_rms_about_mean;
};

struct ByNsv {
  long n_sv = 0;
  MeanStd before;
  std::optional<MeanStd> after;
};

struct LosSample {  // one evaluation-phase LOS joined to truth
  double t = 0.0;
  long prn = 0;
  bool compared = false;  // in the before/after sample
  Eigen::Vector3d u_true, raw, cal;
  bool cal_valid = false;
  double err_raw = 0.0;  // arc-minutes
  double err_cal = 0.0;  // arc-minutes, when cal_valid
};

struct EpochSample {  // one evaluation-phase epoch with an attitude row
  double t = 0.0;
  long n_sv = 0;
  bool compared = false;
  bool raw_valid = false, cal_valid = false;
  double err_raw = 0.0, err_cal = 0.0;  // arc-minutes, when valid
};

struct Report {
  Scenario scenario;
  const ThesisCase* thesis = nullptr;
  std::size_t evaluation_epochs = 0;  // evaluation-phase truth epochs with an attitude row
  std::size_t calibrated_epochs = 0;  // of those, with a calibrated attitude
  bool calibrated = false;            // calibrated_epochs > 0
  Side before, after;                 // over the compared epochs; after only when calibrated
  Side raw_all;  // raw, over every evaluation epoch (what the thesis's "before" is when nothing is
                 // calibrated)
  std::vector<ByNsv> by_nsv;
  std::optional<Training> training;
  std::size_t los_rows = 0, los_unmatched = 0, attitude_rows = 0, attitude_unmatched = 0;
  std::vector<LosSample> los_samples;
  std::vector<EpochSample> epoch_samples;
};

Report evaluate(const Run& run);

std::string report_json(const Report& r);
std::string report_markdown(const Report& r);
// A short table for standard output (totals beside the thesis's).
std::string summary_table(const Report& r);
std::string los_samples_csv(const Report& r);    // DIR/eval_los.csv
std::string epoch_samples_csv(const Report& r);  // DIR/eval_epochs.csv

// The figures of one side from paired samples (exposed for tests).
Side side_figures(const std::vector<Eigen::Vector3d>& u_true,
                  const std::vector<Eigen::Vector3d>& u_hat,
                  const std::vector<double>& attitude_error_arcmin,
                  const std::vector<Eigen::Vector3d>& attitude_error_vector_arcmin);

}  // namespace gpsatt::eval
