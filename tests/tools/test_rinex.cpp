// RINEX 3 (docs/rinex.md): the simulator's RINEX files read back by the
// ground tool (tools/rinex) give the simulator's own format-2 packets field
// by field, to RINEX's printed precision; and a bad file is one clear line
// FILE:LINE: what.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "hal/decoder.hpp"
#include "sim/faults.hpp"
#include "sim/packet_writer.hpp"
#include "sim/rinex.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"
#include "tools/rinex/rinex_reader.hpp"

#include "tests/support/fake_links.hpp"

#include "CppUTest/TestHarness.h"

using namespace gpsatt;

namespace {

std::string tempDir(const char* name) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("gpsatt-test-rinex-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::create_directories(p);
  return p.string();
}

std::vector<hal::Packet> decodeAll(const std::vector<std::uint8_t>& bytes) {
  static hal::Decoder dec;
  dec.configure(hal::receiver_and_ground_mask());
  std::vector<hal::Packet> out;
  std::size_t off = 0;
  for (int guard = 0; guard < 1000000 && off < bytes.size(); ++guard) {
    const hal::FeedResult f = dec.feed(bytes.data() + off, bytes.size() - off);
    off += f.consumed;
    if (f.status != hal::DecodeStatus::Accepted) {
      break;
    }
    out.push_back(dec.packet());
  }
  LONGS_EQUAL(0, dec.rejected_total());
  return out;
}

std::vector<hal::Packet> only(const std::vector<hal::Packet>& ps, hal::Apid apid) {
  std::vector<hal::Packet> out;
  for (const auto& p : ps) {
    if (p.apid == apid) {
      out.push_back(p);
    }
  }
  return out;
}

const char* kScenario =
    "[scenario]\ncalibration_hours = 3.0\nevaluation_hours = 1.0\n"
    "[attitude]\nprofile = \"nadir\"\n[receiver]\nformat = 2\n";

// The simulator's stream of `sc` (RINEX into dir).
std::vector<std::uint8_t> simulate(const sim::Scenario& sc, const std::string& dir) {
  sim::Simulator s(sc);
  test::VectorLink link;
  std::ostringstream csv;
  sim::FaultInjector faults(sc, &csv);
  sim::PacketWriter w(link);
  sim::RinexWriter rinex(dir);
  w.setFaults(&faults);
  w.setRinex(&rinex);
  for (int k = 0; k < s.epochCount(); ++k) {
    w.writeEpoch(s, s.next());
  }
  w.finish();
  rinex.finish();
  return link.bytes;
}

std::array<std::string, hal::kAntennas> obsFiles(const std::string& dir) {
  return {dir + "/antenna0.rnx", dir + "/antenna1.rnx", dir + "/antenna2.rnx",
          dir + "/antenna3.rnx"};
}

}  // namespace

TEST_GROUP(Rinex){};

