// RINEX 3 (and 2) files -> the receiver's HAL packet stream (docs/rinex.md):
// per-antenna observation files (GPS L1 C/A: L1C, C1C, S1C) and a GPS
// navigation file become the TELECOMMAND, EPHEMERIS, NAVIGATION and
// MEASUREMENT (format 2) packets the simulator's packet writer sends,
// packed with the HAL encoder. Ground tool; no flight code.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "hal/packets.hpp"

namespace gpsatt::rinex {

// A file that cannot be read as RINEX 2 or 3: what() is one line
// "FILE:LINE: what is wrong" (LINE 0: the file as a whole).
class RinexError : public std::runtime_error {
 public:
  RinexError(const std::string& file, int line, const std::string& what)
      : std::runtime_error(file + ":" + std::to_string(line) + ": " + what) {}
};

struct ObsRecord {
  int prn = 0;
  double phase_cycles = 0.0;   // L1C as printed (0: missing)
  double pseudorange_m = 0.0;  // C1C (0: missing)
  double snr_dbhz = 0.0;       // S1C (0: missing)
  int lli = 0;                 // L1C's loss-of-lock indicator, bits 0..1
  int line = 0;                // where it was read
};

struct ObsEpoch {
  hal::GpsTime time;
  int line = 0;
  std::vector<ObsRecord> sats;  // GPS only, file order
};

struct NavRecord {
  hal::Ephemeris eph;
  int line = 0;
  // The satellite clock, which the HAL's EPHEMERIS does not carry: used by
  // the reader's own navigation fix only. toc in s since GPS week 0.
  double toc_s = 0.0;
  std::array<double, 3> af{};
  double tgd_s = 0.0;
};

std::vector<ObsEpoch> readObservations(const std::string& path);
std::vector<NavRecord> readNavigation(const std::string& path);

struct StreamOptions {
  int calibration_mode = -1;  // SET_CALIBRATION_MODE's argument; -1: none sent
  int hidden_units = -1;      // SET_HIDDEN_UNITS's argument; -1: none sent
};

struct StreamStats {
  std::uint64_t packets = 0;
  std::uint64_t epochs = 0;
  std::uint64_t ephemerides = 0;
  std::uint64_t navigation_fixes = 0;  // epochs whose NAVIGATION has a position
};

// The packet stream of one receiver: obs[a] is antenna a's file (0 the
// master). Throws RinexError for a bad file or a packet the ICD refuses.
std::vector<std::uint8_t> buildStream(const std::array<std::string, hal::kAntennas>& obs,
                                      const std::string& nav, const StreamOptions& opt,
                                      StreamStats* stats);

}  // namespace gpsatt::rinex
