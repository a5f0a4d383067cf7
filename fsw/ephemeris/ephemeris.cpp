#include "fsw/ephemeris/ephemeris.hpp"

#include "fsw/core/finite.hpp"

#include <cmath>

namespace gpsatt::ephemeris {

namespace {

constexpr double kHalfWeek = 302400.0;

bool finite(double v) {
  return std::isfinite(v);
}

bool all_finite(const BroadcastElements& e) {
  const double v[] = {e.toe,    e.sqrtA, e.e,   e.i0,  e.Omega0, e.OmegaDot, e.omega, e.M0,
                      e.deltaN, e.idot,  e.cuc, e.cus, e.crc,    e.crs,      e.cic,   e.cis};
  for (double x : v) {
    if (!finite(x)) {
      return false;
    }
  }
  return true;
}

// Rotation of a vector by angle a about z (R3(-a) in the frame-rotation convention).
Vec3 rotate_z(const Vec3& r, double a) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  return Vec3(c * r.x() - s * r.y(), s * r.x() + c * r.y(), r.z());
}

}  // namespace

Status validate_elements(const BroadcastElements& eph) {
  if (!all_finite(eph)) {
    return Status::NotFinite;
  }
  if (eph.sqrtA < kMinSqrtA || eph.sqrtA > kMaxSqrtA) {
    return Status::InvalidArgument;
  }
  if (eph.e < 0.0 || eph.e >= kMaxEccentricity) {
    return Status::InvalidArgument;
  }
  if (eph.toe < 0.0 || eph.toe >= constants::kSecondsPerWeek || eph.week < 0) {
    return Status::InvalidArgument;
  }
  return Status::Ok;
}

Status satellite_position(const BroadcastElements& eph, const GpsTime& t, SatelliteState* out) {
  if (out == nullptr || !finite(t.sow)) {
    return Status::InvalidArgument;
  }
  const Status valid = validate_elements(eph);
  if (valid != Status::Ok) {
    return valid;
  }

  // Time from ephemeris reference epoch, with the ICD's week crossover.
  double tk = t.sow - eph.toe;
  if (tk > kHalfWeek) {
    tk -= constants::kSecondsPerWeek;
  } else if (tk < -kHalfWeek) {
    tk += constants::kSecondsPerWeek;
  }
  // The fold must agree with the weeks: toe lies in the transmission week or
  // the next one. Anything else is a set from another week.
  const double full = seconds_between(t, GpsTime{eph.week, eph.toe});
  const double weeks_apart = full - tk;
  if (std::fabs(weeks_apart) > 1.0 && std::fabs(weeks_apart - constants::kSecondsPerWeek) > 1.0) {
    return Status::Stale;
  }

  const double a = eph.sqrtA * eph.sqrtA;
  const double n0 = std::sqrt(constants::kEarthGM / (a * a * a));
  const double n = n0 + eph.deltaN;
  // Reduced to (-pi, pi]: the same position, and Kepler's residual is then
  // limited by the rounding of a number below pi, not of M0 + n tk.
  const double mk = std::remainder(eph.M0 + n * tk, 2.0 * constants::kPi);

  // Kepler's equation M = E - e sin E by Newton from E = M.
  double ek = mk;
  bool converged = false;
  for (int it = 0; it < kMaxKeplerIterations; ++it) {
    const double f = ek - eph.e * std::sin(ek) - mk;
    const double step = f / (1.0 - eph.e * std::cos(ek));  // e < 0.1: no zero
    ek -= step;
    if (std::fabs(step) <= 1e-15 * (1.0 + std::fabs(ek))) {
      converged = true;
      break;
    }
  }
  if (!converged) {
    return Status::NotConverged;
  }

  const double sin_e = std::sin(ek);
  const double cos_e = std::cos(ek);
  const double nu = std::atan2(std::sqrt(1.0 - eph.e * eph.e) * sin_e, cos_e - eph.e);
  const double phi = nu + eph.omega;
  const double s2 = std::sin(2.0 * phi);
  const double c2 = std::cos(2.0 * phi);
  const double du = eph.cus * s2 + eph.cuc * c2;
  const double dr = eph.crs * s2 + eph.crc * c2;
  const double di = eph.cis * s2 + eph.cic * c2;
  const double uk = phi + du;
  const double rk = a * (1.0 - eph.e * cos_e) + dr;
  const double ik = eph.i0 + di + eph.idot * tk;
  const double xp = rk * std::cos(uk);
  const double yp = rk * std::sin(uk);
  const double omk = eph.Omega0 + (eph.OmegaDot - constants::kEarthRotationRate) * tk -
                     constants::kEarthRotationRate * eph.toe;
  const double com = std::cos(omk);
  const double som = std::sin(omk);
  const double ci = std::cos(ik);

  out->r_ecef = Vec3(xp * com - yp * ci * som, xp * som + yp * ci * com, yp * std::sin(ik));
  out->tk = tk;
  out->eccentric_anomaly = ek;
  out->kepler_residual = std::fabs(mk - (ek - eph.e * std::sin(ek)));
  return Status::Ok;
}

Vec3 ecef_to_inertial(const Vec3& r_ecef, const GpsTime& t, const GpsTime& epoch) {
  const double theta = constants::kEarthRotationRate * seconds_between(t, epoch);
  return rotate_z(r_ecef, theta);
}

Vec3 inertial_to_ecef(const Vec3& r_inertial, const GpsTime& t, const GpsTime& epoch) {
  const double theta = constants::kEarthRotationRate * seconds_between(t, epoch);
  return rotate_z(r_inertial, -theta);
}

