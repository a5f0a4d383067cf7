// Channel FDIR (fdir.hpp; docs/faults.md "FDIR").
#include "fsw/app/fdir.hpp"

#include "fsw/app/fdir_model.hpp"

#include "fsw/core/constants.hpp"

namespace gpsatt::app {

namespace {

using fdir_model::bit;
using fdir_model::bits;
using fdir_model::BodyLos;
using fdir_model::ChannelMask;
using fdir_model::Fit;
using fdir_model::kMinCrossCheck;
using fdir_model::predict;
using fdir_model::Prediction;
using fdir_model::solve_from;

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
    const auto fresh = static_cast<los::BaselineMask>(ch.slipped & ~(suspect | s.h->common));
    if (fresh != 0U) {
      suspect = static_cast<los::BaselineMask>(suspect | fresh);
      s.counters->slips_counted += static_cast<std::uint32_t>(bits(fresh));
      s.tm->event<hal::EventId::CycleSlipDetected>(s.t, ch.prn, fresh, 0U);
    }
    if (!ch.usable()) {
      continue;
    }
    const auto out = static_cast<los::BaselineMask>(suspect | s.h->common);
    if ((ch.baselines & out) == 0U) {
      continue;
    }
    ++s.counters->channels_held_out;
    if (!drop_baselines(s.g, out, &ch)) {
      exclude(&ch);
    }
  }
}

// The rigid-array test of every three-baseline LOS: how many failed.
std::size_t array_test(const Screen& s) {
  std::size_t failed = 0;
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
      ++failed;
      s.tm->event<hal::EventId::ChannelInconsistent>(s.t, ch.prn, 1U, ratio);
    }
  }
  return failed;
}

// How many of the channels of `in` pass the leave-one-out test with the
// LOS `body` (three-baseline ones, those of `three`, on `keep` only), and
// the sum of their statistics over the thresholds (*sum).
std::size_t passing(const Screen& s, ChannelMask in, ChannelMask three, los::BaselineMask keep,
                    const BodyLos& body, double* sum) {
  const ChannelSet& set = *s.channels;
  std::size_t n = 0;
  *sum = 0.0;
  for (std::size_t c = 0; c < set.n; ++c) {
    Fit fit;
    if ((in & bit(c)) == 0U || !solve_from(set, in, c, &fit, &body)) {
      continue;
    }
    // The prediction needs only the channel's reference LOS and single
    // differences, not its LOS.
    Prediction p;
    predict(s.g, s.th, set.channel[c], fit, &p);
    const los::BaselineMask mask = (three & bit(c)) != 0U ? keep : set.channel[c].baselines;
    const double ratio = p.statistic(mask) / s.th.chi2[bits(mask)];
    n += ratio <= 1.0 ? 1U : 0U;
    *sum += ratio;
  }
  return n;
}

// A fault common to every channel's baseline k (a line-bias step): with
// two or more channels failing the rigid-array test, the baseline whose
// removal leaves the most channels consistent, if that is three or more and
// more than are left now, is held out on every channel.
void common_baseline(const Screen& s, ChannelMask three) {
  ChannelSet& set = *s.channels;
  ChannelMask usable = 0;
  for (std::size_t c = 0; c < set.n; ++c) {
    usable = static_cast<ChannelMask>(usable | (set.channel[c].usable() ? bit(c) : 0U));
  }
  std::size_t best_k = cap::kBaselines;
  std::size_t best = 0;
  double best_sum = 0.0;
  for (std::size_t k = 0; k < cap::kBaselines; ++k) {
    const auto keep = static_cast<los::BaselineMask>(los::kAllBaselines & ~(1U << k));
    BodyLos body{};
    ChannelMask in = 0;
    for (std::size_t c = 0; c < set.n; ++c) {
      const ChannelData& ch = set.channel[c];
      los::LosEstimate est;
      if ((three & bit(c)) != 0U &&
          los::estimate_los_from(s.g, ch.sd_cycles, keep, &est) == Status::Ok) {
        body[c] = est.u;
        in = static_cast<ChannelMask>(in | bit(c));
      } else if ((three & bit(c)) == 0U && (usable & bit(c)) != 0U) {
        body[c] = ch.raw;  // a two-baseline channel as it is
        in = static_cast<ChannelMask>(in | bit(c));
      }
    }
    double sum = 0.0;
    const std::size_t n = bits(in) >= kMinCrossCheck ? passing(s, in, three, keep, body, &sum) : 0U;
    // The most channels consistent; of as many, the smallest statistics (a
    // wrong baseline's step left in looks much like a rotation near the
    // zenith, but not all over the sky).
    if (n > best || (n == best && n > 0U && sum < best_sum)) {
      best = n;
      best_sum = sum;
      best_k = k;
    }
  }
  if (best_k == cap::kBaselines || best < kMinCrossCheck || best <= bits(usable)) {
    return;
  }
  const auto b = static_cast<los::BaselineMask>(1U << best_k);
  s.h->common = static_cast<los::BaselineMask>(s.h->common | b);
  ++s.counters->common_faults;
  s.tm->event<hal::EventId::BaselineFaultCommon>(s.t, b, best);
  for (std::size_t c = 0; c < set.n; ++c) {
    ChannelData& ch = set.channel[c];
    if ((three & bit(c)) != 0U && drop_baselines(s.g, b, &ch)) {
      ch.state = ChannelState::Usable;
    }
  }
}

