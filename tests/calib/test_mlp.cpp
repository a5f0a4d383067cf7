#include "fsw/calib/mlp.hpp"
#include "fsw/core/capacities.hpp"
#include "fsw/core/constants.hpp"
#include "fsw/core/types.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "CppUTest/TestHarness.h"

using gpsatt::Status;
using gpsatt::Vec2;
using gpsatt::calib::Mlp;

namespace {

// A network with every parameter non-zero, so every Jacobian entry is exercised.
void fill_random(Mlp* net, std::uint64_t seed) {
  net->initialize_nguyen_widrow(seed);
  std::array<double, Mlp::kMaxParameters> p{};
  const std::size_t n = net->parameter_count();
  const double* cur = net->parameters();
  for (std::size_t i = 0; i < n; ++i) {
    p[i] = cur[i];
  }
  const std::size_t h = net->hidden();
  for (std::size_t j = 0; j < h; ++j) {
    p[Mlp::w2_index(h, 0, j)] = 0.5 * std::sin(1.0 + static_cast<double>(j));
    p[Mlp::w2_index(h, 1, j)] = 0.7 * std::cos(2.0 + static_cast<double>(j));
  }
  p[Mlp::b2_index(h, 0)] = 0.003;
  p[Mlp::b2_index(h, 1)] = -0.004;
  CHECK(net->set_parameters(p.data(), n) == Status::Ok);
}

}  // namespace

TEST_GROUP(Mlp){};

TEST(Mlp, ParameterCountIsFiveHPlusTwoAndFitsTheCapacity) {
  UNSIGNED_LONGS_EQUAL(202, Mlp::parameter_count(40));
  UNSIGNED_LONGS_EQUAL(gpsatt::cap::kMaxMlpParameters, Mlp::parameter_count(Mlp::kMaxHidden));
  Mlp net;
  CHECK(net.configure(7) == Status::Ok);
  UNSIGNED_LONGS_EQUAL(37, net.parameter_count());
  // The blocks tile [0, P) without gaps: last W1, first b1, last b1, first W2...
  UNSIGNED_LONGS_EQUAL(13, Mlp::w1_index(7, 6, 1));
  UNSIGNED_LONGS_EQUAL(14, Mlp::b1_index(7, 0));
  UNSIGNED_LONGS_EQUAL(21, Mlp::w2_index(7, 0, 0));
  UNSIGNED_LONGS_EQUAL(34, Mlp::w2_index(7, 1, 6));
  UNSIGNED_LONGS_EQUAL(36, Mlp::b2_index(7, 1));
}

TEST(Mlp, RefusesAHiddenCountOutsideOneToTheCapacity) {
  Mlp net;
  CHECK(net.configure(0) == Status::InvalidArgument);
  CHECK(net.configure(Mlp::kMaxHidden + 1) == Status::InvalidArgument);
  CHECK(net.configure(Mlp::kMaxHidden) == Status::Ok);
}

TEST(Mlp, InputScaleIsTheMaskRadius) {
  const double m = gpsatt::constants::kMaskAngle;
  DOUBLES_EQUAL(2.0 * std::cos(m) / (1.0 + std::sin(m)), Mlp::kInputScale, 1e-15);
}

TEST(Mlp, AnInitialisedNetworkIsTheIdentity) {
  Mlp net;
  CHECK(net.configure(40) == Status::Ok);
  net.initialize_nguyen_widrow(123);
  const Vec2 in(0.3, -1.1);
  const Vec2 out = net.evaluate(in);
  DOUBLES_EQUAL(in.x(), out.x(), 0.0);
  DOUBLES_EQUAL(in.y(), out.y(), 0.0);
}