Status reference_los(const Vec3& r_gps, const Vec3& r_user, Vec3* s) {
  if (s == nullptr) {
    return Status::InvalidArgument;
  }
  if (!finite3(r_gps) || !finite3(r_user)) {
    return Status::NotFinite;
  }
  const Vec3 d = r_gps - r_user;
  const double range = d.norm();
  if (!(range >= 1.0)) {
    return Status::Singular;
  }
  *s = d / range;
  return Status::Ok;
}

Status EphemerisStore::configure(const EphemerisStoreParams& params) {
  if (!finite(params.max_age_s) || params.max_age_s <= 0.0 || params.max_age_s > kHalfWeek) {
    return Status::InvalidArgument;
  }
  params_ = params;
  return Status::Ok;
}

Status EphemerisStore::refuse(EphemerisRefusal why, std::uint32_t* counter, Status s) {
  ++*counter;
  last_refusal_ = why;
  return s;
}

namespace {

bool same_orbit(const BroadcastElements& a, const BroadcastElements& b) {
  return a.week == b.week && a.toe == b.toe && a.sqrtA == b.sqrtA && a.e == b.e && a.i0 == b.i0 &&
         a.Omega0 == b.Omega0 && a.OmegaDot == b.OmegaDot && a.omega == b.omega && a.M0 == b.M0 &&
         a.deltaN == b.deltaN && a.idot == b.idot && a.cuc == b.cuc && a.cus == b.cus &&
         a.crc == b.crc && a.crs == b.crs && a.cic == b.cic && a.cis == b.cis;
}

}  // namespace

EphemerisRefusal EphemerisStore::check_against_stored(std::size_t slot,
                                                      const BroadcastElements& eph) {
  if (!valid_[slot]) {
    return EphemerisRefusal::None;
  }
  const BroadcastElements& old = sets_[slot];
  const GpsTime at{eph.week, eph.toe};
  SatelliteState before;
  SatelliteState after;
  if (satellite_position(old, at, &before) != Status::Ok ||
      !(std::fabs(before.tk) <= params_.max_age_s)) {
    return EphemerisRefusal::None;  // the stored set is too old to judge the new one
  }
  if (eph.iode == old.iode) {
    return same_orbit(eph, old) ? EphemerisRefusal::None : EphemerisRefusal::IodeConflict;
  }
  if (satellite_position(eph, at, &after) != Status::Ok) {
    return EphemerisRefusal::None;  // validate_elements passed: the new set's own position follows
  }
  last_jump_m_ = (after.r_ecef - before.r_ecef).norm();
  return last_jump_m_ > kMaxOrbitJumpM ? EphemerisRefusal::OrbitJump : EphemerisRefusal::None;
}

Status EphemerisStore::update(const BroadcastElements& eph) {
  last_jump_m_ = 0.0;
  if (eph.prn < 1 || eph.prn > cap::kMaxPrn) {
    return refuse(EphemerisRefusal::BadPrn, &counters_.bad_prn, Status::OutOfRange);
  }
  const std::size_t slot = static_cast<std::size_t>(eph.prn - 1);
  if (eph.health != 0) {
    valid_[slot] = false;
    return refuse(EphemerisRefusal::Unhealthy, &counters_.unhealthy, Status::Rejected);
  }
  if (validate_elements(eph) != Status::Ok) {
    return refuse(EphemerisRefusal::Invalid, &counters_.invalid, Status::InvalidArgument);
  }
  const EphemerisRefusal why = check_against_stored(slot, eph);
  if (why == EphemerisRefusal::IodeConflict || why == EphemerisRefusal::OrbitJump) {
    suspect_[slot] = true;
    return refuse(why,
                  why == EphemerisRefusal::IodeConflict ? &counters_.iode_conflicts
                                                        : &counters_.orbit_jumps,
                  Status::Rejected);
  }
  sets_[slot] = eph;
  valid_[slot] = true;
  suspect_[slot] = false;
  ++counters_.accepted;
  return Status::Ok;
}

Status EphemerisStore::position(std::uint8_t prn, const GpsTime& t, SatelliteState* out) {
  if (prn < 1 || prn > cap::kMaxPrn) {
    ++counters_.bad_prn;
    return Status::OutOfRange;
  }
  const std::size_t slot = static_cast<std::size_t>(prn - 1);
  if (!valid_[slot]) {
    ++counters_.missing;
    return Status::NotReady;
  }
  if (suspect_[slot]) {
    ++counters_.suspect;
    return Status::Rejected;
  }
  SatelliteState state;
  const Status st = satellite_position(sets_[slot], t, &state);
  if (st == Status::NotConverged) {
    ++counters_.not_converged;
    return st;
  }
  if (st == Status::Stale) {
    ++counters_.stale;
    return st;
  }
  if (st != Status::Ok) {
    ++counters_.invalid;
    return st;
  }
  if (std::fabs(state.tk) > params_.max_age_s) {
    ++counters_.stale;
    return Status::Stale;
  }
  if (out != nullptr) {
    *out = state;
  }
  return Status::Ok;
}

bool EphemerisStore::has(std::uint8_t prn) const {
  return prn >= 1 && prn <= cap::kMaxPrn && valid_[static_cast<std::size_t>(prn - 1)];
}

bool EphemerisStore::get(std::uint8_t prn, BroadcastElements* out) const {
  if (!has(prn) || out == nullptr) {
    return false;
  }
  *out = sets_[static_cast<std::size_t>(prn - 1)];
  return true;
}

void EphemerisStore::clear() {
  valid_.fill(false);
  suspect_.fill(false);
  counters_ = EphemerisCounters{};
  last_refusal_ = EphemerisRefusal::None;
  last_jump_m_ = 0.0;
}

}  // namespace gpsatt::ephemeris
