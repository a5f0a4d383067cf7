// Reading the run files and joining them (docs/evaluation.md, "The join").
#include <string>

#include "tools/eval/csv_table.hpp"
#include "tools/eval/eval_error.hpp"
#include "tools/eval/run_data.hpp"

#include "CppUTest/TestHarness.h"

using gpsatt::eval::EvalError;

namespace {

const char* const kTruthHeader =
    "t_s,phase,prn,ref_x,ref_y,ref_z,body_x,body_y,body_z,qw,qx,qy,qz,sd1_cyc,sd2_cyc,sd3_cyc,mp1_"
    "cyc,mp2_cyc,"
    "mp3_cyc,user_x,user_y,user_z,gps_x,gps_y,gps_z\n";

std::string truth_row(double t, const char* phase, int prn, double bx, double by, double bz) {
  return std::to_string(t) + "," + phase + "," + std::to_string(prn) + ",0,0,1," +
         std::to_string(bx) + "," + std::to_string(by) + "," + std::to_string(bz) +
         ",1,0,0,0,0,0,0,0,0,0,7e6,0,0,0,0,2.6e7\n";
}

// Expects text to fail parsing as `file` with the given line and a message containing `part`.
template <typename Parse>
void expect_error(Parse parse, long line, const std::string& part) {
  bool thrown = false;
  try {
    parse();
  } catch (const EvalError& e) {
    thrown = true;
    LONGS_EQUAL(line, e.line());
    CHECK_TRUE(e.message().find(part) != std::string::npos);
    const std::string what = e.what();
    CHECK_TRUE(what.rfind(e.file() + ":" + std::to_string(line) + ": ", 0) == 0);
  }
  CHECK_TRUE(thrown);
}

}  // namespace

TEST_GROUP(EvalCsv){};

TEST(EvalCsv, ReadsColumnsByNameInAnyOrder) {
  const auto t = gpsatt::eval::CsvTable::parse("x.csv", "b,a\n2.5,7\n\n-1e-3,8\n");
  UNSIGNED_LONGS_EQUAL(2, t.rows());
  DOUBLES_EQUAL(7.0, t.real(0, t.column("a")), 0.0);
  DOUBLES_EQUAL(-1e-3, t.real(1, t.column("b")), 0.0);
  LONGS_EQUAL(4, t.line(1));  // the blank line still counts
  LONGS_EQUAL(8, t.integer(1, t.column("a")));
}

TEST(EvalCsv, MissingColumnNamesFileLineAndColumn) {
  const std::string text = "t_s,raw_x,raw_y,raw_z,cal_valid,cal_x,cal_y,cal_z\n0,0,0,1,0,0,0,0\n";
  expect_error([&] { (void)gpsatt::eval::parse_los("run/los.csv", text); }, 1,
               "missing column 'prn'");
}

TEST(EvalCsv, BadNumberNamesItsLineAndColumn) {
  const std::string text =
      "t_s,prn,raw_x,raw_y,raw_z,cal_valid,cal_x,cal_y,cal_z\n"
      "0,3,0,0,1,0,0,0,0\n"
      "300,4,0,zero,1,0,0,0,0\n";
  expect_error([&] { (void)gpsatt::eval::parse_los("los.csv", text); }, 3,
               "column 'raw_y': bad number 'zero'");
}

TEST(EvalCsv, RejectsNotANumberInfinityWrongFieldCountAndBadFlags) {
  const std::string h = "t_s,prn,raw_x,raw_y,raw_z,cal_valid,cal_x,cal_y,cal_z\n";
  expect_error([&] { (void)gpsatt::eval::parse_los("l.csv", h + "nan,3,0,0,1,0,0,0,0\n"); }, 2,
               "bad number");
  expect_error([&] { (void)gpsatt::eval::parse_los("l.csv", h + "0,3,inf,0,1,0,0,0,0\n"); }, 2,
               "bad number");
  expect_error([&] { (void)gpsatt::eval::parse_los("l.csv", h + "0,3,0,0,1,0,0,0\n"); }, 2,
               "expected 9 fields");
  expect_error([&] { (void)gpsatt::eval::parse_los("l.csv", h + "0,3,0,0,1,2,0,0,0\n"); }, 2,
               "expected 0 or 1");
  expect_error([&] { (void)gpsatt::eval::parse_los("l.csv", h + "0,3.5,0,0,1,0,0,0,0\n"); }, 2,
               "bad integer");
  expect_error([&] { (void)gpsatt::eval::parse_los("l.csv", h + "0,3,0,0,2,0,0,0,0\n"); }, 2,
               "not a unit vector");
  expect_error([&] { (void)gpsatt::eval::parse_los("l.csv", ""); }, 1, "empty file");
}

