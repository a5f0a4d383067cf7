#include "tools/rinex/rinex_reader.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "sim/rinex.hpp"

namespace gpsatt::rinex {

namespace {

// Columns [from, from + n) of a line (1-based from, as RINEX counts), blank
// past its end.
std::string field(const std::string& s, std::size_t from, std::size_t n) {
  if (s.size() < from) {
    return std::string();
  }
  return s.substr(from - 1, n);
}

bool blank(const std::string& s) {
  return s.find_first_not_of(' ') == std::string::npos;
}

class Lines {
 public:
  explicit Lines(const std::string& path) : path_(path), in_(path) {
    if (!in_) {
      throw RinexError(path, 0, "cannot open the file");
    }
  }
  bool next(std::string* s) {
    if (!std::getline(in_, *s)) {
      return false;
    }
    if (!s->empty() && s->back() == '\r') {
      s->pop_back();
    }
    ++line_;
    return true;
  }
  int line() const { return line_; }
  [[noreturn]] void fail(const std::string& what) const { throw RinexError(path_, line_, what); }
  // A number in columns [from, from + n); `what` names it in the error.
  double number(const std::string& s, std::size_t from, std::size_t n, const char* what) const {
    std::string f = field(s, from, n);
    for (char& c : f) {
      if (c == 'D' || c == 'd') {
        c = 'E';  // Fortran's D exponent
      }
    }
    const std::size_t a = f.find_first_not_of(' ');
    if (a == std::string::npos) {
      fail(std::string("missing ") + what + " (columns " + std::to_string(from) + "-" +
           std::to_string(from + n - 1) + ")");
    }
    const std::string t = f.substr(a, f.find_last_not_of(' ') - a + 1);
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (end != t.c_str() + t.size() || !std::isfinite(v)) {
      fail(std::string("not a number for ") + what + ": '" + t + "' (columns " +
           std::to_string(from) + "-" + std::to_string(from + n - 1) + ")");
    }
    return v;
  }
  int integer(const std::string& s, std::size_t from, std::size_t n, const char* what) const {
    const double v = number(s, from, n, what);
    if (v != std::floor(v) || std::fabs(v) > 1e9) {
      fail(std::string("not an integer for ") + what);
    }
    return static_cast<int>(v);
  }
  hal::GpsTime time(int y, int mo, int d, int h, int mi, double sec) const {
    sim::RinexCalendar c;
    c.year = y;
    c.month = mo;
    c.day = d;
    c.hour = h;
    c.minute = mi;
    hal::GpsTime t;
    if (!(sec >= 0.0 && sec < 60.0) || !(c.ns = static_cast<std::uint64_t>(std::llround(sec * 1e9)),
                                         sim::fromRinexCalendar(c, &t))) {
      fail("not a GPS date and time: " + std::to_string(y) + "-" + std::to_string(mo) + "-" +
           std::to_string(d) + " " + std::to_string(h) + ":" + std::to_string(mi) + ":" +
           std::to_string(sec));
    }
    return t;
  }

