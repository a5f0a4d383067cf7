// RTKLIB as an outside oracle for the flight ephemeris unit (issue 15 item 5,
// docs/ambiguity.md "RTKLIB as an oracle"; test only, never in the flight
// image). Every EPHEMERIS packet the simulator sends for the shipped
// constellation scenarios (the thesis sky and the YUMA 2001 almanac) goes
// through the flight path (decoder, app::to_elements, EphemerisStore) and,
// independently, into RTKLIB's eph_t; the satellite's ECEF position from
// EphemerisStore::position and from RTKLIB's eph2pos (Debian's
// libRTKLib.so, its header from `apt-get source rtklib`) must agree over the
// set's fit interval.
#include "fsw/app/convert.hpp"
#include "fsw/ephemeris/ephemeris.hpp"
#include "hal/decoder.hpp"
#include "hal/field_checks.hpp"
#include "sim/packet_writer.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"
#include "tests/support/fake_links.hpp"

#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <tuple>
#include <vector>

extern "C" {
#include "rtklib.h"  // NOLINT: RTKLIB's own header, from apt-get source rtklib
}

#include "CppUTest/TestHarness.h"

// RTKLIB's library leaves its progress callbacks to the application.
extern "C" int showmsg(const char*, ...) { return 0; }
extern "C" void settspan(gtime_t, gtime_t) {}
extern "C" void settime(gtime_t) {}

namespace hal = gpsatt::hal;

namespace {

struct Comparison {
  int packets = 0;   // EPHEMERIS packets compared (the simulator repeats a set)
  int sets = 0;      // distinct sets among them (PRN, IODE, toe)
  int points = 0;    // positions compared
  double worst_m = 0.0;
};

// The RTKLIB broadcast set of an EPHEMERIS packet (hal/ICD.md 3.3): the
// packet's fields as RTKLIB's RINEX reader would fill them.
eph_t to_rtklib(const hal::Ephemeris& e) {
  eph_t r{};
  r.sat = satno(SYS_GPS, e.prn);
  r.iode = e.iode;
  r.iodc = e.iode;
  r.svh = e.health;
  r.week = e.toe_week;
  r.toe = gpst2time(e.toe_week, e.toe_s);
  r.toc = r.toe;
  r.ttr = r.toe;
  r.A = e.sqrt_a * e.sqrt_a;
  r.e = e.e;
  r.i0 = e.i0;
  r.OMG0 = e.omega0;
  r.omg = e.omega;
  r.M0 = e.m0;
  r.deln = e.delta_n;
  r.OMGd = e.omega_dot;
  r.idot = e.idot;
  r.crc = e.crc;
  r.crs = e.crs;
  r.cuc = e.cuc;
  r.cus = e.cus;
  r.cic = e.cic;
  r.cis = e.cis;
  r.toes = e.toe_s;
  r.fit = 4.0;
  return r;
}

// Every EPHEMERIS packet of the scenario's stream, through the flight
// decoder, compared at toe - 2 h .. toe + 2 h every 10 min.
Comparison compare_scenario(const std::string& path) {
  Comparison c;
  const gpsatt::sim::Scenario sc = gpsatt::sim::loadScenario(path);
  gpsatt::sim::Simulator sim(sc);
  gpsatt::test::VectorLink link;
  gpsatt::sim::PacketWriter w(link);
  for (int k = 0; k < sim.epochCount(); ++k) {
    w.writeEpoch(sim, sim.next());
  }
  w.finish();
  hal::Decoder dec;
  dec.configure(hal::receiver_and_ground_mask());
  static gpsatt::ephemeris::EphemerisStore store;  // static: 32 sets
  gpsatt::ephemeris::EphemerisStoreParams sp;
  sp.max_age_s = 4.0 * 3600.0;
  CHECK(store.configure(sp) == gpsatt::Status::Ok);
  store.clear();
  std::set<std::tuple<int, int, double>> distinct;
  std::size_t off = 0;
  const std::size_t n = link.bytes.size();
  for (std::size_t guard = 0; guard <= n; ++guard) {
    const hal::FeedResult r = dec.feed(link.bytes.data() + off, n - off);
    off += r.consumed;
    if (r.status != hal::DecodeStatus::Accepted) {
      break;
    }
    if (dec.packet().apid != hal::Apid::Ephemeris) {
      continue;
    }
    const hal::Ephemeris& e = dec.packet().body.ephemeris;
    if (store.update(gpsatt::app::to_elements(e)) != gpsatt::Status::Ok) {
      continue;  // unhealthy: the flight unit keeps none
    }
    const eph_t ref = to_rtklib(e);
    ++c.packets;
    distinct.insert({e.prn, e.iode, e.toe_week * 604800.0 + e.toe_s});
    for (int m = -12; m <= 12; ++m) {
      const double dt = 600.0 * m;
      // The same instant for both: GPS week and seconds of week.
      double sow = e.toe_s + dt;
      std::int32_t week = e.toe_week;
      if (sow < 0.0) {
        sow += 604800.0;
        --week;
      } else if (sow >= 604800.0) {
        sow -= 604800.0;
        ++week;
      }
      gpsatt::ephemeris::SatelliteState s;
      const gpsatt::ephemeris::GpsTime t{week, sow};
      CHECK(store.position(e.prn, t, &s) == gpsatt::Status::Ok);
      double rs[3] = {0.0, 0.0, 0.0};
      double dts = 0.0;
      double var = 0.0;
      eph2pos(gpst2time(week, sow), &ref, rs, &dts, &var);
      const double d = std::sqrt((s.r_ecef.x() - rs[0]) * (s.r_ecef.x() - rs[0]) +
                                 (s.r_ecef.y() - rs[1]) * (s.r_ecef.y() - rs[1]) +
                                 (s.r_ecef.z() - rs[2]) * (s.r_ecef.z() - rs[2]));
      c.worst_m = std::fmax(c.worst_m, d);
      ++c.points;
    }
  }
  c.sets = static_cast<int>(distinct.size());
  return c;
}

}  // namespace

TEST_GROUP(RtklibEphemeris){};

TEST(RtklibEphemeris, TheFlightUnitAgreesWithRtklibOnEveryShippedEphemeris) {
  const char* scenarios[] = {"config/scenarios/thesis-unknown.toml",
                             "config/scenarios/yuma-2001-unknown.toml"};
  for (const char* s : scenarios) {
    const Comparison c = compare_scenario(std::string(GPSATT_SOURCE_DIR) + "/" + s);
    printf("\n  %s: %d EPHEMERIS packets (%d distinct sets), %d positions, worst |flight - eph2pos| %.3e m",
           s, c.packets, c.sets, c.points, c.worst_m);
    CHECK(c.sets >= 24);
    LONGS_EQUAL(25 * c.packets, c.points);
    // Both evaluate IS-GPS-200's user algorithm in binary64: a millimetre
    // is a thousand times their round-off at 26 600 km.
    CHECK(c.worst_m < 1e-3);
  }
}
