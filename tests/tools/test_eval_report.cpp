// The evaluation of a run: which epochs are compared, what "after" is
// without a calibrated solution, the thesis case a scenario matches.
#include <Eigen/Geometry>
#include <string>

#include "tools/eval/report.hpp"
#include "tools/eval/run_data.hpp"
#include "tools/eval/thesis.hpp"

#include "CppUTest/TestHarness.h"

namespace {

constexpr double kArcmin = 1.0 / gpsatt::eval::kRadToArcmin;

// A run of 4 evaluation epochs and 1 calibration epoch, 4 LOS each, truth
// attitude identity; raw LOS turned 10' about x, calibrated 2' about y; raw
// attitude 20' off, calibrated 5'. The first evaluation epoch has no
// calibrated solution when `calibrated` (none has when not).
gpsatt::eval::Run make_run(bool calibrated) {
  gpsatt::eval::Run run;
  run.scenario.name = "thesis-known";
  const Eigen::Vector3d dirs[4] = {Eigen::Vector3d(0.0, 0.0, 1.0), Eigen::Vector3d(0.8, 0.0, 0.6),
                                   Eigen::Vector3d(0.0, 0.8, 0.6),
                                   Eigen::Vector3d(-0.6, -0.6, 0.52915026)};
  const Eigen::Matrix3d r_raw =
      Eigen::AngleAxisd(10.0 * kArcmin, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d r_cal =
      Eigen::AngleAxisd(2.0 * kArcmin, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (int k = 0; k < 5; ++k) {
    gpsatt::eval::TruthEpoch e;
    e.t = 300.0 * k;
    e.eval = k > 0;
    for (int p = 0; p < 4; ++p)
      e.los[p + 1] = gpsatt::eval::TruthLos{p + 1, dirs[p].normalized()};
    run.epochs.push_back(e);
    const bool cal = calibrated && k > 1;
    for (int p = 0; p < 4; ++p) {
      gpsatt::eval::LosRow l;
      l.t = e.t;
      l.prn = p + 1;
      l.raw = r_raw * dirs[p].normalized();
      l.cal_valid = cal;
      l.cal = r_cal * dirs[p].normalized();
      run.los.push_back(l);
    }
    gpsatt::eval::AttitudeRow a;
    a.t = e.t;
    a.n_sv = 4;
    a.raw_valid = true;
    a.raw = Eigen::Quaterniond(Eigen::AngleAxisd(20.0 * kArcmin, Eigen::Vector3d::UnitZ()));
    a.cal_valid = cal;
    a.cal = Eigen::Quaterniond(Eigen::AngleAxisd(5.0 * kArcmin, Eigen::Vector3d::UnitX()));
    run.attitude.push_back(a);
  }
  gpsatt::eval::join(run);
  return run;
}

}  // namespace

TEST_GROUP(EvalReport){};

TEST(EvalReport, BeforeAndAfterAreOverTheSameCalibratedEpochs) {
  const gpsatt::eval::Report r = gpsatt::eval::evaluate(make_run(true));
  UNSIGNED_LONGS_EQUAL(4, r.evaluation_epochs);
  UNSIGNED_LONGS_EQUAL(3, r.calibrated_epochs);
  CHECK_TRUE(r.calibrated);
  UNSIGNED_LONGS_EQUAL(3, r.before.epochs);
  UNSIGNED_LONGS_EQUAL(3, r.after.epochs);
  UNSIGNED_LONGS_EQUAL(12, r.before.los_samples);
  UNSIGNED_LONGS_EQUAL(12, r.after.los_samples);
  UNSIGNED_LONGS_EQUAL(16, r.raw_all.los_samples);   // raw over all 4 evaluation epochs
  const double tol = 0.5 * (10.0 * kArcmin) * 10.0;  // second order, arc-minutes
  DOUBLES_EQUAL(10.0, (*r.before.misalignment)(0), tol);
  DOUBLES_EQUAL(2.0, (*r.after.misalignment)(1), tol);
  DOUBLES_EQUAL(20.0, r.before.attitude_error->p50, 1e-9);
  DOUBLES_EQUAL(5.0, r.after.attitude_error->p50, 1e-9);
  CHECK_TRUE(r.thesis != nullptr);
  STRCMP_EQUAL("thesis-known", r.thesis->key);
  const std::string json = gpsatt::eval::report_json(r);
  CHECK_TRUE(json.find("\"calibrated\": true") != std::string::npos);
  CHECK_TRUE(json.find("\"evaluation_epochs\": 4, \"calibrated_epochs\": 3") != std::string::npos);
}

TEST(EvalReport, WithoutACalibratedSolutionAfterIsNullAndSaysSo) {
  const gpsatt::eval::Report r = gpsatt::eval::evaluate(make_run(false));
  CHECK_FALSE(r.calibrated);
  UNSIGNED_LONGS_EQUAL(4, r.before.epochs);
  UNSIGNED_LONGS_EQUAL(16, r.before.los_samples);
  CHECK_FALSE(r.after.misalignment.has_value());
  CHECK_FALSE(r.after.attitude_error.has_value());
  const std::string json = gpsatt::eval::report_json(r);
  CHECK_TRUE(json.find("\"misalignment_arcmin\": {\"before\": [") != std::string::npos);
  CHECK_TRUE(json.find("\"after\": null}") != std::string::npos);
  CHECK_TRUE(json.find("no calibrated solution") != std::string::npos);
  const std::string md = gpsatt::eval::report_markdown(r);
  CHECK_TRUE(md.find("no calibrated solution") != std::string::npos);
  CHECK_FALSE(r.by_nsv.empty());
  CHECK_FALSE(r.by_nsv[0].after.has_value());
}

TEST(EvalReport, ScenarioNamesPickTheirThesisCase) {
  STRCMP_EQUAL("thesis-unknown", gpsatt::eval::match_thesis_case("thesis-unknown")->key);
  STRCMP_EQUAL("misalign-y-known", gpsatt::eval::match_thesis_case("misalign-y-known")->key);
  STRCMP_EQUAL("thesis-known", gpsatt::eval::match_thesis_case("thesis-known-nomp")->key);
  CHECK_TRUE(gpsatt::eval::match_thesis_case("thesis-knownish") == nullptr);
  CHECK_TRUE(gpsatt::eval::match_thesis_case("quick") == nullptr);
  // The thesis data as method.md section 9 gives it.
  DOUBLES_EQUAL(27.237, *gpsatt::eval::match_thesis_case("thesis-known")->distortion_before[3],
                0.0);
  DOUBLES_EQUAL(13.156, *gpsatt::eval::match_thesis_case("thesis-unknown")->distortion_after[3],
                0.0);
}
