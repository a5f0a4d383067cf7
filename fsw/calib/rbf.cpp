#include "fsw/calib/rbf.hpp"

namespace gpsatt::calib {

namespace {

// The lattice half-width n = ceil((R + h) / h) of spacing h; 0 when h is
// not finite and positive or n exceeds the capacity.
std::size_t half_width(double spacing) {
  if (!std::isfinite(spacing) || !(spacing > 0.0)) {
    return 0;
  }
  const double n = std::ceil((Rbf::kMaskRadius + spacing) / spacing);
  if (!(n >= 1.0) || n > static_cast<double>(Rbf::kMaxHalf)) {
    return 0;
  }
  return static_cast<std::size_t>(n);
}

bool inside(std::size_t a, std::size_t b, std::size_t half, double spacing) {
  const double x = (static_cast<double>(a) - static_cast<double>(half)) * spacing;
  const double y = (static_cast<double>(b) - static_cast<double>(half)) * spacing;
  return std::hypot(x, y) <= Rbf::kMaskRadius + spacing;
}

}  // namespace

std::size_t Rbf::centre_count(double spacing) {
  const std::size_t half = half_width(spacing);
  if (half == 0) {
    return 0;
  }
  std::size_t count = 0;
  for (std::size_t a = 0; a < 2 * half + 1 && a < kLine; ++a) {
    for (std::size_t b = 0; b < 2 * half + 1 && b < kLine; ++b) {
      count += inside(a, b, half, spacing) ? 1U : 0U;
    }
  }
  return count <= kMaxCentres ? count : 0;
}

Status Rbf::configure(double spacing) {
  if (centre_count(spacing) == 0) {
    return Status::InvalidArgument;
  }
  const std::size_t half = half_width(spacing);
  spacing_ = spacing;
  half_ = half;
  count_ = 0;
  for (std::size_t a = 0; a < 2 * half + 1 && a < kLine; ++a) {
    for (std::size_t b = 0; b < 2 * half + 1 && b < kLine; ++b) {
      if (inside(a, b, half, spacing) && count_ < kMaxCentres) {
        ix_[count_] = static_cast<std::uint8_t>(a);
        iy_[count_] = static_cast<std::uint8_t>(b);
        ++count_;
      }
    }
  }
  set_identity();
  return Status::Ok;
}

Vec2 Rbf::centre(std::size_t k) const {
  if (k >= count_) {
    return Vec2::Zero();
  }
  return Vec2((static_cast<double>(ix_[k]) - static_cast<double>(half_)) * spacing_,
              (static_cast<double>(iy_[k]) - static_cast<double>(half_)) * spacing_);
}

void Rbf::set_identity() {
  for (double& c : c_) {
    c = 0.0;
  }
}

bool Rbf::finite() const {
  for (std::size_t j = 0; j < 2 * count_ && j < 2 * kMaxCentres; ++j) {
    if (!std::isfinite(c_[j])) {
      return false;
    }
  }
  return true;
}

void Rbf::factors(const Vec2& p, Factors* f) const {
  const double s = 0.5 / (spacing_ * spacing_);
  for (std::size_t i = 0; i < 2 * half_ + 1 && i < kLine; ++i) {
    const double z = (static_cast<double>(i) - static_cast<double>(half_)) * spacing_;
    const double dx = p.x() - z;
    const double dy = p.y() - z;
    f->ex[i] = std::exp(-s * dx * dx);
    f->ey[i] = std::exp(-s * dy * dy);
  }
}

Vec2 Rbf::evaluate(const Vec2& p) const {
  Factors f;
  factors(p, &f);
  double x = p.x();
  double y = p.y();
  for (std::size_t k = 0; k < count_ && k < kMaxCentres; ++k) {
    const double phi = kernel(f, k);
    x += phi * c_[2 * k];
    y += phi * c_[2 * k + 1];
  }
  return Vec2(x, y);
}

}  // namespace gpsatt::calib
