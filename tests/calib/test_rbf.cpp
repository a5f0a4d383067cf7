// The radial-basis model and its conjugate-gradient trainer (fsw/calib/rbf.hpp).
#include "fsw/calib/packed_cholesky.hpp"
#include "fsw/calib/rbf.hpp"
#include "fsw/calib/rng.hpp"
#include "fsw/core/types.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "CppUTest/TestHarness.h"

using namespace gpsatt;
using namespace gpsatt::calib;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A small fit of the trainer's concept: random points of the disk, targets
// the points plus a smooth correction; every 4th sample held out.
class SmallFit {
 public:
  static constexpr std::size_t kMaxSamples = 160;
  void build(std::uint64_t seed) {
    Xoshiro256 rng(seed);
    const double r = 1.5;
    for (std::size_t i = 0; i < kMaxSamples; ++i) {
      Vec2 p(r, r);
      for (int attempt = 0; attempt < 64 && p.squaredNorm() > r * r; ++attempt) {
        p = Vec2(rng.uniform(-r, r), rng.uniform(-r, r));
      }
      in_[i] = p;
      target_[i] = p + Vec2(0.004 * std::sin(2.1 * p.x() + 0.3) + 0.002 * p.x() * p.y(),
                            0.006 * std::cos(1.7 * p.y() - 0.4 * p.x()) - 0.003);
    }
    count_ = kMaxSamples;
    bad_ = kMaxSamples;
  }
  std::size_t sample_count() const { return count_; }
  bool is_validation(std::size_t i) const { return i % 4 == 3; }
  Status pair(std::size_t i, Vec2* in, Vec2* target) const {
    if (i >= count_ || i == bad_) {
      return Status::Rejected;
    }
    *in = in_[i];
    *target = target_[i];
    return Status::Ok;
  }
  std::size_t count_ = 0;
  std::size_t bad_ = kMaxSamples;  // a sample the fit refuses
  std::array<Vec2, kMaxSamples> in_{};
  std::array<Vec2, kMaxSamples> target_{};
};

constexpr double kSpacing = 0.5;  // 52 centres: a normal matrix small enough to solve directly
constexpr std::size_t kMaxK = 64;

// Static, like the flight's (the trainer is 49 KiB): one model and one
// trainer for every test of the file.
SmallFit g_fit;
Rbf g_model;
RbfCg g_cg;
std::array<double, 2 * kMaxK> g_saved{};
std::array<double, kMaxK*(kMaxK + 1) / 2> g_normal{};  // packed lower triangle
std::array<double, 2 * kMaxK> g_rhs{};

// The direct solution of the same ridge system, (F^T F + lambda I) c = F^T y,
// F built densely from the direct Gaussian formula (not the factored one),
// lambda = ridge trace(F^T F) / K, by the packed Cholesky; the two columns
// in g_rhs (x at 2k, y at 2k + 1).
bool direct_solve(const Rbf& m, double ridge) {
  const std::size_t k_count = m.size();
  const double h = m.spacing();
  g_normal.fill(0.0);
  g_rhs.fill(0.0);
  std::array<double, kMaxK> phi{};
  double trace = 0.0;
  for (std::size_t i = 0; i < g_fit.sample_count(); ++i) {
    if (g_fit.is_validation(i)) {
      continue;
    }
    Vec2 in;
    Vec2 t;
    CHECK(g_fit.pair(i, &in, &t) == Status::Ok);
    for (std::size_t k = 0; k < k_count; ++k) {
      phi[k] = std::exp(-(in - m.centre(k)).squaredNorm() / (2.0 * h * h));
      trace += phi[k] * phi[k];
      g_rhs[2 * k] += phi[k] * (t.x() - in.x());
      g_rhs[2 * k + 1] += phi[k] * (t.y() - in.y());
    }
    for (std::size_t a = 0; a < k_count; ++a) {
      for (std::size_t b = 0; b <= a; ++b) {
        g_normal[packed_index(a, b)] += phi[a] * phi[b];
      }
    }
  }
  const double lambda = ridge * trace / static_cast<double>(k_count);
  for (std::size_t a = 0; a < k_count; ++a) {
    g_normal[packed_index(a, a)] += lambda;
  }
  if (packed_cholesky<kMaxK>(g_normal.data(), k_count) != k_count) {
    return false;
  }
  std::array<double, kMaxK> col{};
  for (std::size_t o = 0; o < 2; ++o) {
    for (std::size_t k = 0; k < k_count; ++k) {
      col[k] = g_rhs[2 * k + o];
    }
    packed_cholesky_solve<kMaxK>(g_normal.data(), k_count, col.data());
    for (std::size_t k = 0; k < k_count; ++k) {
      g_rhs[2 * k + o] = col[k];
    }
  }
  return true;
}