TEST(Mlp, NguyenWidrowIsDeterministicAndScalesTheHiddenWeights) {
  Mlp a;
  Mlp b;
  Mlp c;
  CHECK(a.configure(10) == Status::Ok);
  CHECK(b.configure(10) == Status::Ok);
  CHECK(c.configure(10) == Status::Ok);
  a.initialize_nguyen_widrow(5);
  b.initialize_nguyen_widrow(5);
  c.initialize_nguyen_widrow(6);
  const double beta = 0.7 * std::sqrt(10.0);
  bool any_differs = false;
  for (std::size_t p = 0; p < a.parameter_count(); ++p) {
    DOUBLES_EQUAL(a.parameters()[p], b.parameters()[p], 0.0);
    any_differs = any_differs || a.parameters()[p] != c.parameters()[p];
  }
  CHECK_TRUE(any_differs);
  for (std::size_t j = 0; j < 10; ++j) {
    const double w0 = a.parameters()[Mlp::w1_index(10, j, 0)];
    const double w1 = a.parameters()[Mlp::w1_index(10, j, 1)];
    DOUBLES_EQUAL(beta, std::sqrt(w0 * w0 + w1 * w1), 1e-12);
    const double bias = a.parameters()[Mlp::b1_index(10, j)];
    CHECK(std::fabs(bias) <= beta);
    DOUBLES_EQUAL(0.0, a.parameters()[Mlp::w2_index(10, 0, j)], 0.0);
    DOUBLES_EQUAL(0.0, a.parameters()[Mlp::w2_index(10, 1, j)], 0.0);
  }
}

TEST(Mlp, ForwardPassMatchesTheFormulaWrittenOut) {
  Mlp net;
  CHECK(net.configure(3) == Status::Ok);
  fill_random(&net, 9);
  const double* p = net.parameters();
  const Vec2 in(0.7, 0.4);
  double ox = in.x() + p[Mlp::b2_index(3, 0)];
  double oy = in.y() + p[Mlp::b2_index(3, 1)];
  for (std::size_t j = 0; j < 3; ++j) {
    const double h = std::tanh(p[2 * j] * in.x() / Mlp::kInputScale +
                               p[2 * j + 1] * in.y() / Mlp::kInputScale + p[6 + j]);
    ox += p[9 + j] * h;
    oy += p[12 + j] * h;
  }
  const Vec2 out = net.evaluate(in);
  DOUBLES_EQUAL(ox, out.x(), 1e-15);
  DOUBLES_EQUAL(oy, out.y(), 1e-15);
}

TEST(Mlp, JacobianMatchesCentralDifferencesForEveryParameter) {
  static Mlp net;  // 1.6 KiB of parameters: kept off the test's frame
  CHECK(net.configure(40) == Status::Ok);
  fill_random(&net, 77);
  const std::size_t n = net.parameter_count();
  static std::array<double, Mlp::kMaxParameters> row_x{};
  static std::array<double, Mlp::kMaxParameters> row_y{};
  static std::array<double, Mlp::kMaxParameters> p{};
  const Vec2 inputs[3] = {Vec2(0.2, -0.5), Vec2(-1.3, 0.6), Vec2(0.0, 1.5)};
  double worst = 0.0;
  for (const Vec2& in : inputs) {
    const Vec2 out =
        Mlp::evaluate_with_jacobian(40, net.parameters(), in, row_x.data(), row_y.data());
    const Vec2 plain = net.evaluate(in);
    DOUBLES_EQUAL(plain.x(), out.x(), 1e-15);
    DOUBLES_EQUAL(plain.y(), out.y(), 1e-15);
    for (std::size_t q = 0; q < n; ++q) {
      for (std::size_t i = 0; i < n; ++i) {
        p[i] = net.parameters()[i];
      }
      const double h = 1e-6;
      p[q] += h;
      const Vec2 up = Mlp::evaluate(40, p.data(), in);
      p[q] -= 2.0 * h;
      const Vec2 down = Mlp::evaluate(40, p.data(), in);
      const double fx = (up.x() - down.x()) / (2.0 * h);
      const double fy = (up.y() - down.y()) / (2.0 * h);
      // Central differences are exact to O(h^2) ~ 1e-12 here, plus rounding 1e-10.
      DOUBLES_EQUAL(fx, row_x[q], 1e-8);
      DOUBLES_EQUAL(fy, row_y[q], 1e-8);
      worst = std::fmax(worst, std::fmax(std::fabs(fx - row_x[q]), std::fabs(fy - row_y[q])));
    }
  }
  CHECK(worst < 1e-8);
}

TEST(Mlp, RefusesNonFiniteParametersAndKeepsTheOldOnes) {
  Mlp net;
  CHECK(net.configure(2) == Status::Ok);
  std::array<double, 12> p{};
  p[3] = std::numeric_limits<double>::quiet_NaN();
  CHECK(net.set_parameters(p.data(), 12) == Status::NotFinite);
  CHECK(net.set_parameters(p.data(), 11) == Status::InvalidArgument);
  for (std::size_t i = 0; i < 12; ++i) {
    DOUBLES_EQUAL(0.0, net.parameters()[i], 0.0);
  }
}