// Phases and pseudoranges print with 3 decimals (F14.3), the broadcast
// orbit with 13 significant digits (D19.12): the round trip is exact to those.
TEST(Rinex, TheReaderGivesTheSimulatorsFormat2PacketsBack) {
  const std::string dir = tempDir("roundtrip");
  // One slip with the counter (the LLI) on antenna 2 of the first channel.
  sim::Scenario plain = sim::parseScenario(kScenario, "t.toml", ".");
  const std::vector<hal::Packet> first = decodeAll(simulate(plain, dir));
  const int prn = only(first, hal::Apid::Measurement)[10].body.measurement.channels[0].prn;
  const sim::Scenario sc = sim::parseScenario(
      std::string(kScenario) + "[[faults]]\nkind = \"cycle_slip\"\nprn = " + std::to_string(prn) +
          "\nantenna = 2\nsize = 3.0\nstart_s = 3000.0\nstop_s = 6000.0\n",
      "t.toml", ".");
  const std::vector<hal::Packet> want = decodeAll(simulate(sc, dir));
  rinex::StreamOptions opt;
  opt.calibration_mode = 1;  // the scenario's: unknown, 40 hidden units
  opt.hidden_units = 40;
  rinex::StreamStats st;
  const std::vector<hal::Packet> got =
      decodeAll(rinex::buildStream(obsFiles(dir), dir + "/nav.rnx", opt, &st));
  LONGS_EQUAL(want.size(), got.size());
  LONGS_EQUAL(48, st.epochs);
  LONGS_EQUAL(48, st.navigation_fixes);
  double worst_phase = 0.0, worst_range = 0.0, worst_eph = 0.0, worst_nav = 0.0;
  int lost_lock = 0, slips = 0;
  for (std::size_t i = 0; i < want.size(); ++i) {
    const hal::Packet& w = want[i];
    const hal::Packet& g = got[i];
    LONGS_EQUAL(static_cast<int>(w.apid), static_cast<int>(g.apid));
    if (w.apid == hal::Apid::Telecommand) {
      const hal::Telecommand& a = w.body.telecommand;
      const hal::Telecommand& b = g.body.telecommand;
      CHECK(a.time == b.time);
      CHECK(a.epoch == b.epoch);
      LONGS_EQUAL(static_cast<int>(a.opcode), static_cast<int>(b.opcode));
      LONGS_EQUAL(a.arg, b.arg);
    } else if (w.apid == hal::Apid::Ephemeris) {
      const hal::Ephemeris& a = w.body.ephemeris;
      const hal::Ephemeris& b = g.body.ephemeris;
      CHECK(a.time == b.time);
      LONGS_EQUAL(a.prn, b.prn);
      LONGS_EQUAL(a.health, b.health);
      LONGS_EQUAL(a.iode, b.iode);
      LONGS_EQUAL(a.toe_week, b.toe_week);
      const double fa[] = {a.toe_s, a.sqrt_a, a.e,       a.i0,   a.omega0, a.omega_dot,
                           a.omega, a.m0,     a.delta_n, a.idot, a.cuc,    a.cus,
                           a.crc,   a.crs,    a.cic,     a.cis};
      const double fb[] = {b.toe_s, b.sqrt_a, b.e,       b.i0,   b.omega0, b.omega_dot,
                           b.omega, b.m0,     b.delta_n, b.idot, b.cuc,    b.cus,
                           b.crc,   b.crs,    b.cic,     b.cis};
      for (std::size_t k = 0; k < sizeof fa / sizeof fa[0]; ++k) {
        const double rel = std::fabs(fa[k] - fb[k]) / std::max(std::fabs(fa[k]), 1e-300);
        worst_eph = std::max(worst_eph, fa[k] == fb[k] ? 0.0 : rel);
        CHECK(fa[k] == fb[k] || rel <= 5e-13);  // D19.12: half a unit in the 13th digit
      }
    } else if (w.apid == hal::Apid::Navigation) {
      const hal::Navigation& a = w.body.navigation;
      const hal::Navigation& b = g.body.navigation;
      CHECK(a.time == b.time);
      LONGS_EQUAL(hal::kNavPositionValid, b.valid);  // no velocity from RINEX
      double d2 = 0.0;
      for (std::size_t k = 0; k < 3; ++k) {
        d2 += (a.position_m[k] - b.position_m[k]) * (a.position_m[k] - b.position_m[k]);
      }
      worst_nav = std::max(worst_nav, std::sqrt(d2));
    } else {
      LONGS_EQUAL(static_cast<int>(hal::Apid::Measurement), static_cast<int>(w.apid));
      const hal::Measurement& a = w.body.measurement;
      const hal::Measurement& b = g.body.measurement;
      CHECK(a.time == b.time);
      LONGS_EQUAL(a.format, b.format);
      LONGS_EQUAL(a.n_channels, b.n_channels);
      for (std::size_t c = 0; c < a.n_channels; ++c) {
        const hal::MeasurementChannel& x = a.channels[c];
        const hal::MeasurementChannel& y = b.channels[c];
        LONGS_EQUAL(x.prn, y.prn);
        LONGS_EQUAL(x.flags, y.flags);
        for (std::size_t k = 0; k < hal::kAntennas; ++k) {
          LONGS_EQUAL(x.antenna_status[k], y.antenna_status[k]);
          LONGS_EQUAL(x.antenna_slips[k], y.antenna_slips[k]);
          LONGS_EQUAL(x.lock_time_s[k], y.lock_time_s[k]);
          DOUBLES_EQUAL(x.cn0_dbhz[k], y.cn0_dbhz[k], 5e-4);
          worst_phase = std::max(worst_phase, std::fabs(x.phase_cycles[k] - y.phase_cycles[k]));
          worst_range = std::max(worst_range, std::fabs(x.pseudorange_m[k] - y.pseudorange_m[k]));
          lost_lock += (y.antenna_status[k] & hal::kAntennaLostLock) != 0 ? 1 : 0;
          slips += y.antenna_slips[k];
        }
      }
    }
  }
  // F14.3: half a unit in the third decimal, plus binary64's spacing at ~1e8.
  CHECK(worst_phase <= 5e-4 + 2e-8);
  CHECK(worst_range <= 5e-4 + 4e-9);
  CHECK(worst_nav < 0.05);    // the reader's own fix from millimetre pseudoranges
  LONGS_EQUAL(1, lost_lock);  // the slip's epoch, LLI 1 on antenna 2
  CHECK(slips > 0);
  std::printf(
      "\nRINEX round trip: %zu packets; worst |d phase| %.2e cycles, |d pseudorange| %.2e m, "
      "ephemeris relative %.1e, navigation fix %.2e m\n",
      want.size(), worst_phase, worst_range, worst_eph, worst_nav);
  std::filesystem::remove_all(dir);
}

