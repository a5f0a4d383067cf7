// The radial-basis calibrator's model and its trainer (issue 12 item 5;
// docs/calibrators.md, fsw/calib/README.md "The radial-basis option").
//
// Model: Gaussian kernels of width h centred on the square lattice of
// spacing h of the stereographic plane, the centres within the mask radius
// plus one spacing (tools/calibrators.py RadialBasis):
//
//   out = p + sum_k c_k exp(-|p - z_k|^2 / (2 h^2)),   c_k in R^2
//
// The kernel of a lattice centre factors into one exponential per axis, so
// a point's kernels cost 2 (2 n + 1) exponentials (n the lattice half-width)
// and one product each.
//
// Trainer (RbfCg): the ridge normal equations (F^T F + lambda I) c = F^T y
// (F the kernels of the training samples, y the corrections target - input,
// lambda = ridge trace(F^T F) / K) solved by conjugate gradients from zero
// for a fixed number of iterations, matrix-free: each iteration evaluates
// the training samples' kernels twice (F d, then F^T of it); the normal
// matrix is never formed. The two output columns are two independent CG
// runs sharing the kernel evaluations. Static, bounded: every loop is
// bounded by a capacity of fsw/core/capacities.hpp or the iteration limit.
#pragma once

#include "fsw/calib/lm_state.hpp"
#include "fsw/calib/mlp.hpp"
#include "fsw/core/capacities.hpp"
#include "fsw/core/status.hpp"
#include "fsw/core/types.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace gpsatt::calib {

class Rbf {
 public:
  static constexpr std::size_t kMaxCentres = cap::kMaxRbfCentres;
  static constexpr std::size_t kMaxHalf = cap::kMaxRbfHalf;
  static constexpr std::size_t kLine = 2 * kMaxHalf + 1;   // lattice points along an axis
  static constexpr double kMaskRadius = Mlp::kInputScale;  // the 15 deg mask, stereographic

  // The lattice of one point's kernels: ex[i] = exp(-(x - (i - n) h)^2 / (2 h^2)).
  struct Factors {
    std::array<double, kLine> ex{};
    std::array<double, kLine> ey{};
  };

  // Centres of a lattice of spacing h; 0 when h is not finite and positive
  // or the lattice exceeds a capacity.
  static std::size_t centre_count(double spacing);

  // Builds the lattice; every coefficient zero (the identity).
  // InvalidArgument (and no change) when centre_count(spacing) is 0.
  [[nodiscard]] Status configure(double spacing);

  std::size_t size() const { return count_; }
  double spacing() const { return spacing_; }
  Vec2 centre(std::size_t k) const;

  // Coefficients, two a centre: (c_k)_x at 2k, (c_k)_y at 2k + 1.
  double* coefficients() { return c_.data(); }
  const double* coefficients() const { return c_.data(); }
  void set_identity();
  bool finite() const;

  void factors(const Vec2& p, Factors* f) const;
  double kernel(const Factors& f, std::size_t k) const { return f.ex[ix_[k]] * f.ey[iy_[k]]; }

  // The corrected stereographic (x, y) of a measured one.
  Vec2 evaluate(const Vec2& p) const;

 private:
  double spacing_ = 0.0;
  std::size_t half_ = 0;
  std::size_t count_ = 0;
  std::array<std::uint8_t, kMaxCentres> ix_{};  // lattice column + half, < 2 half + 1
  std::array<std::uint8_t, kMaxCentres> iy_{};
  std::array<double, 2 * kMaxCentres> c_{};
};

static_assert(Rbf::kLine <= 255, "lattice indices are 8-bit");

// The fit the trainer reads (WindowFit, or a test's): sample_count(),
// is_validation(i), pair(i, &input, &target) -> Status, kMaxSamples.
class RbfCg {
 public:
  // Zeroes the model's coefficients, accumulates F^T y and the trace over the
  // training samples, sets lambda. Rejected (state NotFinite) when a
  // training sample cannot be read or a sum is not finite; InvalidArgument
  // for a null fit or model, an unconfigured model, a ridge not finite and
  // >= 0 or no iterations.
  template <class Fit>
  [[nodiscard]] Status start(const Fit* fit, Rbf* model, double ridge, std::size_t iterations);

  // At most `budget` CG iterations on the model started; Running while
  // iterations remain, IterationLimit when done, NotFinite on a bad sample
  // or a non-finite step (the coefficients are then not to be used).
  template <class Fit>
  LmState step(const Fit* fit, Rbf* model, std::size_t budget);

  LmState state() const { return state_; }
  std::size_t iterations() const { return iterations_; }
  double lambda() const { return lambda_; }
  // Squared norm of the normal equations' residual, per output.
  double residual_squared(std::size_t o) const { return o < 2 ? rr_[o] : 0.0; }

 private:
  // ad = (F^T F + lambda I) d over the training samples; false on a bad sample.
  template <class Fit>
  bool apply(const Fit* fit, const Rbf& model);

  LmState state_ = LmState::Idle;
  std::size_t iterations_ = 0;
  std::size_t max_iterations_ = 0;
  double lambda_ = 0.0;
  std::array<double, 2> rr_{};
  std::array<double, 2 * Rbf::kMaxCentres> r_{};   // residual of the normal equations
  std::array<double, 2 * Rbf::kMaxCentres> d_{};   // search direction
  std::array<double, 2 * Rbf::kMaxCentres> ad_{};  // the normal matrix times d
  Rbf::Factors f_{};                               // one sample's kernel factors
};

