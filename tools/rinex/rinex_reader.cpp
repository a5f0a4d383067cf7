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
    at_ = line_;
    return true;
  }
  int line() const { return line_; }
  [[noreturn]] void fail(const std::string& what) const { throw RinexError(path_, at_, what); }
  [[noreturn]] void failAt(int line, const std::string& what) const {
    throw RinexError(path_, line, what);
  }
  // A number in columns [from, from + n) of line `line` (-1: the last read);
  // `what` names it in the error.
  double number(const std::string& s, std::size_t from, std::size_t n, const char* what,
                int line = -1) const {
    at_ = line < 0 ? line_ : line;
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
  int integer(const std::string& s, std::size_t from, std::size_t n, const char* what,
              int line = -1) const {
    const double v = number(s, from, n, what, line);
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
  mutable int at_ = 0;  // the line an error names
};

// RINEX 2's two-digit year (RINEX 2.11 section 6.5: 80..99 are 19xx).
int fullYear(int yy) {
  return yy < 80 ? 2000 + yy : 1900 + yy;
}

// The header up to END OF HEADER; checks the version and the file type.
// Calls on(label, line) for each record.
template <typename F>
double readHeader(Lines& in, char type, F on) {
  std::string s;
  if (!in.next(&s)) {
    in.fail("empty file");
  }
  if (field(s, 61, 20).rfind("RINEX VERSION / TYPE", 0) != 0) {
    in.fail("the first line is not RINEX VERSION / TYPE");
  }
  const double version = in.number(s, 1, 9, "the RINEX version");
  if (version < 2.0 || version >= 4.0) {
    in.fail("RINEX version " + field(s, 1, 9).substr(field(s, 1, 9).find_first_not_of(' ')) +
            ": RINEX 2 and 3 are read");
  }
  const char t = field(s, 21, 1).empty() ? ' ' : s[20];
  if (t != type) {
    in.fail(std::string("file type '") + t + "', expected '" + type +
            (type == 'O' ? "' (observation data)" : "' (navigation data)"));
  }
  const char sys = field(s, 41, 1).empty() ? ' ' : s[40];
  // RINEX 2: a blank system is GPS; a RINEX 2 navigation file is GPS's.
  if (sys != 'G' && sys != 'M' && !(version < 3.0 && (sys == ' ' || type == 'N'))) {
    in.fail(std::string("satellite system '") + sys + "': GPS ('G') or mixed ('M') expected");
  }
  for (;;) {
    if (!in.next(&s)) {
      in.fail("the file ends before END OF HEADER");
    }
    const std::string label = field(s, 61, 20);
    if (label.rfind("END OF HEADER", 0) == 0) {
      return version;
    }
    on(label, s);
  }
}

}  // namespace

