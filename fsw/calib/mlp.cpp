#include "fsw/calib/mlp.hpp"

#include "fsw/calib/rng.hpp"
#include "fsw/core/assert.hpp"

#include <cmath>

namespace gpsatt::calib {

Status Mlp::configure(std::size_t hidden) {
  if (hidden == 0 || hidden > kMaxHidden) {
    return Status::InvalidArgument;
  }
  hidden_ = hidden;
  set_identity();
  return Status::Ok;
}

void Mlp::set_identity() {
  for (double& p : params_) {
    p = 0.0;
  }
}

void Mlp::initialize_nguyen_widrow(std::uint64_t seed) {
  GPSATT_ASSERT(hidden_ > 0);
  set_identity();
  Xoshiro256 rng(seed);
  // Each hidden unit's weight vector gets the norm beta = 0.7 H^(1/n), n = 2
  // inputs, so the units' active regions tile the unit disk; the biases are
  // uniform in [-beta, beta] to spread the regions' centres over it.
  const double beta = 0.7 * std::sqrt(static_cast<double>(hidden_));
  for (std::size_t j = 0; j < hidden_; ++j) {
    double w0 = 0.0;
    double w1 = 0.0;
    double norm = 0.0;
    // A direction drawn uniformly in the square, redrawn if nearly zero
    // (bounded: the chance of 8 such draws in a row is below 1e-40).
    for (int attempt = 0; attempt < 8 && norm < 1e-3; ++attempt) {
      w0 = rng.uniform(-1.0, 1.0);
      w1 = rng.uniform(-1.0, 1.0);
      norm = std::sqrt(w0 * w0 + w1 * w1);
    }
    if (norm < 1e-3) {
      w0 = 1.0;
      w1 = 0.0;
      norm = 1.0;
    }
    params_[w1_index(hidden_, j, 0)] = beta * w0 / norm;
    params_[w1_index(hidden_, j, 1)] = beta * w1 / norm;
    params_[b1_index(hidden_, j)] = rng.uniform(-beta, beta);
  }
}

Status Mlp::set_parameters(const double* params, std::size_t count) {
  if (params == nullptr || count != parameter_count()) {
    return Status::InvalidArgument;
  }
  for (std::size_t p = 0; p < count && p < kMaxParameters; ++p) {
    if (!std::isfinite(params[p])) {
      return Status::NotFinite;
    }
  }
  for (std::size_t p = 0; p < count && p < kMaxParameters; ++p) {
    params_[p] = params[p];
  }
  return Status::Ok;
}

namespace {

// The forward pass, and with kJacobian its rows (row_x, row_y: d out / d
// params), or with kGram the sample's Gram vector (into row_x), in one loop
// over the hidden units; evaluate(), evaluate_with_jacobian() and
// evaluate_with_gram_vector() are its instances (the same arithmetic for
// the outputs).
template <bool kJacobian, bool kGram = false>
Vec2 forward(std::size_t hidden, const double* params, const Vec2& xy, double* row_x,
             double* row_y) {
  GPSATT_ASSERT(hidden <= Mlp::kMaxHidden);
  const double xn = xy.x() / Mlp::kInputScale;
  const double yn = xy.y() / Mlp::kInputScale;
  double out_x = xy.x() + params[Mlp::b2_index(hidden, 0)];
  double out_y = xy.y() + params[Mlp::b2_index(hidden, 1)];
  for (std::size_t j = 0; j < hidden && j < Mlp::kMaxHidden; ++j) {
    const double a = params[Mlp::w1_index(hidden, j, 0)] * xn +
                     params[Mlp::w1_index(hidden, j, 1)] * yn + params[Mlp::b1_index(hidden, j)];
    const double h = std::tanh(a);
    const double vx = params[Mlp::w2_index(hidden, 0, j)];
    const double vy = params[Mlp::w2_index(hidden, 1, j)];
    out_x += vx * h;
    out_y += vy * h;
    if constexpr (kJacobian) {
      // Through the hidden unit: d out_o / d a_j = W2(o,j) (1 - h^2).
      const double slope = 1.0 - h * h;  // d tanh(a) / da
      const double gx = vx * slope;
      const double gy = vy * slope;
      row_x[Mlp::w1_index(hidden, j, 0)] = gx * xn;
      row_x[Mlp::w1_index(hidden, j, 1)] = gx * yn;
      row_y[Mlp::w1_index(hidden, j, 0)] = gy * xn;
      row_y[Mlp::w1_index(hidden, j, 1)] = gy * yn;
      row_x[Mlp::b1_index(hidden, j)] = gx;
      row_y[Mlp::b1_index(hidden, j)] = gy;
      // The output layer: each output sees only its own row of W2.
      row_x[Mlp::w2_index(hidden, 0, j)] = h;
      row_x[Mlp::w2_index(hidden, 1, j)] = 0.0;
      row_y[Mlp::w2_index(hidden, 0, j)] = 0.0;
      row_y[Mlp::w2_index(hidden, 1, j)] = h;
    }
    if constexpr (kGram) {
      const double slope = 1.0 - h * h;
      row_x[2 * j] = slope * xn;
      row_x[2 * j + 1] = slope * yn;
      row_x[2 * hidden + j] = slope;
      row_x[3 * hidden + j] = h;
    }
  }
  if constexpr (kGram) {
    row_x[4 * hidden] = 1.0;
  }
  if constexpr (kJacobian) {
    row_x[Mlp::b2_index(hidden, 0)] = 1.0;
    row_x[Mlp::b2_index(hidden, 1)] = 0.0;
    row_y[Mlp::b2_index(hidden, 0)] = 0.0;
    row_y[Mlp::b2_index(hidden, 1)] = 1.0;
  }
  return Vec2(out_x, out_y);
}

}  // namespace

Vec2 Mlp::evaluate(std::size_t hidden, const double* params, const Vec2& xy) {
  return forward<false>(hidden, params, xy, nullptr, nullptr);
}

Vec2 Mlp::evaluate_with_jacobian(std::size_t hidden, const double* params, const Vec2& xy,
                                 double* row_x, double* row_y) {
  return forward<true>(hidden, params, xy, row_x, row_y);
}

Vec2 Mlp::evaluate_with_gram_vector(std::size_t hidden, const double* params, const Vec2& xy,
                                    double* v) {
  return forward<false, true>(hidden, params, xy, v, nullptr);
}

}  // namespace gpsatt::calib