// ---- RbfCg (templates) --------------------------------------------------------

template <class Fit>
Status RbfCg::start(const Fit* fit, Rbf* model, double ridge, std::size_t iterations) {
  if (fit == nullptr || model == nullptr || model->size() == 0 || !std::isfinite(ridge) ||
      ridge < 0.0 || iterations == 0) {
    return Status::InvalidArgument;
  }
  model->set_identity();
  const std::size_t k_count = model->size();
  state_ = LmState::NotFinite;
  iterations_ = 0;
  max_iterations_ = iterations;
  for (std::size_t j = 0; j < 2 * k_count && j < 2 * Rbf::kMaxCentres; ++j) {
    r_[j] = 0.0;
  }
  double trace = 0.0;
  for (std::size_t i = 0; i < fit->sample_count() && i < Fit::kMaxSamples; ++i) {
    if (fit->is_validation(i)) {
      continue;
    }
    Vec2 in;
    Vec2 target;
    if (fit->pair(i, &in, &target) != Status::Ok) {
      return Status::Rejected;
    }
    const Vec2 y = target - in;
    model->factors(in, &f_);
    for (std::size_t k = 0; k < k_count && k < Rbf::kMaxCentres; ++k) {
      const double phi = model->kernel(f_, k);
      r_[2 * k] += phi * y.x();
      r_[2 * k + 1] += phi * y.y();
      trace += phi * phi;
    }
  }
  lambda_ = ridge * trace / static_cast<double>(k_count);
  rr_ = {0.0, 0.0};
  for (std::size_t k = 0; k < k_count && k < Rbf::kMaxCentres; ++k) {
    d_[2 * k] = r_[2 * k];
    d_[2 * k + 1] = r_[2 * k + 1];
    rr_[0] += r_[2 * k] * r_[2 * k];
    rr_[1] += r_[2 * k + 1] * r_[2 * k + 1];
  }
  if (!std::isfinite(lambda_) || !std::isfinite(rr_[0]) || !std::isfinite(rr_[1])) {
    return Status::Rejected;
  }
  state_ = LmState::Running;
  return Status::Ok;
}

template <class Fit>
bool RbfCg::apply(const Fit* fit, const Rbf& model) {
  const std::size_t k_count = model.size();
  for (std::size_t j = 0; j < 2 * k_count && j < 2 * Rbf::kMaxCentres; ++j) {
    ad_[j] = lambda_ * d_[j];
  }
  for (std::size_t i = 0; i < fit->sample_count() && i < Fit::kMaxSamples; ++i) {
    if (fit->is_validation(i)) {
      continue;
    }
    Vec2 in;
    Vec2 target;
    if (fit->pair(i, &in, &target) != Status::Ok) {
      return false;
    }
    model.factors(in, &f_);
    double fx = 0.0;
    double fy = 0.0;
    for (std::size_t k = 0; k < k_count && k < Rbf::kMaxCentres; ++k) {
      const double phi = model.kernel(f_, k);
      fx += phi * d_[2 * k];
      fy += phi * d_[2 * k + 1];
    }
    for (std::size_t k = 0; k < k_count && k < Rbf::kMaxCentres; ++k) {
      const double phi = model.kernel(f_, k);
      ad_[2 * k] += phi * fx;
      ad_[2 * k + 1] += phi * fy;
    }
  }
  return true;
}

template <class Fit>
LmState RbfCg::step(const Fit* fit, Rbf* model, std::size_t budget) {
  if (state_ != LmState::Running || fit == nullptr || model == nullptr) {
    return state_;
  }
  const std::size_t k_count = model->size();
  double* c = model->coefficients();
  for (std::size_t b = 0; b < budget && iterations_ < max_iterations_; ++b) {
    if (!apply(fit, *model)) {
      state_ = LmState::NotFinite;
      return state_;
    }
    for (std::size_t o = 0; o < 2; ++o) {
      double dad = 0.0;
      for (std::size_t k = 0; k < k_count && k < Rbf::kMaxCentres; ++k) {
        dad += d_[2 * k + o] * ad_[2 * k + o];
      }
      const double alpha = rr_[o] / (dad > 1e-300 ? dad : 1e-300);
      double rr_new = 0.0;
      for (std::size_t k = 0; k < k_count && k < Rbf::kMaxCentres; ++k) {
        c[2 * k + o] += alpha * d_[2 * k + o];
        r_[2 * k + o] -= alpha * ad_[2 * k + o];
        rr_new += r_[2 * k + o] * r_[2 * k + o];
      }
      const double beta = rr_new / (rr_[o] > 1e-300 ? rr_[o] : 1e-300);
      if (!std::isfinite(alpha) || !std::isfinite(beta) || !std::isfinite(rr_new)) {
        state_ = LmState::NotFinite;
        return state_;
      }
      for (std::size_t k = 0; k < k_count && k < Rbf::kMaxCentres; ++k) {
        d_[2 * k + o] = r_[2 * k + o] + beta * d_[2 * k + o];
      }
      rr_[o] = rr_new;
    }
    ++iterations_;
  }
  if (iterations_ >= max_iterations_) {
    state_ = LmState::IterationLimit;
  }
  return state_;
}

}  // namespace gpsatt::calib
