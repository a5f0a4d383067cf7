// Channel FDIR (fdir.hpp; docs/faults.md "FDIR").
#include "fsw/app/fdir.hpp"

#include "fsw/attitude/attitude.hpp"
#include "fsw/core/constants.hpp"

#include <cmath>

namespace gpsatt::app {

namespace {

using ChannelMask = std::uint16_t;  // bit c: channel c of the epoch
static_assert(cap::kMaxChannels <= 16, "a channel mask holds every channel");

// Fewer LOS than this cannot cross-check one of them (the others must still
// give an attitude).
constexpr std::size_t kMinCrossCheck = 3;
std::size_t bits(std::uint32_t m) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < 16; ++k) {
    n += (m >> k) & 1U;
  }
  return n;
}

ChannelMask bit(std::size_t c) {
  return static_cast<ChannelMask>(1U << c);
}

// An attitude from some of the channels, and its covariance for LOS of
// unit noise (F^-1, body frame: attitude::AttitudeSolution::covariance).
struct Fit {
  Mat3 a = Mat3::Identity();
  Mat3 f_inv = Mat3::Zero();
};

// Wahba on the channels of `in` but `skip` (cap::kMaxChannels: none).
bool solve_from(const ChannelSet& channels, ChannelMask in, std::size_t skip, Fit* fit) {
  std::array<attitude::LosPair, cap::kMaxChannels> pairs{};
  std::size_t n = 0;
  for (std::size_t c = 0; c < channels.n; ++c) {
    if (c == skip || (in & bit(c)) == 0U) {
      continue;
    }
    pairs[n].body = channels.channel[c].raw;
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
  double statistic(los::BaselineMask mask) const {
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
  double variance(std::size_t k) const {
    const auto kk = static_cast<Eigen::Index>(k);
    return c(kk, kk);
  }
};

void predict(const los::LosGeometry& g, const FdirThresholds& th, const ChannelData& ch,
             const Fit& fit, Prediction* out) {
  const Vec3 u = fit.a * ch.ref;
  const double lambda = constants::kL1Wavelength;
  Mat3 gm = Mat3::Zero();
  for (std::size_t k = 0; k < cap::kBaselines; ++k) {
    const auto row = static_cast<Eigen::Index>(k);
    const Vec3 b(g.design(row, 0), g.design(row, 1), 0.0);
    out->r[k] = ch.sd_cycles[k] - g.line_bias_cycles[k] - b.dot(u) / lambda;
    gm.row(row) = u.cross(b).transpose() / lambda;
  }
  const double s2 = th.sigma_cycles * th.sigma_cycles;
  // The LOS's (x, y) covariance is lambda^2 sigma^2 (H^T H)^-1 = lambda^2
  // sigma^2 pinv pinv^T; its mean per axis is the angular variance.
  const double su2 =
      lambda * lambda * s2 * 0.5 * (g.pseudo_inverse * g.pseudo_inverse.transpose()).trace();
  out->c = s2 * Mat3::Identity() + su2 * gm * fit.f_inv * gm.transpose();
}

struct Screen {
  const los::LosGeometry& g;
  const FdirThresholds& th;
  const hal::GpsTime& t;
  ChannelSet* channels;
  FdirHistory* h;
  FdirCounters* counters;
  telemetry::Telemetry* tm;
};

void exclude(ChannelData* ch) {
  ch->state = ChannelState::Excluded;
  ch->cal_valid = false;
}

// The LOS of a channel without the baselines `drop`: false (the channel
// unchanged) when fewer than two non-collinear ones are left.
bool drop_baselines(const los::LosGeometry& g, los::BaselineMask drop, ChannelData* ch) {
  const auto used = static_cast<los::BaselineMask>(ch->baselines & ~drop);
  los::LosEstimate est;
  if (los::estimate_los_from(g, ch->sd_cycles, used, &est) != Status::Ok) {
    return false;
  }
  ch->baselines = used;
  ch->raw = est.u;
  ch->residual_m = est.residual_m;
  return true;
}

// The receiver's slip reports, and the held-out baselines off the LOS.
void hold_out(const Screen& s) {
  ChannelSet& set = *s.channels;
  for (std::size_t c = 0; c < set.n; ++c) {
    ChannelData& ch = set.channel[c];
    if (ch.prn == 0U || ch.prn > cap::kMaxPrn) {
      continue;
    }
    los::BaselineMask& suspect = s.h->suspect[ch.prn];
    const auto fresh = static_cast<los::BaselineMask>(ch.slipped & ~suspect);
    if (fresh != 0U) {
      suspect = static_cast<los::BaselineMask>(suspect | fresh);
      s.counters->slips_counted += static_cast<std::uint32_t>(bits(fresh));
      s.tm->event<hal::EventId::CycleSlipDetected>(s.t, ch.prn, fresh, 0U);
    }
    if (!ch.usable()) {
      continue;
    }
    const auto used = static_cast<los::BaselineMask>(ch.baselines & ~suspect);
    if (used == ch.baselines) {
      continue;
    }
    ++s.counters->channels_held_out;
    if (!drop_baselines(s.g, suspect, &ch)) {
      exclude(&ch);
    }
  }
}

// The rigid-array test of every three-baseline LOS.
void array_test(const Screen& s) {
  const double lambda_sigma = constants::kL1Wavelength * s.th.sigma_cycles;
  for (std::size_t c = 0; c < s.channels->n; ++c) {
    ChannelData& ch = s.channels->channel[c];
    if (!ch.usable() || ch.baselines != los::kAllBaselines) {
      continue;
    }
    const double z = ch.residual_m / lambda_sigma;
    const double ratio = z * z / s.th.chi2[1];
    if (ratio > 1.0) {
      exclude(&ch);
      ++s.counters->array_failures;
      s.tm->event<hal::EventId::ChannelInconsistent>(s.t, ch.prn, 1U, ratio);
    }
  }
}

// The leave-one-out isolation: the consistent set left.
ChannelMask isolate(const Screen& s, ChannelMask in) {
  const ChannelSet& set = *s.channels;
  for (std::size_t pass = 0; pass < cap::kMaxChannels; ++pass) {
    const std::size_t n = bits(in);
    if (n < kMinCrossCheck) {
      return in;
    }
    std::size_t worst = cap::kMaxChannels;
    double worst_ratio = 1.0;
    for (std::size_t c = 0; c < set.n; ++c) {
      if ((in & bit(c)) == 0U) {
        continue;
      }
      Fit fit;
      if (!solve_from(set, in, c, &fit)) {
        continue;  // the others collinear: no test of this one
      }
      const ChannelData& ch = set.channel[c];
      Prediction p;
      predict(s.g, s.th, ch, fit, &p);
      const double ratio = p.statistic(ch.baselines) / s.th.chi2[bits(ch.baselines)];
      if (ratio > worst_ratio) {
        worst_ratio = ratio;
        worst = c;
      }
    }
    if (worst == cap::kMaxChannels) {
      return in;
    }
    ChannelData& bad = s.channels->channel[worst];
    exclude(&bad);
    ++s.counters->leave_one_out_failures;
    s.tm->event<hal::EventId::ChannelInconsistent>(s.t, bad.prn, 2U, worst_ratio);
    in = static_cast<ChannelMask>(in & ~bit(worst));
  }
  return in;
}

// A channel with a reference LOS and single differences to test.
bool has_measurement(const ChannelData& ch) {
  return ch.usable() || ch.state == ChannelState::Excluded ||
         (ch.state == ChannelState::LosRejected && ch.reject == los::LosReject::OutsideUnitDisk);
}

// Held-out baselines consistent again, slips by the epoch-to-epoch change,
// the history for the next epoch. Returns the consistent set (a channel
// that slipped now leaves it).
ChannelMask track_slips(const Screen& s, ChannelMask in) {
  ChannelSet& set = *s.channels;
  const ChannelMask consistent = in;  // the attitudes are of this set
  const std::size_t n = bits(consistent);
  Fit all;
  const bool have_all = solve_from(set, consistent, cap::kMaxChannels, &all);
  const std::uint32_t now = s.h->epochs;
  for (std::size_t c = 0; c < set.n; ++c) {
    ChannelData& ch = set.channel[c];
    if (!has_measurement(ch) || ch.prn == 0U || ch.prn > cap::kMaxPrn) {
      continue;
    }
    const bool member = (consistent & bit(c)) != 0U;
    // A member against the others (when they are enough), anyone else
    // against the consistent set.
    const bool alone = member && n >= kMinCrossCheck;
    Fit fit = all;
    if (alone ? !solve_from(set, consistent, c, &fit) : !have_all) {
      continue;
    }
    Prediction p;
    predict(s.g, s.th, ch, fit, &p);
    const los::PerBaseline& r = p.r;
    los::BaselineMask& suspect = s.h->suspect[ch.prn];
    const los::BaselineMask tracked = ch.tracked;
    // Recovery: a held-out baseline consistent with the attitude again.
    los::BaselineMask restored = 0;
    for (std::size_t k = 0; k < cap::kBaselines; ++k) {
      const auto b = static_cast<los::BaselineMask>(1U << k);
      if ((suspect & tracked & b) != 0U && r[k] * r[k] / p.variance(k) <= s.th.chi2[1]) {
        restored = static_cast<los::BaselineMask>(restored | b);
      }
    }
    // A slip: a jump of the residual since an epoch where the channel was consistent.
    los::BaselineMask slipped = 0;
    const bool continued =
        s.h->seen[ch.prn] != 0U && s.h->seen[ch.prn] + 1U == now && s.h->consistent[ch.prn] != 0U;
    for (std::size_t k = 0; k < cap::kBaselines && continued; ++k) {
      const auto b = static_cast<los::BaselineMask>(1U << k);
      const double d = r[k] - s.h->residual[ch.prn][k];
      const bool both = (tracked & s.h->measured[ch.prn] & ~suspect & b) != 0U;
      // Two epochs' residuals, taken as independent: their variances add.
      const double v = p.variance(k) + s.h->variance[ch.prn][k];
      if (both && d * d / v > s.th.chi2[1]) {
        slipped = static_cast<los::BaselineMask>(slipped | b);
      }
    }
    if (restored != 0U) {
      suspect = static_cast<los::BaselineMask>(suspect & ~restored);
      s.counters->baselines_restored += static_cast<std::uint32_t>(bits(restored));
      s.tm->event<hal::EventId::BaselinesRestored>(s.t, ch.prn, restored);
    }
    if (slipped != 0U) {
      suspect = static_cast<los::BaselineMask>(suspect | slipped);
      s.counters->slips_detected += static_cast<std::uint32_t>(bits(slipped));
      s.tm->event<hal::EventId::CycleSlipDetected>(s.t, ch.prn, slipped, 1U);
      if (member && (ch.baselines & slipped) != 0U && !drop_baselines(s.g, slipped, &ch)) {
        exclude(&ch);
        in = static_cast<ChannelMask>(in & ~bit(c));
      }
    }
    s.h->residual[ch.prn] = r;
    for (std::size_t k = 0; k < cap::kBaselines; ++k) {
      s.h->variance[ch.prn][k] = p.variance(k);
    }
    s.h->measured[ch.prn] = tracked;
    s.h->seen[ch.prn] = now;
    s.h->consistent[ch.prn] = (in & bit(c)) != 0U ? 1U : 0U;
  }
  return in;
}

}  // namespace

void screen_channels(const FdirContext& fdir, const hal::GpsTime& t, ChannelSet* channels,
                     FdirOutcome* out) {
  const FdirThresholds& th = fdir.thresholds;
  FdirHistory* history = fdir.history;
  FdirCounters* counters = fdir.counters;
  *out = FdirOutcome{};
  if (!th.enabled) {
    out->consistent = channels->n_usable;
    return;  // no test: as before FDIR
  }
  ++history->epochs;
  const Screen s{fdir.geometry, th, t, channels, history, counters, fdir.tm};
  hold_out(s);
  array_test(s);
  ChannelMask in = 0;
  for (std::size_t c = 0; c < channels->n; ++c) {
    if (channels->channel[c].usable()) {
      in = static_cast<ChannelMask>(in | bit(c));
    }
  }
  in = isolate(s, in);
  in = track_slips(s, in);
  const std::size_t before = channels->n_usable;  // as the los stage left them
  channels->n_usable = bits(in);
  out->consistent = channels->n_usable;
  out->suspect = out->consistent < before && out->consistent < kMinCrossCheck;
  if (out->suspect) {
    ++counters->epochs_suspect;
  }
}

}  // namespace gpsatt::app
