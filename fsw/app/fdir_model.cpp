// The FDIR's measurement model (fdir_model.hpp).
#include "fsw/app/fdir_model.hpp"

#include "fsw/attitude/attitude.hpp"
#include "fsw/core/constants.hpp"

namespace gpsatt::app::fdir_model {

bool solve_from(const ChannelSet& channels, ChannelMask in, std::size_t skip, Fit* fit,
                const BodyLos* body) {
  std::array<attitude::LosPair, cap::kMaxChannels> pairs{};
  std::size_t n = 0;
  for (std::size_t c = 0; c < channels.n; ++c) {
    if (c == skip || (in & bit(c)) == 0U) {
      continue;
    }
    pairs[n].body = body != nullptr ? (*body)[c] : channels.channel[c].raw;
    pairs[n].ref = channels.channel[c].ref;
    pairs[n].weight = 1.0;
    ++n;
  }
  attitude::AttitudeSolution sol;
  if (n < 2 || attitude::solve_wahba(pairs.data(), n, 1.0, &sol) != Status::Ok) {
    return false;
  }
  fit->a = sol.a;
  fit->f_inv = sol.covariance;
  return true;
}

namespace {

// Channel ch's residual on baseline k against the LOS u (cycles), and in
// *row that residual's sensitivity to a rotation of u, (u x b_k) / lambda.
double residual_on(const los::LosGeometry& g, const ChannelData& ch, const Vec3& u, std::size_t k,
                   Vec3* row) {
  const auto kk = static_cast<Eigen::Index>(k);
  const Vec3 b(g.design(kk, 0), g.design(kk, 1), 0.0);
  const double lambda = constants::kL1Wavelength;
  *row = u.cross(b) / lambda;
  return ch.sd_cycles[k] - g.line_bias_cycles[k] - b.dot(u) / lambda;
}

// The angular variance per axis of a LOS solved through `inverse` (the
// (x, y) solution's matrix from metres) from single differences of noise
// sigma: its (x, y) covariance is lambda^2 sigma^2 inverse inverse^T.
template <class M>
double los_angular_variance(const M& inverse, double sigma_cycles) {
  const double ls = constants::kL1Wavelength * sigma_cycles;
  return ls * ls * 0.5 * (inverse * inverse.transpose()).trace();
}

}  // namespace

double Prediction::statistic(los::BaselineMask mask) const {
  Mat3 cm = Mat3::Identity();
  Vec3 rm = Vec3::Zero();
  for (std::size_t i = 0; i < cap::kBaselines; ++i) {
    if ((mask & (1U << i)) == 0U) {
      continue;
    }
    const auto ii = static_cast<Eigen::Index>(i);
    rm(ii) = r[i];
    for (std::size_t j = 0; j < cap::kBaselines; ++j) {
      if ((mask & (1U << j)) != 0U) {
        cm(ii, static_cast<Eigen::Index>(j)) = c(ii, static_cast<Eigen::Index>(j));
      }
    }
  }
  return rm.dot(cm.inverse() * rm);  // C is positive definite: sigma > 0
}

void predict(const los::LosGeometry& g, const FdirThresholds& th, const ChannelData& ch,
             const Fit& fit, Prediction* out) {
  const Vec3 u = fit.a * ch.ref;
  Mat3 gm = Mat3::Zero();
  for (std::size_t k = 0; k < cap::kBaselines; ++k) {
    Vec3 row;
    out->r[k] = residual_on(g, ch, u, k, &row);
    gm.row(static_cast<Eigen::Index>(k)) = row.transpose();
  }
  const double s2 = th.sigma_cycles * th.sigma_cycles;
  const double su2 = los_angular_variance(g.pseudo_inverse, th.sigma_cycles);  // three baselines
  out->c = s2 * Mat3::Identity() + su2 * gm * fit.f_inv * gm.transpose();
}

double step_statistic(const los::LosGeometry& g, const FdirThresholds& th, const ChannelSet& set,
                      ChannelMask part, std::size_t k) {
  if (k >= cap::kBaselines) {
    return -1.0;  // no baseline k (a pair of parallel ones: estimate_los_from refuses it below)
  }
  const auto keep = static_cast<los::BaselineMask>(los::kAllBaselines & ~(1U << k));
  BodyLos body{};
  ChannelMask in = 0;
  for (std::size_t c = 0; c < set.n; ++c) {
    los::LosEstimate est;
    if ((part & bit(c)) != 0U &&
        los::estimate_los_from(g, set.channel[c].sd_cycles, keep, &est) == Status::Ok) {
      body[c] = est.u;
      in = static_cast<ChannelMask>(in | bit(c));
    }
  }
  Fit fit;
  if (bits(in) < kMinCrossCheck || !solve_from(set, in, cap::kMaxChannels, &fit, &body)) {
    return -1.0;
  }
  double sum = 0.0;
  Vec3 gsum = Vec3::Zero();
  for (std::size_t c = 0; c < set.n; ++c) {
    if ((in & bit(c)) != 0U) {
      Vec3 row;
      sum += residual_on(g, set.channel[c], fit.a * set.channel[c].ref, k, &row);
      gsum += row;
    }
  }
  const double s2 = th.sigma_cycles * th.sigma_cycles;
  const double su2 = los_angular_variance(g.pair_inverse[k], th.sigma_cycles);  // the other two
  const double var = static_cast<double>(bits(in)) * s2 + su2 * gsum.dot(fit.f_inv * gsum);
  return sum * sum / var / th.chi2[1];
}

}  // namespace gpsatt::app::fdir_model
