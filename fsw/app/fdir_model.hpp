// The FDIR's measurement model (fdir.hpp, docs/faults.md "FDIR"): an
// attitude from some of the epoch's channels, and the single differences it
// predicts for a channel with their covariance. Internal to fsw/app.
#pragma once

#include "fsw/app/fdir.hpp"
#include "fsw/app/frame.hpp"
#include "fsw/core/capacities.hpp"
#include "fsw/core/types.hpp"
#include "fsw/los/los.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace gpsatt::app::fdir_model {

using ChannelMask = std::uint16_t;  // bit c: channel c of the epoch
static_assert(cap::kMaxChannels <= 16, "a channel mask holds every channel");

// Fewer LOS than this cannot cross-check one of them (the others must still
// give an attitude).
constexpr std::size_t kMinCrossCheck = 3;

inline std::size_t bits(std::uint32_t m) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < 16; ++k) {
    n += (m >> k) & 1U;
  }
  return n;
}

inline ChannelMask bit(std::size_t c) {
  return static_cast<ChannelMask>(1U << c);
}

// An attitude from some of the channels, and its covariance for LOS of
// unit noise (F^-1, body frame: attitude::AttitudeSolution::covariance).
struct Fit {
  Mat3 a = Mat3::Identity();
  Mat3 f_inv = Mat3::Zero();
};

using BodyLos = std::array<Vec3, cap::kMaxChannels>;

// Wahba on the channels of `in` but `skip` (cap::kMaxChannels: none), their
// raw LOS or those of `body`; false for fewer than two or a degenerate set.
bool solve_from(const ChannelSet& channels, ChannelMask in, std::size_t skip, Fit* fit,
                const BodyLos* body = nullptr);

// A channel's single differences against those a fit predicts: the
// residuals r_k = sd_k - d_k - b_k . (A s) / lambda (cycles, every
// baseline) and their covariance C = sigma^2 I + sigma_u^2 G F^-1 G^T, G's
// rows (A s x b_k) / lambda: the measurement's noise and the fit's
// attitude error seen on the predicted LOS (sigma_u^2: a LOS's angular
// variance from single differences of noise sigma, per axis).
struct Prediction {
  los::PerBaseline r{};
  Mat3 c = Mat3::Identity();

  // r^T C^-1 r over the baselines of `mask`.
  double statistic(los::BaselineMask mask) const;
  double variance(std::size_t k) const {
    const auto kk = static_cast<Eigen::Index>(k);
    return c(kk, kk);
  }
};

void predict(const los::LosGeometry& g, const FdirThresholds& th, const ChannelData& ch,
             const Fit& fit, Prediction* out);

// The common step test of baseline k over the channels of `part` (all
// three baselines measured): the attitude from their LOS without k, and
// the sum of their residuals on k against it, whose variance is the single
// differences' n sigma^2 and the fit's attitude error seen on all of them
// at once, sigma_u^2 g^T F^-1 g (g the sum of the channels' rows
// (A s x b_k) / lambda, sigma_u^2 the angular variance of a LOS from the
// other two baselines). A step on k is in the sum whole: no attitude takes
// it up, as it can a common step left in every LOS. Returns the statistic
// over its threshold (chi-square, one degree of freedom); -1 when fewer
// than kMinCrossCheck channels give a LOS without k or their attitude is
// degenerate.
double step_statistic(const los::LosGeometry& g, const FdirThresholds& th, const ChannelSet& set,
                      ChannelMask part, std::size_t k);

}  // namespace gpsatt::app::fdir_model
