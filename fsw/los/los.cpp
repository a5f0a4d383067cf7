#include "fsw/los/los.hpp"

#include "fsw/core/finite.hpp"

#include <cmath>

namespace gpsatt::los {

namespace {

// Relative size of det(N) below which the x-y baselines do not span the plane.
constexpr double kMinRelativeDeterminant = 1e-9;
// Larger single differences are no measurement (1e6 cycles = 190 km).
constexpr double kMaxAbsSdCycles = 1e6;
// Nearest approach to uz = -1 the projection accepts.
constexpr double kMinOnePlusUz = 1e-9;

bool sd_usable(double sd) {
  return std::isfinite(sd) && std::fabs(sd) <= kMaxAbsSdCycles;
}

// (ux, uy) -> the unit LOS on the +z side, or the reason there is none.
Status finish_los(const LosGeometry& geometry, const Vec2& xy, LosEstimate* out) {
  out->xy = xy;
  const double r2 = xy.squaredNorm();
  if (r2 > 1.0) {
    out->reason = LosReject::OutsideUnitDisk;
    return Status::Rejected;
  }
  const double uz = std::sqrt(1.0 - r2);
  if (uz < geometry.sin_mask) {
    out->reason = LosReject::BelowMask;
    return Status::Rejected;
  }
  out->u = Vec3(xy.x(), xy.y(), uz);
  return Status::Ok;
}

}  // namespace

Status make_geometry(const ArrayParams& params, LosGeometry* out) {
  if (out == nullptr) {
    return Status::InvalidArgument;
  }
  Mat<3, 2> h;
  for (std::size_t i = 0; i < cap::kBaselines; ++i) {
    if (!finite3(params.baselines_m[i]) || !std::isfinite(params.line_bias_cycles[i])) {
      return Status::NotFinite;
    }
    const Eigen::Index row = static_cast<Eigen::Index>(i);
    h(row, 0) = params.baselines_m[i].x();
    h(row, 1) = params.baselines_m[i].y();
  }
  const Mat2 n = h.transpose() * h;
  const double det = n(0, 0) * n(1, 1) - n(0, 1) * n(1, 0);
  const double scale = n.trace();
  if (!(scale > 0.0) || det <= kMinRelativeDeterminant * scale * scale) {
    return Status::Singular;
  }
  Mat2 n_inv;
  n_inv << n(1, 1), -n(0, 1), -n(1, 0), n(0, 0);
  n_inv /= det;
  for (std::size_t e = 0; e < cap::kBaselines; ++e) {  // e: the baseline left out
    const auto i = static_cast<Eigen::Index>(e == 0 ? 1 : 0);
    const auto j = static_cast<Eigen::Index>(e == 2 ? 1 : 2);
    Mat2 m;
    m << h(i, 0), h(i, 1), h(j, 0), h(j, 1);
    const double d = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
    const double s = m.squaredNorm();
    out->pair_valid[e] = std::fabs(d) > kMinRelativeDeterminant * s;
    Mat2 inv;
    inv << m(1, 1), -m(0, 1), -m(1, 0), m(0, 0);
    out->pair_inverse[e] = out->pair_valid[e] ? Mat2(inv / d) : Mat2(Mat2::Zero());
  }
  out->design = h;
  out->pseudo_inverse = n_inv * h.transpose();
  out->line_bias_cycles = params.line_bias_cycles;
  out->sin_mask = std::sin(constants::kMaskAngle);
  out->valid = true;
  return Status::Ok;
}

Status estimate_los(const LosGeometry& geometry, const PerBaseline& sd_cycles, LosEstimate* out) {
  if (out == nullptr) {
    return Status::InvalidArgument;
  }
  out->reason = LosReject::None;
  if (!geometry.valid) {
    out->reason = LosReject::NotConfigured;
    return Status::NotReady;
  }
  Vec3 dr;
  for (std::size_t i = 0; i < cap::kBaselines; ++i) {
    if (!sd_usable(sd_cycles[i])) {
      out->reason = LosReject::NotFinite;
      return Status::Rejected;
    }
    dr(static_cast<Eigen::Index>(i)) =
        constants::kL1Wavelength * (sd_cycles[i] - geometry.line_bias_cycles[i]);
  }
  const Vec2 xy = geometry.pseudo_inverse * dr;
  out->residual_m = (dr - geometry.design * xy).norm();
  return finish_los(geometry, xy, out);
}

Status estimate_los_from(const LosGeometry& geometry, const PerBaseline& sd_cycles,
                         BaselineMask usable, LosEstimate* out) {
  if (out == nullptr) {
    return Status::InvalidArgument;
  }
  if ((usable & kAllBaselines) == kAllBaselines) {
    return estimate_los(geometry, sd_cycles, out);
  }
  out->reason = LosReject::None;
  out->residual_m = 0.0;  // two equations, two unknowns: no redundancy
  if (!geometry.valid) {
    out->reason = LosReject::NotConfigured;
    return Status::NotReady;
  }
  std::size_t left_out = cap::kBaselines;
  std::size_t n = 0;
  for (std::size_t k = 0; k < cap::kBaselines; ++k) {
    if ((usable & (1U << k)) != 0U) {
      ++n;
    } else {
      left_out = k;
    }
  }
  if (n != 2 || !geometry.pair_valid[left_out]) {
    out->reason = LosReject::TooFewBaselines;
    return Status::Rejected;
  }
  Vec2 dr;
  Eigen::Index row = 0;
  for (std::size_t k = 0; k < cap::kBaselines; ++k) {
    if (k == left_out) {
      continue;
    }
    if (!sd_usable(sd_cycles[k])) {
      out->reason = LosReject::NotFinite;
      return Status::Rejected;
    }
    dr(row) = constants::kL1Wavelength * (sd_cycles[k] - geometry.line_bias_cycles[k]);
    ++row;
  }
  return finish_los(geometry, geometry.pair_inverse[left_out] * dr, out);
}

void count(const LosEstimate& estimate, LosCounters* counters) {
  if (counters == nullptr) {
    return;
  }
  // One counter a reason, in LosReject order.
  std::uint32_t* const by_reason[] = {&counters->accepted,   &counters->not_configured,
                                      &counters->not_finite, &counters->outside_unit_disk,
                                      &counters->below_mask, &counters->too_few_baselines};
  static_assert(sizeof(by_reason) / sizeof(by_reason[0]) ==
                    static_cast<std::size_t>(LosReject::TooFewBaselines) + 1,
                "a counter for every LosReject");
  const auto i = static_cast<std::size_t>(estimate.reason);
  if (i < sizeof(by_reason) / sizeof(by_reason[0])) {
    ++*by_reason[i];
  }
}

Status to_stereographic(const Vec3& u, Vec2* xy) {
  if (xy == nullptr || !finite3(u)) {
    return Status::InvalidArgument;
  }
  const double d = 1.0 + u.z();
  if (d < kMinOnePlusUz) {
    return Status::InvalidArgument;
  }
  *xy = Vec2(2.0 * u.x() / d, 2.0 * u.y() / d);
  return Status::Ok;
}

Vec3 from_stereographic(const Vec2& xy) {
  const double r2 = xy.squaredNorm();
  if (!std::isfinite(r2)) {
    return Vec3(0.0, 0.0, -1.0);  // the limit at infinity: the antipode of the boresight
  }
  const double d = 4.0 + r2;
  return Vec3(4.0 * xy.x() / d, 4.0 * xy.y() / d, (4.0 - r2) / d);
}

double mask_radius() {
  return 2.0 * std::cos(constants::kMaskAngle) / (1.0 + std::sin(constants::kMaskAngle));
}

}  // namespace gpsatt::los