namespace {

// The one line a bad file gives, "" if it reads.
std::string errorOf(const std::string& dir, const std::string& obs0, const std::string& nav) {
  std::array<std::string, hal::kAntennas> files = obsFiles(dir);
  files[0] = obs0;
  try {
    (void)rinex::buildStream(files, nav, rinex::StreamOptions{}, nullptr);
  } catch (const rinex::RinexError& e) {
    return e.what();
  }
  return "";
}

std::vector<std::string> linesOf(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string s; std::getline(in, s);) {
    out.push_back(s);
  }
  return out;
}

std::string write(const std::string& path, const std::vector<std::string>& lines) {
  std::ofstream out(path);
  for (const auto& s : lines) {
    out << s << '\n';
  }
  return path;
}

int lineOf(const std::vector<std::string>& lines, const std::string& start) {
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].rfind(start, 0) == 0) {
      return static_cast<int>(i);
    }
  }
  FAIL(("no line starts with " + start).c_str());
  return -1;
}

}  // namespace

TEST(Rinex, ABadFileIsOneLineWithFileLineAndWhat) {
  const std::string dir = tempDir("bad");
  (void)simulate(sim::parseScenario(kScenario, "t.toml", "."), dir);
  const std::string obs = dir + "/antenna0.rnx";
  const std::string nav = dir + "/nav.rnx";
  STRCMP_EQUAL("", errorOf(dir, obs, nav).c_str());
  const std::vector<std::string> o = linesOf(obs);
  const std::vector<std::string> n = linesOf(nav);
  const std::string bad = dir + "/bad.rnx";
  struct Case {
    std::vector<std::string> obs;  // empty: the good file
    std::vector<std::string> nav;
    std::string want;
  };
  std::vector<Case> cases;
  {
    auto v = o;
    v[0].replace(0, 9, "     4.01");
    cases.push_back({v, {}, bad + ":1: RINEX version 4.01: RINEX 2 and 3 are read"});
  }
  {
    auto v = o;
    const int e = lineOf(v, ">");
    v[static_cast<std::size_t>(e) + 1].replace(19, 14, "  12345x78.901");
    cases.push_back({v,
                     {},
                     bad + ":" + std::to_string(e + 2) +
                         ": not a number for L1C: '12345x78.901' (columns 20-33)"});
  }
  {
    auto v = o;
    const int e = lineOf(v, ">");
    v.resize(static_cast<std::size_t>(e) + 2);
    cases.push_back({v,
                     {},
                     bad + ":" + std::to_string(e + 2) + ": the file ends inside the epoch (" +
                         std::to_string(std::stoi(o[static_cast<std::size_t>(e)].substr(32, 3))) +
                         " satellites announced)"});
  }
  {
    auto v = o;
    const int h = lineOf(v, "G    3 C1C L1C S1C");
    v[static_cast<std::size_t>(h)].replace(0, 18, "G    2 C1C S1C    ");
    const int end =
        lineOf(v, "                                                            END OF HEADER");
    cases.push_back(
        {v,
         {},
         bad + ":" + std::to_string(end + 1) + ": no GPS L1C observation in SYS / # / OBS TYPES"});
  }
  {
    auto v = o;
    v.erase(
        v.begin() +
            lineOf(v, "                                                            END OF HEADER"),
        v.end());
    cases.push_back(
        {v, {}, bad + ":" + std::to_string(v.size()) + ": the file ends before END OF HEADER"});
  }
  {
    auto v = n;
    const int g = lineOf(v, "G");
    v.erase(v.begin() + g + 7);  // the last broadcast orbit line of the first set
    cases.push_back({{},
                     v,
                     bad + ":" + std::to_string(g + 8) + ": broadcast orbit line 7 of " +
                         v[static_cast<std::size_t>(g)].substr(0, 3) + " missing"});
  }
  {
    auto v = n;
    const int g = lineOf(v, "G");
    v[static_cast<std::size_t>(g) + 6].replace(23, 19, "   70.000000000E+00");
    cases.push_back(
        {{},
         v,
         bad + ":" + std::to_string(g + 1) + ": SV health 70.000000 is not an integer in 0..63"});
  }
  for (const Case& c : cases) {
    const std::string got =
        c.obs.empty() ? errorOf(dir, obs, write(bad, c.nav)) : errorOf(dir, write(bad, c.obs), nav);
    STRCMP_EQUAL(c.want.c_str(), got.c_str());
    CHECK(got.find('\n') == std::string::npos);
  }
  STRCMP_EQUAL((dir + "/none.rnx:0: cannot open the file").c_str(),
               errorOf(dir, dir + "/none.rnx", nav).c_str());
  std::filesystem::remove_all(dir);
}
