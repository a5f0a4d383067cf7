// The store's consistency checks (docs/faults.md, "Ephemeris checks"): a set
// with the IODE in force and another orbit, and a new IODE whose orbit jumps,
// are refused with the set in force kept; a repeat, a genuine new set and a
// set arriving after the stored one has aged out are taken.
#include "fsw/core/constants.hpp"
#include "fsw/ephemeris/ephemeris.hpp"

#include <cmath>

#include "CppUTest/TestHarness.h"

using namespace gpsatt;
using namespace gpsatt::ephemeris;

namespace {

constexpr double kA = 26560.0e3;  // m
constexpr double kMu = 3.986005e14;

EphemerisStore g_store;  // static storage: 32 sets

BroadcastElements set_at(double toe, std::uint16_t iode) {
  BroadcastElements e;
  e.prn = 9;
  e.iode = iode;
  e.week = 1134;
  e.toe = toe;
  e.sqrtA = std::sqrt(kA);
  e.i0 = 55.0 * constants::kDegToRad;
  e.Omega0 = 1.0;
  e.omega = 0.3;
  e.M0 = 0.7 + std::sqrt(kMu / (kA * kA * kA)) * (toe - 180000.0);  // the same orbit, later toe
  return e;
}

Vec3 where(double sow) {
  SatelliteState s;
  CHECK(g_store.position(9, GpsTime{1134, sow}, &s) == Status::Ok);
  return s.r_ecef;
}

}  // namespace

// clang-format off
TEST_GROUP(EphemerisConsistency) {
  void setup() override {
    CHECK(g_store.configure(EphemerisStoreParams{}) == Status::Ok);  // max age 4 h
    g_store.clear();
  }
};
// clang-format on

TEST(EphemerisConsistency, TheSameIodeWithAnotherOrbitIsRefusedAndTheSetInForceKept) {
  const BroadcastElements good = set_at(180000.0, 40);
  CHECK(g_store.update(good) == Status::Ok);
  const Vec3 before = where(181000.0);
  BroadcastElements bad = good;
  bad.M0 += 5000.0 / kA;  // 5 km along-track, IODE unchanged
  CHECK(g_store.update(bad) == Status::Rejected);
  CHECK(g_store.last_refusal() == EphemerisRefusal::IodeConflict);
  UNSIGNED_LONGS_EQUAL(1, g_store.counters().iode_conflicts);
  // The satellite is suspect until a set is taken: no position at all.
  SatelliteState s;
  CHECK(g_store.position(9, GpsTime{1134, 181000.0}, &s) == Status::Rejected);
  UNSIGNED_LONGS_EQUAL(1, g_store.counters().suspect);
  CHECK(g_store.update(good) == Status::Ok);  // a repeat of the set in force is taken
  DOUBLES_EQUAL(0.0, (where(181000.0) - before).norm(), 0.0);  // the set kept
  UNSIGNED_LONGS_EQUAL(2, g_store.counters().accepted);
}

TEST(EphemerisConsistency, ANewIodeWhoseOrbitJumpsIsRefusedWithTheJump) {
  CHECK(g_store.update(set_at(180000.0, 40)) == Status::Ok);
  const Vec3 before = where(187200.0);
  BroadcastElements bad = set_at(187200.0, 41);
  bad.M0 += 5000.0 / kA;
  CHECK(g_store.update(bad) == Status::Rejected);
  CHECK(g_store.last_refusal() == EphemerisRefusal::OrbitJump);
  DOUBLES_EQUAL(5000.0, g_store.last_jump_m(), 5.0);
  UNSIGNED_LONGS_EQUAL(1, g_store.counters().orbit_jumps);
  SatelliteState s;
  CHECK(g_store.position(9, GpsTime{1134, 187200.0}, &s) == Status::Rejected);  // suspect
  // A second wrong set is judged against the set in force, not the refused one.
  bad.iode = 43;
  CHECK(g_store.update(bad) == Status::Rejected);
  UNSIGNED_LONGS_EQUAL(2, g_store.counters().orbit_jumps);
  // The next genuine set (the orbit of the set in force) is taken.
  CHECK(g_store.update(set_at(194400.0, 42)) == Status::Ok);
  DOUBLES_EQUAL(0.0, (where(187200.0) - before).norm(), 1e-6);  // the same orbit as before
  CHECK(g_store.last_jump_m() < 1e-3);
  UNSIGNED_LONGS_EQUAL(2, g_store.counters().accepted);
}

TEST(EphemerisConsistency, AJumpJustUnderTheLimitIsTaken) {
  CHECK(g_store.update(set_at(180000.0, 40)) == Status::Ok);
  BroadcastElements next = set_at(187200.0, 41);
  next.M0 += 0.9 * kMaxOrbitJumpM / kA;
  CHECK(g_store.update(next) == Status::Ok);
  DOUBLES_EQUAL(0.9 * kMaxOrbitJumpM, g_store.last_jump_m(), 0.01 * kMaxOrbitJumpM);
  UNSIGNED_LONGS_EQUAL(0, g_store.counters().orbit_jumps);
}

TEST(EphemerisConsistency, ASetTooOldToCompareDoesNotHoldBackTheNextOne) {
  CHECK(g_store.update(set_at(180000.0, 40)) == Status::Ok);
  // 5 h later the stored set is beyond the 4 h limit: the new one, however
  // far from it, is taken (there is nothing left to judge it by).
  BroadcastElements next = set_at(198000.0, 41);
  next.M0 += 5000.0 / kA;
  CHECK(g_store.update(next) == Status::Ok);
  UNSIGNED_LONGS_EQUAL(0, g_store.counters().orbit_jumps);
  // And a same-IODE set after a stored one aged out is taken too.
  BroadcastElements again = set_at(216000.0, 41);
  CHECK(g_store.update(again) == Status::Ok);
  UNSIGNED_LONGS_EQUAL(0, g_store.counters().iode_conflicts);
}