double relative_difference(const Rbf& m) {
  double diff = 0.0;
  double norm = 0.0;
  for (std::size_t j = 0; j < 2 * m.size(); ++j) {
    diff += (m.coefficients()[j] - g_rhs[j]) * (m.coefficients()[j] - g_rhs[j]);
    norm += g_rhs[j] * g_rhs[j];
  }
  return std::sqrt(diff / norm);
}

}  // namespace

// clang-format off
TEST_GROUP(Rbf) {
  void setup() override { g_fit.build(7); }
};
// clang-format on

TEST(Rbf, TheLatticeHasTheCentreCountsOfTheOfflineFits) {
  // tools/calibrators.py RadialBasis.centres() (docs/calibrators.md): 845
  // Gaussians at 0.1, 401 at 0.15, 241 at 0.2, 161 at 0.25.
  UNSIGNED_LONGS_EQUAL(845, Rbf::centre_count(0.1));
  UNSIGNED_LONGS_EQUAL(401, Rbf::centre_count(0.15));
  UNSIGNED_LONGS_EQUAL(241, Rbf::centre_count(0.2));
  UNSIGNED_LONGS_EQUAL(161, Rbf::centre_count(0.25));
  CHECK(Rbf::centre_count(0.1) <= Rbf::kMaxCentres);
  CHECK(g_model.configure(0.1) == Status::Ok);
  UNSIGNED_LONGS_EQUAL(845, g_model.size());
  // Every centre within the mask radius plus one spacing, on the lattice.
  for (std::size_t k = 0; k < g_model.size(); ++k) {
    const Vec2 z = g_model.centre(k);
    CHECK(z.norm() <= Rbf::kMaskRadius + 0.1 + 1e-12);
    DOUBLES_EQUAL(std::round(z.x() / 0.1), z.x() / 0.1, 1e-9);
    DOUBLES_EQUAL(std::round(z.y() / 0.1), z.y() / 0.1, 1e-9);
  }
  // Past the lattice: the origin, never a read beyond it.
  CHECK(g_model.centre(g_model.size()) == Vec2::Zero());
  CHECK(g_model.centre(100000) == Vec2::Zero());
  CHECK(g_model.centre(g_model.size() - 1) != Vec2::Zero());
}

TEST(Rbf, RefusesSpacingsOutsideTheCapacityOrNotFinite) {
  CHECK(g_model.configure(0.25) == Status::Ok);
  const double bad[] = {0.0, -0.1, 0.05, kNaN, std::numeric_limits<double>::infinity()};
  for (double h : bad) {
    UNSIGNED_LONGS_EQUAL(0, Rbf::centre_count(h));
    CHECK(g_model.configure(h) == Status::InvalidArgument);
    UNSIGNED_LONGS_EQUAL(161, g_model.size());  // no change
    DOUBLES_EQUAL(0.25, g_model.spacing(), 0.0);
  }
}

TEST(Rbf, EvaluatesTheGaussianSumFromItsFactoredKernels) {
  CHECK(g_model.configure(0.2) == Status::Ok);
  const Vec2 p(0.33, -0.71);
  // The identity while every coefficient is zero.
  DOUBLES_EQUAL(0.0, (g_model.evaluate(p) - p).norm(), 0.0);
  Vec2 expected = p;
  for (std::size_t k = 0; k < g_model.size(); k += 7) {
    const double cx = 1e-3 * static_cast<double>(k % 5) - 2e-3;
    const double cy = 5e-4 * static_cast<double>(k % 3);
    g_model.coefficients()[2 * k] = cx;
    g_model.coefficients()[2 * k + 1] = cy;
    const double phi = std::exp(-(p - g_model.centre(k)).squaredNorm() / (2.0 * 0.2 * 0.2));
    expected += Vec2(cx, cy) * phi;
  }
  CHECK((expected - p).norm() > 1e-4);  // not the identity
  DOUBLES_EQUAL(0.0, (g_model.evaluate(p) - expected).norm(), 1e-15);
  CHECK_TRUE(g_model.finite());
  g_model.coefficients()[3] = kNaN;
  CHECK_FALSE(g_model.finite());
}

TEST(Rbf, ConjugateGradientsReachTheDirectSolutionOfTheSameRidgeSystem) {
  CHECK(g_model.configure(kSpacing) == Status::Ok);
  CHECK(g_model.size() <= kMaxK);
  CHECK(g_model.size() > 40);
  const double ridge = 1e-2;
  CHECK_TRUE(direct_solve(g_model, ridge));
  CHECK(g_cg.start(&g_fit, &g_model, ridge, 200) == Status::Ok);
  CHECK(g_cg.step(&g_fit, &g_model, 1000) == LmState::IterationLimit);
  UNSIGNED_LONGS_EQUAL(200, g_cg.iterations());
  // Measured on the host: agree to 1.1e-13 (relative) after 200 iterations.
  CHECK(relative_difference(g_model) < 1e-9);
}

