#include <algorithm>
#include <cerrno>
#include <cstdarg>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "sim/rinex.hpp"

namespace gpsatt::sim {

namespace {

constexpr std::uint64_t kNsPerDay = 86400ULL * 1000000000ULL;
constexpr int kGpsEpochDayOfYear = 5;  // 1980-01-06 is day 5 (from 0) of 1980

bool leap(int y) {
  return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
}
int daysInYear(int y) {
  return leap(y) ? 366 : 365;
}
int daysInMonth(int y, int m) {
  static const int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return m == 2 && leap(y) ? 29 : kDays[m - 1];
}

// One header record: 60 columns of content, the label in 61..80.
std::string header(const std::string& content, const char* label) {
  std::string s = content.substr(0, 60);
  s.resize(60, ' ');
  return s + label + "\n";
}

std::string printf_(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string printf_(const char* fmt, ...) {
  char buf[256];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  return buf;
}

// "yyyy mm dd hh mm" with the seconds as F11.7 (epoch lines) from whole ns.
std::string epochText(const hal::GpsTime& t) {
  const RinexCalendar c = toRinexCalendar(t);
  return printf_("%4d %02d %02d %02d %02d%3llu.%07llu", c.year, c.month, c.day, c.hour, c.minute,
                 static_cast<unsigned long long>(c.ns / 1000000000ULL),
                 static_cast<unsigned long long>((c.ns % 1000000000ULL) / 100ULL));
}

void check(const std::ostream& out, const std::string& path) {
  if (!out) {
    throw std::runtime_error("cannot write " + path + ": " +
                             std::strerror(errno != 0 ? errno : EIO));
  }
}

}  // namespace

RinexCalendar toRinexCalendar(const hal::GpsTime& t) {
  const std::uint64_t ns = t.tow_ns % hal::kNanosecondsPerWeek;
  std::int64_t days = static_cast<std::int64_t>(t.week) * 7 +
                      static_cast<std::int64_t>(ns / kNsPerDay) + kGpsEpochDayOfYear;
  const std::uint64_t in_day = ns % kNsPerDay;
  RinexCalendar c;
  c.year = 1980;
  for (int guard = 0; guard < 2000 && days >= daysInYear(c.year); ++guard) {
    days -= daysInYear(c.year);
    ++c.year;
  }
  c.month = 1;
  for (int guard = 0; guard < 12 && days >= daysInMonth(c.year, c.month); ++guard) {
    days -= daysInMonth(c.year, c.month);
    ++c.month;
  }
  c.day = static_cast<int>(days) + 1;
  c.hour = static_cast<int>(in_day / 3600000000000ULL);
  c.minute = static_cast<int>(in_day / 60000000000ULL % 60);
  c.ns = in_day % 60000000000ULL;
  return c;
}

bool fromRinexCalendar(const RinexCalendar& c, hal::GpsTime* t) {
  if (c.year < 1980 || c.year > 3300 || c.month < 1 || c.month > 12 || c.day < 1 ||
      c.day > daysInMonth(c.year, c.month) || c.hour < 0 || c.hour > 23 || c.minute < 0 ||
      c.minute > 59 || c.ns >= 60000000000ULL) {
    return false;
  }
  std::int64_t days = c.day - 1 - kGpsEpochDayOfYear;
  for (int y = 1980; y < c.year; ++y) {
    days += daysInYear(y);
  }
  for (int m = 1; m < c.month; ++m) {
    days += daysInMonth(c.year, m);
  }
  if (days < 0 || days / 7 > 65535) {
    return false;
  }
  t->week = static_cast<std::uint16_t>(days / 7);
  t->tow_ns = static_cast<std::uint64_t>(days % 7) * kNsPerDay +
              static_cast<std::uint64_t>(c.hour) * 3600000000000ULL +
              static_cast<std::uint64_t>(c.minute) * 60000000000ULL + c.ns;
  return true;
}

int rinexLli(std::uint8_t s) {
  return ((s & hal::kAntennaLostLock) != 0 ? 1 : 0) | ((s & hal::kAntennaHalfCycle) != 0 ? 2 : 0);
}

std::uint8_t statusOfLli(int lli) {
  return static_cast<std::uint8_t>(hal::kAntennaTracking |
                                   ((lli & 1) != 0 ? hal::kAntennaLostLock : 0) |
                                   ((lli & 2) != 0 ? hal::kAntennaHalfCycle : 0));
}

RinexWriter::RinexWriter(const std::string& dir) : dir_(dir) {}

void RinexWriter::navigation(const hal::Navigation& n) {
  if (!obs_header_) {
    approx_ = n.position_m;  // the header's approximate position: the first fix
  }
}

void RinexWriter::writeObsHeaders(const hal::Measurement& first) {
  const RinexCalendar c = toRinexCalendar(first.time);
  const std::string date = printf_("%04d%02d%02d %02d%02d%02d GPS", c.year, c.month, c.day, c.hour,
                                   c.minute, static_cast<int>(c.ns / 1000000000ULL));
  for (std::size_t a = 0; a < hal::kAntennas; ++a) {
    const std::string path = dir_ + "/antenna" + std::to_string(a) + ".rnx";
    errno = 0;
    obs_[a].open(path);
    check(obs_[a], path);
    std::ostream& o = obs_[a];
    o << header(printf_("%9.2f%11s%-20s%-20s", 3.04, "", "OBSERVATION DATA", "G: GPS"),
                "RINEX VERSION / TYPE");
    o << header(printf_("%-20s%-20s%-20s", "gpsatt-sim", "gpsatt", date.c_str()),
                "PGM / RUN BY / DATE");
    o << header("simulated: antenna " + std::to_string(a) + " of the array (0 the master)",
                "COMMENT");
    o << header("L1C is minus the MEASUREMENT format 2 phase (docs/rinex.md)", "COMMENT");
    o << header("GPSATT ANT" + std::to_string(a), "MARKER NAME");
    o << header("SPACEBORNE", "MARKER TYPE");
    o << header(printf_("%-20s%-40s", "gpsatt", "gpsatt"), "OBSERVER / AGENCY");
    o << header(printf_("%-20s%-20s%-20s", "0", "GPSATT-SIM", "format 2"), "REC # / TYPE / VERS");
    o << header(printf_("%-20s%-20s", std::to_string(a).c_str(), "GPSATT-SIM"), "ANT # / TYPE");
    o << header(printf_("%14.4f%14.4f%14.4f", approx_[0], approx_[1], approx_[2]),
                "APPROX POSITION XYZ");
    o << header(printf_("%14.4f%14.4f%14.4f", 0.0, 0.0, 0.0), "ANTENNA: DELTA H/E/N");
    o << header("G    3 C1C L1C S1C", "SYS / # / OBS TYPES");
    o << header("DBHZ", "SIGNAL STRENGTH UNIT");
    o << header(printf_("%6d%6d%6d%6d%6d%5llu.%07llu     GPS", c.year, c.month, c.day, c.hour,
                        c.minute, static_cast<unsigned long long>(c.ns / 1000000000ULL),
                        static_cast<unsigned long long>((c.ns % 1000000000ULL) / 100ULL)),
                "TIME OF FIRST OBS");
    o << header("G L1C  0.00000", "SYS / PHASE SHIFT");
    o << header("", "END OF HEADER");
    check(o, path);
  }
  obs_header_ = true;
}

void RinexWriter::measurement(const hal::Measurement& m) {
  if (m.format != hal::kFormatRawPhase) {
    throw std::runtime_error(
        "RINEX needs MEASUREMENT format 2 ([receiver] format = 2), got format " +
        std::to_string(m.format));
  }
  if (!obs_header_) {
    writeObsHeaders(m);
  }
  const std::string when = epochText(m.time);
  for (std::size_t a = 0; a < hal::kAntennas; ++a) {
    std::string lines;
    int n = 0;
    for (std::size_t i = 0; i < m.n_channels && i < hal::kMaxChannels; ++i) {
      const hal::MeasurementChannel& ch = m.channels[i];
      if ((ch.antenna_status[a] & hal::kAntennaTracking) == 0) {
        continue;  // the antenna does not track it: no record
      }
      ++n;
      const int lli = rinexLli(ch.antenna_status[a]);
      // C/N0 as the signal strength indicator 1..9 (RINEX: dBHz / 6).
      const int ssi = std::max(1, std::min(9, static_cast<int>(ch.cn0_dbhz[a] / 6.0)));
      const std::string code = ch.pseudorange_m[a] == 0.0
                                   ? std::string(16, ' ')
                                   : printf_("%14.3f  ", ch.pseudorange_m[a]);
      lines += printf_("G%02d", ch.prn) + code +
               printf_("%14.3f%c%d", -ch.phase_cycles[a],
                       lli == 0 ? ' ' : static_cast<char>('0' + lli), ssi) +
               printf_("%14.3f", ch.cn0_dbhz[a]) + "\n";
    }
    obs_[a] << "> " << when << "  0" << printf_("%3d", n) << "\n" << lines;
  }
  ++epochs_;
}

void RinexWriter::ephemeris(const hal::Ephemeris& e) {
  const std::string path = dir_ + "/nav.rnx";
  if (!nav_header_) {
    errno = 0;
    nav_.open(path);
    check(nav_, path);
    nav_ << header(printf_("%9.2f%11s%-20s%-20s", 3.04, "", "N: GNSS NAV DATA", "G: GPS"),
                   "RINEX VERSION / TYPE");
    nav_ << header(printf_("%-20s%-20s%-20s", "gpsatt-sim", "gpsatt", "simulated GPS"),
                   "PGM / RUN BY / DATE");
    nav_ << header("the simulator's broadcast sets; clock terms 0", "COMMENT");
    nav_ << header("", "END OF HEADER");
    nav_header_ = true;
  }
  hal::GpsTime toe;
  toe.week = e.toe_week;
  toe.tow_ns = static_cast<std::uint64_t>(std::llround(e.toe_s * 1e9));
  const RinexCalendar c = toRinexCalendar(toe);
  // The transmission time in seconds of the toe's week (RINEX: may leave
  // [0, 604800) to refer to that week).
  const double ttm = static_cast<double>(e.time.tow_ns) * 1e-9 +
                     (static_cast<double>(e.time.week) - e.toe_week) * 604800.0;
  auto row = [](double a, double b, double c2, double d) {
    return printf_("    %19.12E%19.12E%19.12E%19.12E\n", a, b, c2, d);
  };
  nav_ << printf_("G%02d %04d %02d %02d %02d %02d %02d", e.prn, c.year, c.month, c.day, c.hour,
                  c.minute, static_cast<int>(c.ns / 1000000000ULL))
       << printf_("%19.12E%19.12E%19.12E\n", 0.0, 0.0, 0.0) << row(e.iode, e.crs, e.delta_n, e.m0)
       << row(e.cuc, e.e, e.cus, e.sqrt_a) << row(e.toe_s, e.cic, e.omega0, e.cis)
       << row(e.i0, e.crc, e.omega, e.omega_dot) << row(e.idot, 0.0, e.toe_week, 0.0)
       << row(2.0, e.health, 0.0, e.iode) << row(ttm, 4.0, 0.0, 0.0);
  check(nav_, path);
}

void RinexWriter::finish() {
  for (std::size_t a = 0; a < hal::kAntennas; ++a) {
    if (obs_[a].is_open()) {
      obs_[a].flush();
      check(obs_[a], dir_ + "/antenna" + std::to_string(a) + ".rnx");
    }
  }
  if (nav_.is_open()) {
    nav_.flush();
    check(nav_, dir_ + "/nav.rnx");
  }
}

}  // namespace gpsatt::sim
