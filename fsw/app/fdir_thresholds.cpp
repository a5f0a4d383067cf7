// The FDIR's thresholds (fdir.hpp): chi-square quantiles of 1 to 3
// degrees of freedom, and the history's reset.
#include "fsw/app/fdir.hpp"

#include <cmath>

namespace gpsatt::app {

namespace {

// Bisection steps of the quantile: [0, kMaxQuantile] to below 1e-12.
constexpr int kBisectionSteps = 80;
constexpr double kMaxQuantile = 400.0;  // chi-square, 3 dof, beyond p = 1e-80
constexpr double kPi = 3.14159265358979323846;

}  // namespace

double chi2_survival(std::size_t dof, double x) {
  if (!(x > 0.0)) {
    return 1.0;
  }
  const double tail = std::erfc(std::sqrt(0.5 * x));
  switch (dof) {
    case 1:
      return tail;
    case 2:
      return std::exp(-0.5 * x);
    case 3:
      return tail + std::sqrt(2.0 * x / kPi) * std::exp(-0.5 * x);
    default:
      return 0.0;
  }
}

double chi2_upper_quantile(std::size_t dof, double p) {
  double lo = 0.0;
  double hi = kMaxQuantile;
  for (int i = 0; i < kBisectionSteps; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (chi2_survival(dof, mid) > p) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

Status make_fdir_thresholds(double false_alarm, double sigma_cycles, FdirThresholds* out) {
  if (out == nullptr || !std::isfinite(false_alarm) || !std::isfinite(sigma_cycles) ||
      !(sigma_cycles > 0.0) || false_alarm < 0.0 || false_alarm > 0.5) {
    return Status::InvalidArgument;
  }
  FdirThresholds th;
  th.enabled = false_alarm > 0.0;
  th.sigma_cycles = sigma_cycles;
  for (std::size_t d = 1; d <= cap::kBaselines && th.enabled; ++d) {
    th.chi2[d] = chi2_upper_quantile(d, false_alarm);
  }
  *out = th;
  return Status::Ok;
}

void FdirHistory::reset() {
  epochs = 0;
  seen.fill(0U);
  consistent.fill(0U);
  for (std::size_t p = 0; p <= cap::kMaxPrn; ++p) {
    residual[p].fill(0.0);
    variance[p].fill(0.0);
  }
  suspect.fill(0U);
  common = 0;
  measured.fill(0U);
}

}  // namespace gpsatt::app
