// The run directory's files (docs/interfaces.md, "Run outputs"), read and
// joined: truth.csv by epoch, attitude.csv to truth epochs by time, los.csv
// to truth by (time, PRN). Times match within kTimeTolerance.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gpsatt::eval {

constexpr double kTimeTolerance = 1e-3;  // s: two time tags closer than this are the same epoch

struct TruthLos {
  long prn = 0;
  Eigen::Vector3d body = Eigen::Vector3d::Zero();  // A_true s, unit
};

struct TruthEpoch {
  double t = 0.0;
  bool eval = false;                                      // phase == "eval"
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // A_true = R(q)
  std::map<long, TruthLos> los;                           // by PRN
};

struct AttitudeRow {
  double t = 0.0;
  long n_sv = 0;
  bool raw_valid = false;
  Eigen::Quaterniond raw = Eigen::Quaterniond::Identity();
  bool cal_valid = false;
  Eigen::Quaterniond cal = Eigen::Quaterniond::Identity();
  long line = 0;
};

struct LosRow {
  double t = 0.0;
  long prn = 0;
  Eigen::Vector3d raw = Eigen::Vector3d::Zero();
  bool cal_valid = false;
  Eigen::Vector3d cal = Eigen::Vector3d::Zero();
  long line = 0;
};

struct Training {
  long frames = 0;            // rows of calibration.csv
  long outer_iterations = 0;  // the largest outer_iteration reported
  long lm_iterations = 0;  // sum over outer iterations of the largest lm_iteration reported in each
  std::optional<double> final_loss;  // loss of the last row
  std::string final_state;
};

struct Scenario {
  std::string name;
  std::string name_source;  // "scenario.toml" or "directory name"
  std::optional<std::string> calibration_mode;
  std::optional<bool> multipath_enabled;
  std::optional<bool> noise_enabled;
  std::optional<Eigen::Vector3d> misalignment_deg;
};

// A LOS row joined to its truth.
struct JoinedLos {
  std::size_t epoch = 0;  // index into Run::epochs
  std::size_t los = 0;    // index into Run::los
  Eigen::Vector3d u_true = Eigen::Vector3d::Zero();
};

struct Run {
  std::string dir;
  Scenario scenario;
  std::vector<TruthEpoch> epochs;     // sorted by time
  std::vector<AttitudeRow> attitude;  // as read
  std::vector<LosRow> los;            // as read
  std::optional<Training> training;   // when calibration.csv exists
  // Joins.
  std::vector<std::optional<std::size_t>> attitude_of_epoch;  // epoch -> attitude row
  std::vector<JoinedLos> joined_los;
  std::size_t attitude_unmatched = 0;   // attitude rows with no truth epoch
  std::size_t los_unmatched = 0;        // LOS rows with no truth (time, PRN)
  std::size_t attitude_duplicates = 0;  // a second attitude row for one epoch (ignored)
};

// Reads DIR/truth.csv, DIR/attitude.csv, DIR/los.csv (required),
// DIR/calibration.csv and DIR/scenario.toml (optional) and joins them.
// Throws EvalError (FILE:LINE: message) on any bad input.
Run load_run(const std::string& dir);

// The pieces, for tests: each parses one file's text.
std::vector<TruthEpoch> parse_truth(const std::string& name, const std::string& text);
std::vector<AttitudeRow> parse_attitude(const std::string& name, const std::string& text);
std::vector<LosRow> parse_los(const std::string& name, const std::string& text);
Training parse_calibration(const std::string& name, const std::string& text);
void join(Run& run);

}  // namespace gpsatt::eval
