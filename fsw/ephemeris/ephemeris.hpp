// GPS satellite positions from the broadcast ephemeris (IS-GPS-200 Table 20-IV),
// the inertial frame of the flight module, and the reference LOS.
#pragma once

#include "fsw/core/capacities.hpp"
#include "fsw/core/status.hpp"
#include "fsw/core/types.hpp"
#include "fsw/ephemeris/gps_time.hpp"

#include <array>
#include <cstdint>

namespace gpsatt::ephemeris {

// One satellite's broadcast ephemeris (subframes 2 and 3, with the subframe 1
// health and week), in SI units and radians. The app converts the ICD's
// semicircles to radians with constants::kGpsPi.
struct BroadcastElements {
  std::uint8_t prn = 0;     // 1..32
  std::uint8_t health = 0;  // subframe 1 SV health, 0 = all signals OK
  std::uint16_t iode = 0;   // issue of data, ephemeris
  std::int32_t week = 0;    // full GPS week of transmission (subframe 1 WN, resolved)
  double toe = 0.0;         // reference time of ephemeris, s of week
  double sqrtA = 0.0;       // sqrt(m)
  double e = 0.0;           // eccentricity, [0, kMaxEccentricity)
  double i0 = 0.0;          // inclination at toe, rad
  double Omega0 = 0.0;      // longitude of ascending node at weekly epoch, rad
  double OmegaDot = 0.0;    // rate of right ascension, rad/s
  double omega = 0.0;       // argument of perigee, rad
  double M0 = 0.0;          // mean anomaly at toe, rad
  double deltaN = 0.0;      // mean motion difference, rad/s
  double idot = 0.0;        // rate of inclination, rad/s
  double cuc = 0.0;         // argument of latitude corrections, rad
  double cus = 0.0;
  double crc = 0.0;  // orbit radius corrections, m
  double crs = 0.0;
  double cic = 0.0;  // inclination corrections, rad
  double cis = 0.0;
};

constexpr int kMaxKeplerIterations = 10;  // Newton; e < 0.1 converges in <= 5
constexpr double kMaxEccentricity = 0.1;  // the ICD's range is 0..0.03
constexpr double kMinSqrtA = 2500.0;      // sqrt(m): 6.25e6 m, below is no GPS orbit
constexpr double kMaxSqrtA = 8192.0;      // sqrt(m): the ICD field's range

struct SatelliteState {
  Vec3 r_ecef = Vec3::Zero();      // m, at the requested time
  double tk = 0.0;                 // s from toe (after week crossover)
  double eccentric_anomaly = 0.0;  // rad
  double kepler_residual = 0.0;    // |M - (E - e sin E)|, rad
};

// Satellite position in ECEF at time t by the Table 20-IV user algorithm.
// tk = t.sow - toe folded into [-302400, 302400] (the ICD's week crossover);
// the weeks must agree with that fold (toe in the transmission week or the
// next), otherwise Status::Stale. Kepler's equation by Newton from E = M,
// at most kMaxKeplerIterations (Status::NotConverged). No staleness limit here:
// the store applies it.
[[nodiscard]] Status satellite_position(const BroadcastElements& eph, const GpsTime& t,
                                        SatelliteState* out);

// Checks the fields a position needs (finite, ranges); health is not checked.
[[nodiscard]] Status validate_elements(const BroadcastElements& eph);

// The flight module's inertial frame: axes of ECEF at the epoch (set by
// telecommand), then fixed. r_inertial = R3(-theta) r_ecef with
// theta = omegaE (t - epoch).
[[nodiscard]] Vec3 ecef_to_inertial(const Vec3& r_ecef, const GpsTime& t, const GpsTime& epoch);
[[nodiscard]] Vec3 inertial_to_ecef(const Vec3& r_inertial, const GpsTime& t, const GpsTime& epoch);

// Unit LOS from the user to the GPS satellite, s = (r_gps - r_user)/|.|,
// both in the same frame. Status::Singular if they coincide (< 1 m),
// Status::NotFinite on a non-finite input.
[[nodiscard]] Status reference_los(const Vec3& r_gps, const Vec3& r_user, Vec3* s);

// Why the store refused a set or a position, counted.
struct EphemerisCounters {
  std::uint32_t accepted = 0;       // sets stored
  std::uint32_t bad_prn = 0;        // PRN outside 1..32 (set or query)
  std::uint32_t invalid = 0;        // fields non-finite or out of range
  std::uint32_t unhealthy = 0;      // health != 0: set refused, stored one dropped
  std::uint32_t stale = 0;          // |tk| over the limit at a query
  std::uint32_t missing = 0;        // query for a PRN without a set
  std::uint32_t not_converged = 0;  // Kepler iteration limit reached
  std::uint32_t iode_conflicts = 0;  // a set with the stored one's IODE and another orbit: refused
  std::uint32_t orbit_jumps = 0;     // a new IODE whose orbit jumps from the stored one: refused
  std::uint32_t suspect = 0;         // positions refused: the PRN's latest set was inconsistent
};

// Consecutive broadcast sets of one satellite describe the same orbit: at the
// new set's toe the two positions differ by the control segment's prediction
// error, a few metres (IS-GPS-200 URA index 0-2 is 2.4-4.85 m). A jump over
// this is a corrupted or foreign set (docs/faults.md, "Ephemeris checks").
constexpr double kMaxOrbitJumpM = 100.0;

struct EphemerisStoreParams {
  double max_age_s = 4.0 * 3600.0;  // s, largest |tk| a position may use
};

// Why the store refused the latest set it refused (for the owner's event).
enum class EphemerisRefusal : std::uint8_t {
  None = 0,
  BadPrn,        // PRN outside 1..32
  Invalid,       // fields non-finite or out of range
  Unhealthy,     // health != 0
  IodeConflict,  // the stored set's IODE with another orbit
  OrbitJump,     // a new IODE whose orbit is more than kMaxOrbitJumpM from the stored set's
};

// The latest healthy broadcast set of each PRN 1..32.
class EphemerisStore {
 public:
  // Status::InvalidArgument (and the previous parameters kept) unless
  // 0 < max_age_s <= 302400.
  [[nodiscard]] Status configure(const EphemerisStoreParams& params);