TEST(Rbf, AFewIterationsAreNotTheSolutionAndTheLimitIsKept) {
  // The comparison above can fail: three iterations are far from it (0.79
  // relative, measured).
  CHECK(g_model.configure(kSpacing) == Status::Ok);
  CHECK_TRUE(direct_solve(g_model, 1e-4));
  CHECK(g_cg.start(&g_fit, &g_model, 1e-4, 3) == Status::Ok);
  CHECK(g_cg.step(&g_fit, &g_model, 1000) == LmState::IterationLimit);
  UNSIGNED_LONGS_EQUAL(3, g_cg.iterations());
  CHECK(relative_difference(g_model) > 1e-3);
  // Further calls do nothing.
  CHECK(g_cg.step(&g_fit, &g_model, 1000) == LmState::IterationLimit);
  UNSIGNED_LONGS_EQUAL(3, g_cg.iterations());
}

TEST(Rbf, ARunInSlicesIsBitIdenticalToOneCall) {
  CHECK(g_model.configure(kSpacing) == Status::Ok);
  CHECK(g_cg.start(&g_fit, &g_model, 1e-2, 40) == Status::Ok);
  CHECK(g_cg.step(&g_fit, &g_model, 40) == LmState::IterationLimit);
  for (std::size_t j = 0; j < 2 * g_model.size(); ++j) {
    g_saved[j] = g_model.coefficients()[j];
  }
  CHECK(g_cg.start(&g_fit, &g_model, 1e-2, 40) == Status::Ok);  // from zero again
  std::size_t calls = 0;
  LmState s = LmState::Running;
  while (s == LmState::Running && calls < 100) {
    const std::size_t before = g_cg.iterations();
    s = g_cg.step(&g_fit, &g_model, 7);
    CHECK(g_cg.iterations() - before <= 7);  // bounded work a call
    ++calls;
  }
  CHECK(s == LmState::IterationLimit);
  UNSIGNED_LONGS_EQUAL(6, calls);  // 7 x 5 + 5
  for (std::size_t j = 0; j < 2 * g_model.size(); ++j) {
    DOUBLES_EQUAL(g_saved[j], g_model.coefficients()[j], 0.0);
  }
}

TEST(Rbf, RefusesBadArgumentsAndStopsOnASampleItCannotRead) {
  static Rbf unconfigured;
  CHECK(g_model.configure(kSpacing) == Status::Ok);
  CHECK(g_cg.start<SmallFit>(nullptr, &g_model, 1e-2, 10) == Status::InvalidArgument);
  CHECK(g_cg.start(&g_fit, static_cast<Rbf*>(nullptr), 1e-2, 10) == Status::InvalidArgument);
  CHECK(g_cg.start(&g_fit, &unconfigured, 1e-2, 10) == Status::InvalidArgument);
  CHECK(g_cg.start(&g_fit, &g_model, kNaN, 10) == Status::InvalidArgument);
  CHECK(g_cg.start(&g_fit, &g_model, -1.0, 10) == Status::InvalidArgument);
  CHECK(g_cg.start(&g_fit, &g_model, 1e-2, 0) == Status::InvalidArgument);
  // A training sample the fit refuses at the start...
  g_fit.bad_ = 5;
  CHECK(g_cg.start(&g_fit, &g_model, 1e-2, 10) == Status::Rejected);
  CHECK(g_cg.state() == LmState::NotFinite);
  CHECK(g_cg.step(&g_fit, &g_model, 10) == LmState::NotFinite);
  // ... or during the iterations.
  g_fit.bad_ = SmallFit::kMaxSamples;
  CHECK(g_cg.start(&g_fit, &g_model, 1e-2, 10) == Status::Ok);
  CHECK(g_cg.step(&g_fit, &g_model, 2) == LmState::Running);
  g_fit.bad_ = 5;
  CHECK(g_cg.step(&g_fit, &g_model, 2) == LmState::NotFinite);
  UNSIGNED_LONGS_EQUAL(2, g_cg.iterations());
  // A non-finite target makes the start's sums non-finite.
  g_fit.bad_ = SmallFit::kMaxSamples;
  g_fit.target_[4] = Vec2(kNaN, 0.0);
  CHECK(g_cg.start(&g_fit, &g_model, 1e-2, 10) == Status::Rejected);
  CHECK(g_cg.state() == LmState::NotFinite);
}