TEST(EvalCsv, MissingRunFileIsAClearError) {
  expect_error([] { (void)gpsatt::eval::load_run("/nonexistent/gpsatt-eval-run"); }, 0,
               "cannot open");
}

TEST(EvalCsv, TruthPhaseMustBeCalOrEval) {
  const std::string text = std::string(kTruthHeader) + truth_row(0, "cal", 1, 0, 0, 1) +
                           truth_row(300, "test", 1, 0, 0, 1);
  expect_error([&] { (void)gpsatt::eval::parse_truth("truth.csv", text); }, 3,
               "expected cal or eval");
}

TEST_GROUP(EvalJoin){};

TEST(EvalJoin, MatchesLosByTimeWithinAMillisecondAndByPrnAndCountsTheRest) {
  gpsatt::eval::Run run;
  const double c = 0.6, s = 0.8;
  run.epochs = gpsatt::eval::parse_truth(
      "truth.csv", std::string(kTruthHeader) + truth_row(0, "cal", 3, 0, 0, 1) +
                       truth_row(0, "cal", 7, c, 0, s) + truth_row(300, "eval", 3, 0, c, s) +
                       truth_row(300, "eval", 7, 0, 0, 1) + truth_row(600, "eval", 9, s, 0, c));
  UNSIGNED_LONGS_EQUAL(3, run.epochs.size());
  CHECK_FALSE(run.epochs[0].eval);
  CHECK_TRUE(run.epochs[1].eval);
  run.los = gpsatt::eval::parse_los(
      "los.csv",
      "t_s,prn,raw_x,raw_y,raw_z,cal_valid,cal_x,cal_y,cal_z\n"
      "300.0004,7,0,0,1,0,0,0,0\n"          // 0.4 ms late: epoch 300, PRN 7
      "299.9996,3,0,0.6,0.8,1,0,0.6,0.8\n"  // 0.4 ms early: epoch 300, PRN 3
      "300,5,0,0,1,0,0,0,0\n"               // no PRN 5 in truth at 300
      "600.005,9,0,0,1,0,0,0,0\n"           // 5 ms off: no epoch
      "900,9,0,0,1,0,0,0,0\n");             // no epoch at all
  run.attitude = gpsatt::eval::parse_attitude(
      "attitude.csv",
      "t_s,mode,n_sv,raw_valid,raw_qw,raw_qx,raw_qy,raw_qz,cal_valid,cal_qw,cal_qx,cal_qy,cal_qz\n"
      "300.0009,CORRECT,2,1,1,0,0,0,1,1,0,0,0\n"
      "601,CORRECT,1,0,0,0,0,0,0,0,0,0,0\n");
  gpsatt::eval::join(run);
  UNSIGNED_LONGS_EQUAL(2, run.joined_los.size());
  UNSIGNED_LONGS_EQUAL(3, run.los_unmatched);
  // Each joined row carries the truth of its own PRN.
  for (const auto& j : run.joined_los) {
    UNSIGNED_LONGS_EQUAL(1, j.epoch);
    const long prn = run.los[j.los].prn;
    if (prn == 7)
      DOUBLES_EQUAL(1.0, j.u_true.z(), 1e-12);
    if (prn == 3)
      DOUBLES_EQUAL(c, j.u_true.y(), 1e-12);
    CHECK_TRUE(prn == 3 || prn == 7);
  }
  CHECK_TRUE(run.attitude_of_epoch[1].has_value());
  UNSIGNED_LONGS_EQUAL(0, *run.attitude_of_epoch[1]);
  CHECK_FALSE(run.attitude_of_epoch[2].has_value());
  UNSIGNED_LONGS_EQUAL(1, run.attitude_unmatched);
}

TEST(EvalJoin, CalibrationSummaryTakesTheCumulativeLmCountAndTheTrainingFrames) {
  // lm_iteration is cumulative over the outer iterations (hal/ICD.md); the
  // frames of training are the "train" rows plus the frame that ended it.
  const auto t = gpsatt::eval::parse_calibration(
      "calibration.csv",
      "t_s,mode,state,window_epochs,outer_iteration,lm_iteration,loss,mu\n"
      "-300,known,collect,287,0,0,0,0\n"
      "0,known,train,288,1,50,5.0,0.01\n300,known,train,288,1,100,2.0,0.01\n"
      "600,known,train,288,2,150,1.5,0.01\n900,known,correct,288,2,170,1.25,0.01\n"
      "1200,known,correct,288,2,170,1.25,0.01\n");
  LONGS_EQUAL(4, t.frames);
  LONGS_EQUAL(2, t.outer_iterations);
  LONGS_EQUAL(170, t.lm_iterations);
  DOUBLES_EQUAL(1.25, *t.final_loss, 0.0);
  STRCMP_EQUAL("correct", t.final_state.c_str());
}