  // Stores the set for its PRN, replacing the previous one. Refused and
  // counted: bad PRN (OutOfRange), invalid fields (InvalidArgument), unhealthy
  // (Rejected; the PRN's stored set is dropped too, the satellite is unusable).
  // Checked against the stored set while that is within max_age_s of the new
  // set's toe (Rejected, the stored set kept): the same IODE with other
  // orbital elements (IodeConflict; a repeat of the stored set is accepted),
  // or a new IODE whose position at its toe is more than kMaxOrbitJumpM from
  // the stored set's (OrbitJump). Once the stored set is too old to compare,
  // the next valid set is taken. After such a refusal the PRN is suspect:
  // position() refuses it (Rejected, counted) until a set is taken, so that
  // no measurement of a satellite whose broadcast cannot be trusted is used.
  [[nodiscard]] Status update(const BroadcastElements& eph);

  // ECEF position of a PRN at t. Counted failures: OutOfRange (bad PRN),
  // NotReady (no set), Stale (|tk| over max_age_s or weeks inconsistent),
  // NotConverged.
  [[nodiscard]] Status position(std::uint8_t prn, const GpsTime& t, SatelliteState* out);

  bool has(std::uint8_t prn) const;
  // The stored set of a PRN (the non-volatile store saves them); false
  // (and *out untouched) when there is none.
  bool get(std::uint8_t prn, BroadcastElements* out) const;
  // Forgets every set and zeroes the counters (the module's power-on).
  void clear();
  const EphemerisCounters& counters() const { return counters_; }
  // The reason of the latest refusal of update() and, for OrbitJump, the jump (m).
  EphemerisRefusal last_refusal() const { return last_refusal_; }
  double last_jump_m() const { return last_jump_m_; }

 private:
  std::array<BroadcastElements, cap::kMaxPrn> sets_{};
  std::array<bool, cap::kMaxPrn> valid_{};
  std::array<bool, cap::kMaxPrn> suspect_{};  // the latest set was refused as inconsistent
  EphemerisStoreParams params_{};
  EphemerisCounters counters_{};
  EphemerisRefusal last_refusal_ = EphemerisRefusal::None;
  double last_jump_m_ = 0.0;

  Status refuse(EphemerisRefusal why, std::uint32_t* counter, Status s);
  // Against the stored set of the slot: None (take it), IodeConflict or OrbitJump.
  EphemerisRefusal check_against_stored(std::size_t slot, const BroadcastElements& eph);
};

}  // namespace gpsatt::ephemeris