// A step on one baseline of every channel, under each one's own test (a
// line-bias step): fdir_model::step_statistic of each baseline not held
// out, over the channels of `in` with all three baselines and no slip. Over
// its threshold the epoch is suspect (true; the event names the most likely
// baseline); none is held out: which one stepped is barely observable
// (docs/faults.md "FDIR" 3c).
bool common_step(const Screen& s, ChannelMask in) {
  const ChannelSet& set = *s.channels;
  ChannelMask part = 0;
  for (std::size_t c = 0; c < set.n; ++c) {
    const ChannelData& ch = set.channel[c];
    if ((in & bit(c)) != 0U && ch.prn != 0U && ch.prn <= cap::kMaxPrn &&
        (ch.tracked & ~s.h->suspect[ch.prn] & los::kAllBaselines) == los::kAllBaselines) {
      part = static_cast<ChannelMask>(part | bit(c));
    }
  }
  std::size_t worst = cap::kBaselines;
  double worst_ratio = 1.0;
  for (std::size_t k = 0; k < cap::kBaselines; ++k) {
    const double ratio = (s.h->common & (1U << k)) != 0U
                             ? -1.0  // held out already: in no LOS
                             : fdir_model::step_statistic(s.g, s.th, set, part, k);
    if (ratio > worst_ratio) {
      worst_ratio = ratio;
      worst = k;
    }
  }
  if (worst == cap::kBaselines) {
    return false;
  }
  ++s.counters->array_steps;
  s.tm->event<hal::EventId::ArrayStepDetected>(s.t, static_cast<los::BaselineMask>(1U << worst),
                                               worst_ratio);
  return true;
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
  // The common baselines' residuals: tested and failed, per baseline.
  std::array<std::size_t, cap::kBaselines> common_tested{};
  std::array<std::size_t, cap::kBaselines> common_failed{};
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
      const bool pass = r[k] * r[k] / p.variance(k) <= s.th.chi2[1];
      if ((suspect & tracked & b) != 0U && pass) {
        restored = static_cast<los::BaselineMask>(restored | b);
      }
      if ((s.h->common & tracked & b) != 0U) {
        ++common_tested[k];
        common_failed[k] += pass ? 0U : 1U;
      }
    }
    // A slip: a jump of the residual since an epoch where the channel was consistent.
    los::BaselineMask slipped = 0;
    const bool continued =
        s.h->seen[ch.prn] != 0U && s.h->seen[ch.prn] + 1U == now && s.h->consistent[ch.prn] != 0U;
    for (std::size_t k = 0; k < cap::kBaselines && continued; ++k) {
      const auto b = static_cast<los::BaselineMask>(1U << k);
      const double d = r[k] - s.h->residual[ch.prn][k];
      const bool both = (tracked & s.h->measured[ch.prn] & ~(suspect | s.h->common) & b) != 0U;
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
  // A common baseline back when every channel that measured it agrees.
  for (std::size_t k = 0; k < cap::kBaselines; ++k) {
    const auto b = static_cast<los::BaselineMask>(1U << k);
    if ((s.h->common & b) != 0U && common_tested[k] >= kMinCrossCheck && common_failed[k] == 0U) {
      s.h->common = static_cast<los::BaselineMask>(s.h->common & ~b);
      ++s.counters->baselines_restored;
      s.tm->event<hal::EventId::BaselinesRestored>(s.t, 0U, b);
    }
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
  ChannelMask three = 0;  // three-baseline LOS before the rigid-array test
  for (std::size_t c = 0; c < channels->n; ++c) {
    const ChannelData& ch = channels->channel[c];
    if (ch.usable() && ch.baselines == los::kAllBaselines) {
      three = static_cast<ChannelMask>(three | bit(c));
    }
  }
  if (array_test(s) >= 2U) {
    common_baseline(s, three);
  }
  ChannelMask in = 0;
  for (std::size_t c = 0; c < channels->n; ++c) {
    if (channels->channel[c].usable()) {
      in = static_cast<ChannelMask>(in | bit(c));
    }
  }
  in = isolate(s, in);
  const bool stepped = common_step(s, in);
  in = track_slips(s, in);
  const std::size_t before = channels->n_usable;  // as the los stage left them
  channels->n_usable = bits(in);
  out->consistent = channels->n_usable;
  out->suspect = out->consistent < before && out->consistent < kMinCrossCheck;
  if (out->suspect) {
    ++counters->epochs_suspect;
  }
  out->suspect = out->suspect || stepped;
}

}  // namespace gpsatt::app
