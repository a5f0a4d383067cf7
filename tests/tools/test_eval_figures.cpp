// The figures of method.md section 7 on hand-made cases (docs/evaluation.md).
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "tools/eval/figures.hpp"

#include "CppUTest/TestHarness.h"

using gpsatt::eval::kPi;
using gpsatt::eval::kRadToArcmin;

namespace {

constexpr double kArcmin = 1.0 / kRadToArcmin;

// n directions spread uniformly over the antenna's visible cap (elevation
// above the antenna plane from the 15 degree mask to the boresight).
std::vector<Eigen::Vector3d> cap_directions(std::size_t n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> z(std::sin(15.0 * kPi / 180.0), 1.0);
  std::uniform_real_distribution<double> az(0.0, 2.0 * kPi);
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < n; ++i) {
    const double uz = z(gen);
    const double a = az(gen);
    const double rho = std::sqrt(1.0 - uz * uz);
    out.emplace_back(rho * std::cos(a), rho * std::sin(a), uz);
  }
  return out;
}

}  // namespace

TEST_GROUP(EvalFigures){};

TEST(EvalFigures, PureTenArcminuteRotationAboutXIsMisalignmentTenAlongXAndNoDistortion) {
  const double theta = 10.0 * kArcmin;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const std::vector<Eigen::Vector3d> u = cap_directions(3000, 1);
  std::vector<Eigen::Vector3d> u_hat;
  for (const auto& v : u)
    u_hat.push_back(r * v);
  const auto f = gpsatt::eval::field_figures(u, u_hat);
  CHECK_TRUE(f.has_value());
  // The figures are first order in du; what a rotation leaves over is of
  // second order, at most theta^2 / 2 rad (0.0145 arc-minutes here).
  const double tol = 0.5 * theta * theta * kRadToArcmin;
  DOUBLES_EQUAL(10.0, f->misalignment(0) * kRadToArcmin, tol);
  DOUBLES_EQUAL(0.0, f->misalignment(1) * kRadToArcmin, tol);
  DOUBLES_EQUAL(0.0, f->misalignment(2) * kRadToArcmin, tol);
  for (int i = 0; i < 3; ++i)
    DOUBLES_EQUAL(0.0, f->distortion(i) * kRadToArcmin, tol);
  UNSIGNED_LONGS_EQUAL(3000, f->samples);
}

TEST(EvalFigures, RotationAboutAnyAxisIsRecoveredAsThatMisalignment) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const double theta = 7.0 * kArcmin;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(theta, axis).toRotationMatrix();
  const std::vector<Eigen::Vector3d> u = cap_directions(1500, 2);
  std::vector<Eigen::Vector3d> u_hat;
  for (const auto& v : u)
    u_hat.push_back(r * v);
  const auto f = gpsatt::eval::field_figures(u, u_hat);
  CHECK_TRUE(f.has_value());
  const double tol = 0.5 * theta * theta * kRadToArcmin;
  for (int i = 0; i < 3; ++i) {
    DOUBLES_EQUAL(7.0 * axis(i), f->misalignment(i) * kRadToArcmin, tol);
    DOUBLES_EQUAL(0.0, f->distortion(i) * kRadToArcmin, tol);
  }
}

