// RINEX 3.04 files of a run (docs/rinex.md): one observation file per
// antenna (GPS L1 C/A: C1C, L1C, S1C) and one GPS navigation file of the
// broadcast ephemerides, written from the packets the receiver sends, so
// that a reader (tools/rinex, gpsatt-rinex) gives the same packets back.
//
// Sign: format 2's carrier phase is the received carrier's phase, which
// falls as the range grows (hal/ICD-measurement.md); RINEX's L has the sign
// of the pseudorange. So L1C = -phase_cycles, exactly.
#pragma once

#include <array>
#include <cstdint>
#include <fstream>
#include <string>

#include "hal/packets.hpp"

namespace gpsatt::sim {

// GPS time <-> the calendar date and time of day that RINEX prints (GPS
// time scale, no leap seconds).
struct RinexCalendar {
  int year = 1980;
  int month = 1;
  int day = 6;
  int hour = 0;
  int minute = 0;
  std::uint64_t ns = 0;  // nanoseconds into the minute
};
RinexCalendar toRinexCalendar(const hal::GpsTime& t);
// False when the date is not a day of the calendar or lies outside GPS
// weeks 0..65535.
bool fromRinexCalendar(const RinexCalendar& c, hal::GpsTime* t);

// RINEX's loss-of-lock indicator of an antenna status (bit 0 lost lock,
// bit 1 half-cycle) and back.
int rinexLli(std::uint8_t antenna_status);
std::uint8_t statusOfLli(int lli);

// Writes DIR/antenna<a>.rnx (a = 0..3) and DIR/nav.rnx. Feed it every
// NAVIGATION, EPHEMERIS and MEASUREMENT (format 2) the receiver sends, in
// order; finish() at the end. Throws std::runtime_error on a write error or
// a measurement of another format.
class RinexWriter {
 public:
  explicit RinexWriter(const std::string& dir);
  void navigation(const hal::Navigation& n);
  void ephemeris(const hal::Ephemeris& e);
  void measurement(const hal::Measurement& m);
  void finish();

 private:
  void writeObsHeaders(const hal::Measurement& first);
  std::string dir_;
  std::array<std::ofstream, hal::kAntennas> obs_;
  std::ofstream nav_;
  bool obs_header_ = false;
  bool nav_header_ = false;
  std::array<double, 3> approx_{};
  std::uint64_t epochs_ = 0;
};

}  // namespace gpsatt::sim
