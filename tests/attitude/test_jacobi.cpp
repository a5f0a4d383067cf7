// The bounded Jacobi eigen-iteration behind the q-method.
#include "fsw/attitude/jacobi.hpp"
#include "tests/attitude/test_rng.hpp"

#include <cmath>

#include "CppUTest/TestHarness.h"

using gpsatt::Mat3;
using gpsatt::Mat4;
using gpsatt::Status;
using gpsatt::attitude::jacobi_eigen;

TEST_GROUP(Jacobi){};

TEST(Jacobi, DecomposesRandomSymmetricMatrices) {
  gpsatt::test::Rng rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    Mat4 m;
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j <= i; ++j) {
        m(i, j) = rng.gaussian();
        m(j, i) = m(i, j);
      }
    }
    Mat4 d = m;
    Mat4 v;
    int sweeps = 0;
    CHECK(jacobi_eigen<4>(&d, &v, &sweeps) == Status::Ok);
    CHECK(sweeps <= 10);
    const Mat4 off = d - Mat4(d.diagonal().asDiagonal());
    CHECK(off.norm() <= 1e-16 * m.norm());
    CHECK((v * v.transpose() - Mat4::Identity()).norm() < 1e-14);
    CHECK((v * d.diagonal().asDiagonal() * v.transpose() - m).norm() < 1e-14 * m.norm());
  }
}

TEST(Jacobi, HandlesRepeatedEigenvaluesAndZero) {
  Mat3 d = 2.0 * Mat3::Identity();
  Mat3 v;
  CHECK(jacobi_eigen<3>(&d, &v, nullptr) == Status::Ok);
  CHECK((d - 2.0 * Mat3::Identity()).norm() == 0.0);
  // A rank-one matrix: eigenvalues 3, 0, 0.
  Mat3 r = Mat3::Ones();
  Mat3 vr;
  CHECK(jacobi_eigen<3>(&r, &vr, nullptr) == Status::Ok);
  DOUBLES_EQUAL(3.0, r.diagonal().maxCoeff(), 1e-14);
  DOUBLES_EQUAL(0.0, r.diagonal().minCoeff(), 1e-14);
  Mat3 zero = Mat3::Zero();
  CHECK(jacobi_eigen<3>(&zero, &vr, nullptr) == Status::Ok);
}