TEST(EvalFigures, RandomSmallIndependentRotationsGiveTheDistortionTheirSampleRmsPredicts) {
  // Each LOS turned by its own rotation omega_p, tangential to it (so that
  // u x du = omega_p to first order), 10 arc-minutes RMS per tangent axis.
  const std::vector<Eigen::Vector3d> u = cap_directions(4000, 3);
  std::mt19937 gen(4);
  std::normal_distribution<double> n01(0.0, 10.0 * kArcmin);
  std::vector<Eigen::Vector3d> u_hat, omega;
  for (const auto& v : u) {
    const Eigen::Vector3d e1 = v.unitOrthogonal();
    const Eigen::Vector3d e2 = v.cross(e1);
    const Eigen::Vector3d w = n01(gen) * e1 + n01(gen) * e2;
    omega.push_back(w);
    u_hat.push_back(Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * v);
  }
  const auto f = gpsatt::eval::field_figures(u, u_hat);
  CHECK_TRUE(f.has_value());

  // The prediction from the rotations themselves: their sample RMS per body
  // axis, less the part the mean misalignment <P>^-1 <omega> takes out.
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  Eigen::Vector3d mean_w = Eigen::Vector3d::Zero();
  for (std::size_t p = 0; p < u.size(); ++p) {
    m += Eigen::Matrix3d::Identity() - u[p] * u[p].transpose();
    mean_w += omega[p];
  }
  const Eigen::Vector3d bar = m.ldlt().solve(mean_w);
  Eigen::Vector3d rms = Eigen::Vector3d::Zero(), pred = Eigen::Vector3d::Zero();
  for (std::size_t p = 0; p < u.size(); ++p) {
    rms += omega[p].cwiseProduct(omega[p]);
    const Eigen::Vector3d r =
        omega[p] - (Eigen::Matrix3d::Identity() - u[p] * u[p].transpose()) * bar;
    pred += r.cwiseProduct(r);
  }
  rms = (rms / static_cast<double>(u.size())).cwiseSqrt();
  pred = (pred / static_cast<double>(u.size())).cwiseSqrt();
  for (int i = 0; i < 3; ++i) {
    // Second-order terms are a fraction of about |omega| / 2 (0.15 %) of each rotation.
    DOUBLES_EQUAL(pred(i), f->distortion(i), 3e-3 * pred(i));
    // The mean removal changes the plain sample RMS by O(1/N) only.
    DOUBLES_EQUAL(rms(i), f->distortion(i), 1e-2 * rms(i));
    // Independent rotations have no common part: the misalignment is the
    // noise of a mean over 4000 samples (about 0.2 arc-minute).
    CHECK(std::fabs(f->misalignment(i)) < 1.0 * kArcmin);
  }
  CHECK(f->distortion(0) >
        5.0 * kArcmin);  // the field is not degenerate: a real distortion was measured
}

TEST(EvalFigures, RefusesAnEmptySampleAndParallelDirections) {
  CHECK_FALSE(gpsatt::eval::field_figures({}, {}).has_value());
  const std::vector<Eigen::Vector3d> same(10, Eigen::Vector3d::UnitZ());
  CHECK_FALSE(gpsatt::eval::field_figures(same, same).has_value());
}

TEST(EvalFigures, KnownAttitudeOffsetGivesItsAngleAndAxis) {
  const Eigen::Quaterniond q_true = Eigen::Quaterniond(0.9, 0.1, -0.3, 0.2).normalized();
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 2.0, -2.0).normalized();
  const double angle = 25.0 * kArcmin;
  // A_hat = R_err A_true: the error rotation is applied in the body frame.
  const Eigen::Quaterniond q_hat = Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)) * q_true;
  DOUBLES_EQUAL(25.0, gpsatt::eval::attitude_error_angle(q_hat, q_true) * kRadToArcmin, 1e-9);
  const Eigen::Vector3d v = gpsatt::eval::attitude_error_vector(q_hat, q_true) * kRadToArcmin;
  for (int i = 0; i < 3; ++i)
    DOUBLES_EQUAL(25.0 * axis(i), v(i), 1e-9);
  // The same check through the matrices A_hat A_true^T.
  const Eigen::Matrix3d e = q_hat.toRotationMatrix() * q_true.toRotationMatrix().transpose();
  DOUBLES_EQUAL(angle, Eigen::AngleAxisd(e).angle(), 1e-12);
}

TEST(EvalFigures, AttitudeErrorIgnoresQuaternionSignAndScale) {
  const Eigen::Quaterniond q_true = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
  Eigen::Quaterniond q_neg = q_true;
  q_neg.coeffs() *= -2.0;  // -2 q: the same rotation
  DOUBLES_EQUAL(0.0, gpsatt::eval::attitude_error_angle(q_neg, q_true), 1e-12);
  const Eigen::Quaterniond q90 =
      Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2.0, Eigen::Vector3d::UnitY())) * q_true;
  DOUBLES_EQUAL(kPi / 2.0, gpsatt::eval::attitude_error_angle(q90, q_true), 1e-12);
}

