// The network's fit to a set of (input, target) pairs in stereographic
// coordinates, as a least-squares Model for LevenbergMarquardt.
//
// Residuals of sample i: Mlp::evaluate(input_i) - target_i (2 a sample).
// The pairs stay where the caller keeps them (no copy); every
// validation_stride-th sample (i % stride == stride - 1) is held out for
// validation, none when the stride is 0.
#pragma once

#include "fsw/calib/mlp.hpp"
#include "fsw/core/status.hpp"
#include "fsw/core/types.hpp"

#include <cstddef>

namespace gpsatt::calib {

template <std::size_t NS>
class MlpFit {
 public:
  static constexpr std::size_t kResiduals = 2;
  // A constant expression; see LevenbergMarquardt for the NOLINT.
  // NOLINTNEXTLINE(bugprone-dynamic-static-initializers)
  static constexpr std::size_t kMaxSamples = NS;

  // InvalidArgument (and an empty fit) on a bad hidden count, null arrays,
  // more than NS pairs or a stride of 1 (nothing left to train on).
  Status configure(std::size_t hidden, const Vec2* inputs, const Vec2* targets, std::size_t count,
                   std::size_t validation_stride) {
    count_ = 0;
    if (hidden == 0 || hidden > Mlp::kMaxHidden || inputs == nullptr || targets == nullptr ||
        count > NS || validation_stride == 1) {
      return Status::InvalidArgument;
    }
    hidden_ = hidden;
    inputs_ = inputs;
    targets_ = targets;
    count_ = count;
    stride_ = validation_stride;
    return Status::Ok;
  }

  std::size_t parameter_count() const { return Mlp::parameter_count(hidden_); }
  std::size_t sample_count() const { return count_; }
  bool is_validation(std::size_t i) const { return stride_ > 0 && i % stride_ == stride_ - 1; }

  Status residuals(std::size_t i, const double* params, double* r) const {
    const Vec2 out = Mlp::evaluate(hidden_, params, inputs_[i]);
    r[0] = out.x() - targets_[i].x();
    r[1] = out.y() - targets_[i].y();
    return Status::Ok;
  }

  // The Gram structure (lm_gram.hpp): the hidden count and sample i's
  // residuals with its Gram vector (4 hidden + 1 values).
  static constexpr bool kGramStructure = true;
  std::size_t hidden() const { return hidden_; }
  Status residuals_and_gram_vector(std::size_t i, const double* params, double* r,
                                   double* v) const {
    const Vec2 out = Mlp::evaluate_with_gram_vector(hidden_, params, inputs_[i], v);
    r[0] = out.x() - targets_[i].x();
    r[1] = out.y() - targets_[i].y();
    return Status::Ok;
  }

  Status residuals_and_jacobian(std::size_t i, const double* params, double* r, double* rows,
                                std::size_t stride) const {
    const Vec2 out = Mlp::evaluate_with_jacobian(hidden_, params, inputs_[i], rows, rows + stride);
    r[0] = out.x() - targets_[i].x();
    r[1] = out.y() - targets_[i].y();
    return Status::Ok;
  }

 private:
  std::size_t hidden_ = 0;
  const Vec2* inputs_ = nullptr;
  const Vec2* targets_ = nullptr;
  std::size_t count_ = 0;
  std::size_t stride_ = 0;
};

}  // namespace gpsatt::calib