 private:
  std::string path_;
  std::ifstream in_;
  int line_ = 0;
};

// The header up to END OF HEADER; checks the version and the file type.
// Calls on(label, line) for each record.
template <typename F>
void readHeader(Lines& in, char type, F on) {
  std::string s;
  if (!in.next(&s)) {
    in.fail("empty file");
  }
  if (field(s, 61, 20).rfind("RINEX VERSION / TYPE", 0) != 0) {
    in.fail("the first line is not RINEX VERSION / TYPE");
  }
  const double version = in.number(s, 1, 9, "the RINEX version");
  if (version < 3.0 || version >= 4.0) {
    in.fail("RINEX version " + field(s, 1, 9).substr(field(s, 1, 9).find_first_not_of(' ')) +
            ": only RINEX 3 is read");
  }
  const char t = field(s, 21, 1).empty() ? ' ' : s[20];
  if (t != type) {
    in.fail(std::string("file type '") + t + "', expected '" + type +
            (type == 'O' ? "' (observation data)" : "' (navigation data)"));
  }
  const char sys = field(s, 41, 1).empty() ? ' ' : s[40];
  if (sys != 'G' && sys != 'M') {
    in.fail(std::string("satellite system '") + sys + "': GPS ('G') or mixed ('M') expected");
  }
  for (;;) {
    if (!in.next(&s)) {
      in.fail("the file ends before END OF HEADER");
    }
    const std::string label = field(s, 61, 20);
    if (label.rfind("END OF HEADER", 0) == 0) {
      return;
    }
    on(label, s);
  }
}

}  // namespace

std::vector<ObsEpoch> readObservations(const std::string& path) {
  Lines in(path);
  std::vector<std::string> types;
  int expected = -1;
  readHeader(in, 'O', [&](const std::string& label, const std::string& s) {
    if (label.rfind("SYS / # / OBS TYPES", 0) != 0) {
      return;
    }
    if (s[0] == 'G') {
      expected = in.integer(s, 4, 3, "the number of GPS observation types");
      types.clear();
    } else if (s[0] != ' ' || expected < 0 || static_cast<int>(types.size()) >= expected) {
      expected = s[0] == ' ' ? expected : -2;  // another system's list
      return;
    }
    for (std::size_t i = 0; i < 13 && static_cast<int>(types.size()) < expected; ++i) {
      const std::string t = field(s, 8 + 4 * i, 3);
      if (blank(t)) {
        in.fail("SYS / # / OBS TYPES lists fewer GPS types than its count");
      }
      types.push_back(t);
    }
  });
  int l1c = -1, c1c = -1, s1c = -1;
  for (std::size_t i = 0; i < types.size(); ++i) {
    const int k = static_cast<int>(i);
    if (types[i] == "L1C") {
      l1c = k;
    } else if (types[i] == "C1C") {
      c1c = k;
    } else if (types[i] == "S1C") {
      s1c = k;
    }
  }
  if (l1c < 0) {
    throw RinexError(path, in.line(), "no GPS L1C observation in SYS / # / OBS TYPES");
  }
  std::vector<ObsEpoch> epochs;
  std::string s;
  while (in.next(&s)) {
    if (blank(s)) {
      continue;
    }
    if (s[0] != '>') {
      in.fail("an epoch record ('>') expected, got '" + s.substr(0, 20) + "'");
    }
    const int flag = in.integer(s, 32, 1, "the epoch flag");
    const int n = in.integer(s, 33, 3, "the number of satellites");
    if (n < 0) {
      in.fail("a negative number of satellites");
    }
    if (flag >= 2 && flag <= 6) {  // events and cycle-slip records: their lines are skipped
      for (int i = 0; i < n; ++i) {
        if (!in.next(&s)) {
          in.fail("the file ends inside an event record");
        }
      }
      continue;
    }
    if (flag != 0 && flag != 1) {
      in.fail("epoch flag " + std::to_string(flag) + " (0..6 expected)");
    }
    ObsEpoch ep;
    ep.line = in.line();
    ep.time = in.time(in.integer(s, 3, 4, "the year"), in.integer(s, 8, 2, "the month"),
                      in.integer(s, 11, 2, "the day"), in.integer(s, 14, 2, "the hour"),
                      in.integer(s, 17, 2, "the minute"), in.number(s, 19, 11, "the seconds"));
    if (!epochs.empty()) {
      const hal::GpsTime& p = epochs.back().time;
      if (ep.time.week < p.week || (ep.time.week == p.week && ep.time.tow_ns <= p.tow_ns)) {
        in.fail("the epoch is not after the previous one");
      }
    }
    for (int i = 0; i < n; ++i) {
      if (!in.next(&s)) {
        in.fail("the file ends inside the epoch (" + std::to_string(n) + " satellites announced)");
      }
      if (s.size() < 3 || s[0] == '>') {
        in.fail("a satellite record expected (" + std::to_string(n) + " announced)");
      }
      if (s[0] != 'G') {
        continue;  // another system
      }
      ObsRecord r;
      r.line = in.line();
      r.prn = in.integer(s, 2, 2, "the PRN");
      if (r.prn < 1 || r.prn > 32) {
        in.fail("PRN G" + field(s, 2, 2) + " outside 1..32");
      }
      for (const ObsRecord& o : ep.sats) {
        if (o.prn == r.prn) {
          in.fail("G" + field(s, 2, 2) + " twice in one epoch");
        }
      }
      auto value = [&](int idx, const char* what) {
        if (idx < 0 || blank(field(s, 4 + 16 * static_cast<std::size_t>(idx), 14))) {
          return 0.0;
        }
        return in.number(s, 4 + 16 * static_cast<std::size_t>(idx), 14, what);
      };
      r.phase_cycles = value(l1c, "L1C");
      r.pseudorange_m = value(c1c, "C1C");
      r.snr_dbhz = value(s1c, "S1C");
      const std::string lli = field(s, 4 + 16 * static_cast<std::size_t>(l1c) + 14, 1);
      if (!blank(lli)) {
        if (lli[0] < '0' || lli[0] > '7') {
          in.fail("L1C's loss-of-lock indicator '" + lli + "' is not 0..7");
        }
        r.lli = (lli[0] - '0') & 3;
      }
      ep.sats.push_back(r);
    }
    epochs.push_back(ep);
  }
  return epochs;
}

std::vector<NavRecord> readNavigation(const std::string& path) {
  Lines in(path);
  readHeader(in, 'N', [](const std::string&, const std::string&) {});
  std::vector<NavRecord> out;
  std::string s;
  bool have = in.next(&s);
  while (have) {
    if (blank(s)) {
      have = in.next(&s);
      continue;
    }
    if (s[0] == ' ') {
      in.fail("a satellite record (system letter and PRN in columns 1-3) expected");
    }
    if (s[0] != 'G') {  // another system's record: skip its continuation lines
      while ((have = in.next(&s)) && !s.empty() && s[0] == ' ') {
      }
      continue;
    }
    NavRecord r;
    r.line = in.line();
    hal::Ephemeris& e = r.eph;
    const int prn = in.integer(s, 2, 2, "the PRN");
    if (prn < 1 || prn > 32) {
      in.fail("PRN G" + field(s, 2, 2) + " outside 1..32");
    }
    e.prn = static_cast<std::uint8_t>(prn);
    (void)in.time(in.integer(s, 5, 4, "the year of toc"), in.integer(s, 10, 2, "the month of toc"),
                  in.integer(s, 13, 2, "the day of toc"), in.integer(s, 16, 2, "the hour of toc"),
                  in.integer(s, 19, 2, "the minute of toc"),
                  in.number(s, 22, 2, "the second of toc"));
    // The clock terms are checked as numbers and dropped: the HAL's
    // EPHEMERIS has none (the simulator's clocks are perfect).
    (void)in.number(s, 24, 19, "af0");
    (void)in.number(s, 43, 19, "af1");
    (void)in.number(s, 62, 19, "af2");
    double o[7][4] = {};
    static const char* const kNames[7][4] = {
        {"IODE", "Crs", "Delta n", "M0"},
        {"Cuc", "e", "Cus", "sqrt(A)"},
        {"Toe", "Cic", "OMEGA0", "Cis"},
        {"i0", "Crc", "omega", "OMEGA DOT"},
        {"IDOT", "L2 codes", "GPS week", "L2 P flag"},
        {"SV accuracy", "SV health", "TGD", "IODC"},
        {"transmission time", "fit interval", "spare", "spare"}};
    for (int k = 0; k < 7; ++k) {
      if (!in.next(&s) || s.empty() || s[0] != ' ') {
        in.fail(std::string("broadcast orbit line ") + std::to_string(k + 1) + " of G" +
                (prn < 10 ? "0" : "") + std::to_string(prn) + " missing");
      }
      for (int j = 0; j < 4; ++j) {
        const bool optional = k == 6 && j > 0;  // fit interval and spares may be left out
        if (optional && blank(field(s, 5 + 19 * static_cast<std::size_t>(j), 19))) {
          continue;
        }
        o[k][j] = in.number(s, 5 + 19 * static_cast<std::size_t>(j), 19, kNames[k][j]);
      }
    }
    auto small = [&](double v, double max, const char* what) {
      if (v != std::floor(v) || v < 0.0 || v > max) {
        throw RinexError(path, r.line,
                         std::string(what) + " " + std::to_string(v) + " is not an integer in 0.." +
                             std::to_string(static_cast<int>(max)));
      }
      return static_cast<int>(v);
    };
    e.iode = static_cast<std::uint8_t>(small(o[0][0], 255, "IODE"));
    e.crs = o[0][1];
    e.delta_n = o[0][2];
    e.m0 = o[0][3];
    e.cuc = o[1][0];
    e.e = o[1][1];
    e.cus = o[1][2];
    e.sqrt_a = o[1][3];
    e.toe_s = o[2][0];
    e.cic = o[2][1];
    e.omega0 = o[2][2];
    e.cis = o[2][3];
    e.i0 = o[3][0];
    e.crc = o[3][1];
    e.omega = o[3][2];
    e.omega_dot = o[3][3];
    e.idot = o[4][0];
    e.toe_week = static_cast<std::uint16_t>(small(o[4][2], 65535, "GPS week"));
    e.health = static_cast<std::uint8_t>(small(o[5][1], 63, "SV health"));
    // The transmission time refers to the toe's week and may leave [0, 604800).
    double ttm = o[6][0];
    int week = e.toe_week;
    for (int g = 0; g < 4 && ttm < 0.0; ++g) {
      ttm += 604800.0;
      --week;
    }
    for (int g = 0; g < 4 && ttm >= 604800.0; ++g) {
      ttm -= 604800.0;
      ++week;
    }
    if (week < 0 || week > 65535 || ttm < 0.0 || ttm >= 604800.0) {
      throw RinexError(path, r.line, "transmission time outside GPS weeks 0..65535");
    }
    e.time.week = static_cast<std::uint16_t>(week);
    e.time.tow_ns = static_cast<std::uint64_t>(std::llround(ttm * 1e9));
    if (e.time.tow_ns >= hal::kNanosecondsPerWeek) {
      e.time.tow_ns = hal::kNanosecondsPerWeek - 1;
    }
    out.push_back(r);
    have = in.next(&s);
  }
  return out;
}

}  // namespace gpsatt::rinex