TEST(EvalFigures, LosErrorIsTheAngleBetweenTheDirections) {
  const Eigen::Vector3d a(0.0, 0.0, 1.0);
  const Eigen::Vector3d b = Eigen::AngleAxisd(3.0 * kArcmin, Eigen::Vector3d::UnitY()) * a;
  DOUBLES_EQUAL(3.0, gpsatt::eval::angle_between(b, a) * kRadToArcmin, 1e-9);
  DOUBLES_EQUAL(0.0, gpsatt::eval::angle_between(a, a), 0.0);
}

TEST(EvalFigures, StereographicMapsBoresightToZeroAndTheMaskToRadius1p5345) {
  const Eigen::Vector2d c = gpsatt::eval::stereographic(Eigen::Vector3d::UnitZ());
  DOUBLES_EQUAL(0.0, c.norm(), 0.0);
  const double el = 15.0 * kPi / 180.0;
  const Eigen::Vector2d m =
      gpsatt::eval::stereographic(Eigen::Vector3d(std::cos(el), 0.0, std::sin(el)));
  DOUBLES_EQUAL(2.0 * std::cos(el) / (1.0 + std::sin(el)), m.norm(), 1e-15);
  DOUBLES_EQUAL(1.5345, m.norm(), 2e-4);  // method.md quotes it to four figures (1.53465)
}

TEST_GROUP(EvalStatistics){};

TEST(EvalStatistics, PercentilesInterpolateLinearlyBetweenOrderStatistics) {
  const std::vector<double> v = {5.0, 1.0, 4.0, 2.0, 3.0};  // unsorted on purpose
  DOUBLES_EQUAL(1.0, *gpsatt::eval::percentile(v, 0.0), 0.0);
  DOUBLES_EQUAL(3.0, *gpsatt::eval::percentile(v, 0.5), 1e-15);
  DOUBLES_EQUAL(4.2, *gpsatt::eval::percentile(v, 0.8), 1e-12);   // h = 3.2
  DOUBLES_EQUAL(4.8, *gpsatt::eval::percentile(v, 0.95), 1e-12);  // h = 3.8
  DOUBLES_EQUAL(5.0, *gpsatt::eval::percentile(v, 1.0), 0.0);
  DOUBLES_EQUAL(2.5, *gpsatt::eval::percentile({2.0, 3.0}, 0.5), 1e-15);
  DOUBLES_EQUAL(7.0, *gpsatt::eval::percentile({7.0}, 0.8), 0.0);
  CHECK_FALSE(gpsatt::eval::percentile({}, 0.5).has_value());
}

TEST(EvalStatistics, DistributionHasRmsMeanAndMax) {
  const auto d = gpsatt::eval::distribution({3.0, 4.0});
  CHECK_TRUE(d.has_value());
  DOUBLES_EQUAL(std::sqrt(12.5), d->rms, 1e-12);
  DOUBLES_EQUAL(3.5, d->mean, 1e-15);
  DOUBLES_EQUAL(4.0, d->max, 0.0);
  DOUBLES_EQUAL(3.8, d->p80, 1e-12);
  UNSIGNED_LONGS_EQUAL(2, d->count);
  CHECK_FALSE(gpsatt::eval::distribution({}).has_value());
}

TEST(EvalStatistics, StandardDeviationIsThePopulationOne) {
  const auto m = gpsatt::eval::mean_std({2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0});
  CHECK_TRUE(m.has_value());
  DOUBLES_EQUAL(5.0, m->mean, 1e-15);
  DOUBLES_EQUAL(2.0, m->std, 1e-12);
  DOUBLES_EQUAL(0.0, gpsatt::eval::mean_std({3.0})->std, 0.0);
}
