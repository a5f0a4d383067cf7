// gpsatt-rinex --obs ANT0 ANT1 ANT2 ANT3 --nav NAV --out FILE [--mode known|unknown] [--hidden N]
//
// Per-antenna RINEX 3 observation files (antenna 0 the master) and a GPS
// navigation file -> the receiver's HAL packet stream (format 2
// MEASUREMENT, EPHEMERIS, NAVIGATION, TELECOMMAND SET_INERTIAL_EPOCH at the
// first epoch), to fly with gpsatt-fsw (docs/rinex.md). Exit 0 done, 2 bad
// arguments or a bad file (one line FILE:LINE: what), 1 an I/O failure.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "tools/rinex/rinex_reader.hpp"

namespace {

int usage(const std::string& msg) {
  std::fprintf(
      stderr,
      "gpsatt-rinex: %s\nusage: gpsatt-rinex --obs ANT0 ANT1 ANT2 ANT3 --nav NAV --out FILE "
      "[--mode known|unknown] [--hidden N]\n",
      msg.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::array<std::string, gpsatt::hal::kAntennas> obs;
  std::string nav, out;
  gpsatt::rinex::StreamOptions opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--obs" && i + 4 < argc) {
      for (auto& o : obs) {
        o = argv[++i];
      }
    } else if ((a == "--nav" || a == "--out" || a == "--mode" || a == "--hidden") && i + 1 < argc) {
      const std::string v = argv[++i];
      if (a == "--nav") {
        nav = v;
      } else if (a == "--out") {
        out = v;
      } else if (a == "--mode") {
        if (v != "known" && v != "unknown") {
          return usage("--mode is known or unknown, not '" + v + "'");
        }
        opt.calibration_mode = v == "known" ? 0 : 1;
      } else {
        char* end = nullptr;
        const long h = std::strtol(v.c_str(), &end, 10);
        if (*end != '\0' || h < 1 || h > 80) {
          return usage("--hidden is 1..80, not '" + v + "'");
        }
        opt.hidden_units = static_cast<int>(h);
      }
    } else if (a == "--help" || a == "-h") {
      std::printf(
          "usage: gpsatt-rinex --obs ANT0 ANT1 ANT2 ANT3 --nav NAV --out FILE "
          "[--mode known|unknown] [--hidden N]\n");
      return 0;
    } else {
      return usage("unknown or incomplete argument '" + a + "'");
    }
  }
  if (obs[0].empty() || nav.empty() || out.empty()) {
    return usage("--obs (four files), --nav and --out are required");
  }
  std::vector<std::uint8_t> bytes;
  gpsatt::rinex::StreamStats st;
  try {
    bytes = gpsatt::rinex::buildStream(obs, nav, opt, &st);
  } catch (const gpsatt::rinex::RinexError& e) {
    std::fprintf(stderr, "gpsatt-rinex: %s\n", e.what());
    return 2;
  }
  std::ofstream f(out, std::ios::binary);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  f.close();
  if (!f) {
    std::fprintf(stderr, "gpsatt-rinex: cannot write %s\n", out.c_str());
    return 1;
  }
  std::fprintf(stderr,
               "gpsatt-rinex: %llu epochs (%llu with a navigation fix), %llu ephemerides, %llu "
               "packets, %zu bytes to %s\n",
               static_cast<unsigned long long>(st.epochs),
               static_cast<unsigned long long>(st.navigation_fixes),
               static_cast<unsigned long long>(st.ephemerides),
               static_cast<unsigned long long>(st.packets), bytes.size(), out.c_str());
  return 0;
}