std::vector<ObsEpoch> readObservations(const std::string& path) {
  Lines in(path);
  std::vector<std::string> types;
  int expected = -1;
  const double version = readHeader(in, 'O', [&](const std::string& label, const std::string& s) {
    if (label.rfind("# / TYPES OF OBSERV", 0) == 0) {  // RINEX 2: 9 types a line
      if (!blank(field(s, 1, 6))) {
        expected = in.integer(s, 1, 6, "the number of observation types");
        types.clear();
      }
      for (std::size_t i = 0; i < 9 && static_cast<int>(types.size()) < expected; ++i) {
        types.push_back(field(s, 11 + 6 * i, 2));
      }
      return;
    }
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
  const bool v2 = version < 3.0;
  // RINEX 3's L1C, C1C, S1C; RINEX 2's L1, C1, S1.
  const char* const names[3] = {v2 ? "L1" : "L1C", v2 ? "C1" : "C1C", v2 ? "S1" : "S1C"};
  int idx[3] = {-1, -1, -1};
  for (std::size_t i = 0; i < types.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (types[i] == names[k]) {
        idx[k] = static_cast<int>(i);
      }
    }
  }
  if (idx[0] < 0) {
    throw RinexError(path, in.line(),
                     v2 ? "no L1 observation in # / TYPES OF OBSERV"
                        : "no GPS L1C observation in SYS / # / OBS TYPES");
  }
  const int lines_per_sat = v2 ? (static_cast<int>(types.size()) + 4) / 5 : 1;
  std::vector<ObsEpoch> epochs;
  std::string s;
  while (in.next(&s)) {
    if (blank(s)) {
      continue;
    }
    if (!v2 && s[0] != '>') {
      in.fail("an epoch record ('>') expected, got '" + s.substr(0, 20) + "'");
    }
    // RINEX 3: '>' yyyy mm dd hh mm ss  f nnn; RINEX 2: yy mm dd hh mm ss  f nnn and the
    // satellites from column 33, 12 a line.
    const int epoch_line = in.line();
    const int flag = in.integer(s, v2 ? 29 : 32, 1, "the epoch flag");
    const int n = in.integer(s, v2 ? 30 : 33, 3, "the number of satellites");
    if (n < 0) {
      in.fail("a negative number of satellites");
    }
    std::vector<std::string> sat_ids;
    if (v2 && flag <= 1) {
      std::string list = s;
      for (int i = 0; i < n; ++i) {
        if (i > 0 && i % 12 == 0 && !in.next(&list)) {
          in.fail("the file ends inside the epoch's satellite list");
        }
        sat_ids.push_back(field(list, 33 + 3 * static_cast<std::size_t>(i % 12), 3));
      }
    }
    if (flag >= 2 && flag <= 6) {  // events and cycle-slip records: their lines are skipped
      const int skip = flag == 6 && v2 ? n * lines_per_sat + (n - 1) / 12 : n;
      for (int i = 0; i < skip; ++i) {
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
    ep.line = epoch_line;
    if (v2) {
      ep.time = in.time(fullYear(in.integer(s, 2, 2, "the year")), in.integer(s, 5, 2, "the month"),
                        in.integer(s, 8, 2, "the day"), in.integer(s, 11, 2, "the hour"),
                        in.integer(s, 14, 2, "the minute"), in.number(s, 16, 11, "the seconds"));
    } else {
      ep.time = in.time(in.integer(s, 3, 4, "the year"), in.integer(s, 8, 2, "the month"),
                        in.integer(s, 11, 2, "the day"), in.integer(s, 14, 2, "the hour"),
                        in.integer(s, 17, 2, "the minute"), in.number(s, 19, 11, "the seconds"));
    }
    if (!epochs.empty()) {
      const hal::GpsTime& p = epochs.back().time;
      if (ep.time.week < p.week || (ep.time.week == p.week && ep.time.tow_ns <= p.tow_ns)) {
        in.fail("the epoch is not after the previous one");
      }
    }
    for (int i = 0; i < n; ++i) {
      // One satellite's record: RINEX 3 one line (its id in columns 1-3, the
      // fields from column 4); RINEX 2 lines_per_sat lines of 5 fields.
      std::vector<std::string> rec;
      for (int l = 0; l < lines_per_sat; ++l) {
        if (!in.next(&s)) {
          in.fail("the file ends inside the epoch (" + std::to_string(n) +
                  " satellites announced)");
        }
        if ((!v2 && (s.size() < 3 || s[0] == '>'))) {
          in.fail("a satellite record expected (" + std::to_string(n) + " announced)");
        }
        rec.push_back(s);
      }
      const int first = in.line() - lines_per_sat + 1;
      const std::string id = v2 ? sat_ids[static_cast<std::size_t>(i)] : rec[0].substr(0, 3);
      if (id[0] != 'G' && !(v2 && id[0] == ' ')) {
        continue;  // another system
      }
      ObsRecord r;
      r.line = first;
      r.prn = in.integer(id, 2, 2, "the PRN", v2 ? ep.line : first);
      if (r.prn < 1 || r.prn > 32) {
        in.fail("PRN G" + field(id, 2, 2) + " outside 1..32");
      }
      for (const ObsRecord& o : ep.sats) {
        if (o.prn == r.prn) {
          in.fail("G" + field(id, 2, 2) + " twice in one epoch");
        }
      }
      // Field k: its line and first column.
      auto where = [&](int k, int* line, std::size_t* col) {
        const int l = v2 ? k / 5 : 0;
        *line = first + l;
        *col = v2 ? 1 + 16 * static_cast<std::size_t>(k % 5) : 4 + 16 * static_cast<std::size_t>(k);
        return rec[static_cast<std::size_t>(l)];
      };
      auto value = [&](int k, const char* what) {
        int line = 0;
        std::size_t col = 0;
        if (k < 0) {
          return 0.0;
        }
        const std::string t = where(k, &line, &col);
        return blank(field(t, col, 14)) ? 0.0 : in.number(t, col, 14, what, line);
      };
      r.phase_cycles = value(idx[0], names[0]);
      r.pseudorange_m = value(idx[1], names[1]);
      r.snr_dbhz = value(idx[2], names[2]);
      int line = 0;
      std::size_t col = 0;
      const std::string phase_line = where(idx[0], &line, &col);
      const std::string lli = field(phase_line, col + 14, 1);
      if (!blank(lli)) {
        if (lli[0] < '0' || lli[0] > '7') {
          in.failAt(line,
                    std::string(names[0]) + "'s loss-of-lock indicator '" + lli + "' is not 0..7");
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
  const bool v2 = readHeader(in, 'N', [](const std::string&, const std::string&) {}) < 3.0;
  // RINEX 2 (GPS only): the PRN in columns 1-2, the date from column 4, the
  // numbers from column 23, the orbit lines' from column 4; RINEX 3: the
  // system letter and PRN in 1-3, the numbers from 24 and 5.
  const std::size_t num0 = v2 ? 23 : 24;
  const std::size_t orbit0 = v2 ? 4 : 5;
  auto orbitLine = [&](const std::string& t) {
    return v2 ? t.size() >= 4 && blank(field(t, 1, 3)) : !t.empty() && t[0] == ' ';
  };
  std::vector<NavRecord> out;
  std::string s;
  bool have = in.next(&s);
  while (have) {
    if (blank(s)) {
      have = in.next(&s);
      continue;
    }
    if (orbitLine(s) || (!v2 && s[0] == ' ')) {
      in.fail(v2 ? "a satellite record (PRN in columns 1-2) expected"
                 : "a satellite record (system letter and PRN in columns 1-3) expected");
    }
    if (!v2 && s[0] != 'G') {  // another system's record: skip its continuation lines
      while ((have = in.next(&s)) && orbitLine(s)) {
      }
      continue;
    }
    NavRecord r;
    r.line = in.line();
    hal::Ephemeris& e = r.eph;
    const int prn = in.integer(s, v2 ? 1 : 2, 2, "the PRN");
    if (prn < 1 || prn > 32) {
      in.fail("PRN G" + field(s, v2 ? 1 : 2, 2) + " outside 1..32");
    }
    e.prn = static_cast<std::uint8_t>(prn);
    hal::GpsTime toc;
    if (v2) {
      toc = in.time(
          fullYear(in.integer(s, 4, 2, "the year of toc")), in.integer(s, 7, 2, "the month of toc"),
          in.integer(s, 10, 2, "the day of toc"), in.integer(s, 13, 2, "the hour of toc"),
          in.integer(s, 16, 2, "the minute of toc"), in.number(s, 18, 5, "the second of toc"));
    } else {
      toc = in.time(
          in.integer(s, 5, 4, "the year of toc"), in.integer(s, 10, 2, "the month of toc"),
          in.integer(s, 13, 2, "the day of toc"), in.integer(s, 16, 2, "the hour of toc"),
          in.integer(s, 19, 2, "the minute of toc"), in.number(s, 22, 2, "the second of toc"));
    }
    // The clock terms: kept for the reader's own fix; the HAL's EPHEMERIS
    // has none (the simulator's clocks are perfect).
    r.toc_s = toc.week * 604800.0 + static_cast<double>(toc.tow_ns) * 1e-9;
    r.af = {in.number(s, num0, 19, "af0"), in.number(s, num0 + 19, 19, "af1"),
            in.number(s, num0 + 38, 19, "af2")};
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
      if (!in.next(&s) || !orbitLine(s)) {
        in.fail(std::string("broadcast orbit line ") + std::to_string(k + 1) + " of G" +
                (prn < 10 ? "0" : "") + std::to_string(prn) + " missing");
      }
      for (int j = 0; j < 4; ++j) {
        const bool optional = k == 6 && j > 0;  // fit interval and spares may be left out
        if (optional && blank(field(s, orbit0 + 19 * static_cast<std::size_t>(j), 19))) {
          continue;
        }
        o[k][j] = in.number(s, orbit0 + 19 * static_cast<std::size_t>(j), 19, kNames[k][j]);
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
    r.tgd_s = o[5][2];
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
