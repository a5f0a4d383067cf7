// The packet stream from RINEX (tools/rinex/rinex_reader.hpp): what the
// simulator's packet writer sends, epoch by epoch.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>

#include <Eigen/Dense>

#include "hal/codec.hpp"
#include "sim/rinex.hpp"
#include "tools/rinex/rinex_reader.hpp"

namespace gpsatt::rinex {

namespace {

constexpr double kC = 2.99792458e8;               // m/s
constexpr double kMu = 3.986005e14;               // m^3/s^2, IS-GPS-200
constexpr double kOmegaE = 7.2921151467e-5;       // rad/s, IS-GPS-200
constexpr double kRelativity = -4.442807633e-10;  // s/m^0.5, IS-GPS-200 F

double seconds(const hal::GpsTime& t) {
  return static_cast<double>(t.week) * 604800.0 + static_cast<double>(t.tow_ns) * 1e-9;
}
bool notAfter(const hal::GpsTime& a, const hal::GpsTime& b) {
  return a.week < b.week || (a.week == b.week && a.tow_ns <= b.tow_ns);
}

// The broadcast set's ECEF position at GPS time t_s (s since week 0),
// IS-GPS-200 Table 20-IV: our own evaluation, for the navigation fix only.
Eigen::Vector3d satellitePosition(const hal::Ephemeris& e, double t_s, double* ek_out) {
  const double a = e.sqrt_a * e.sqrt_a;
  const double tk = t_s - (e.toe_week * 604800.0 + e.toe_s);
  const double mk = e.m0 + (std::sqrt(kMu / (a * a * a)) + e.delta_n) * tk;
  double ek = mk;
  for (int i = 0; i < 30; ++i) {
    const double step = (ek - e.e * std::sin(ek) - mk) / (1.0 - e.e * std::cos(ek));
    ek -= step;
    if (std::fabs(step) < 1e-14) {
      break;
    }
  }
  *ek_out = ek;
  const double v = std::atan2(std::sqrt(1.0 - e.e * e.e) * std::sin(ek), std::cos(ek) - e.e);
  const double phi = v + e.omega;
  const double s2 = std::sin(2.0 * phi), c2 = std::cos(2.0 * phi);
  const double u = phi + e.cus * s2 + e.cuc * c2;
  const double r = a * (1.0 - e.e * std::cos(ek)) + e.crs * s2 + e.crc * c2;
  const double inc = e.i0 + e.idot * tk + e.cis * s2 + e.cic * c2;
  const double node = e.omega0 + (e.omega_dot - kOmegaE) * tk - kOmegaE * e.toe_s;
  const double x = r * std::cos(u), y = r * std::sin(u);
  return {x * std::cos(node) - y * std::cos(inc) * std::sin(node),
          x * std::sin(node) + y * std::cos(inc) * std::cos(node), y * std::sin(inc)};
}

struct Fix {
  bool ok = false;
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
};

// Single-point position from one antenna's pseudoranges: light time,
// Earth rotation during it, a receiver clock; no atmosphere (docs/rinex.md).
Fix pointPosition(const std::vector<std::pair<const NavRecord*, double>>& obs, double t_s) {
  Fix f;
  if (obs.size() < 4) {
    return f;
  }
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  for (int it = 0; it < 12; ++it) {
    Eigen::MatrixXd h(obs.size(), 4);
    Eigen::VectorXd dz(obs.size());
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const NavRecord& nr = *obs[i].first;
      const double tau = (obs[i].second - x(3)) / kC;
      double ek = 0.0;
      const Eigen::Vector3d s = satellitePosition(nr.eph, t_s - tau, &ek);
      // The satellite clock (IS-GPS-200 20.3.3.3.3.1: polynomial, relativity, TGD for L1).
      const double dt = t_s - tau - nr.toc_s;
      const double clock = nr.af[0] + nr.af[1] * dt + nr.af[2] * dt * dt +
                           kRelativity * nr.eph.e * nr.eph.sqrt_a * std::sin(ek) - nr.tgd_s;
      const double th = kOmegaE * tau;  // ECEF at transmission -> at reception
      const Eigen::Vector3d sr(std::cos(th) * s.x() + std::sin(th) * s.y(),
                               -std::sin(th) * s.x() + std::cos(th) * s.y(), s.z());
      const Eigen::Vector3d d = sr - x.head<3>();
      const double rho = d.norm();
      h.row(static_cast<Eigen::Index>(i)) << -d.x() / rho, -d.y() / rho, -d.z() / rho, 1.0;
      dz(static_cast<Eigen::Index>(i)) = obs[i].second + kC * clock - (rho + x(3));
    }
    const Eigen::Vector4d dx = h.colPivHouseholderQr().solve(dz);
    x += dx;
    if (dx.head<3>().norm() < 1e-6) {
      break;
    }
  }
  f.ok = x.head<3>().norm() > 6.0e6 && x.head<3>().norm() < 5.0e7;
  f.r = x.head<3>();
  return f;
}

class Encoder {
 public:
  explicit Encoder(std::vector<std::uint8_t>* out) : out_(out) {}
  template <typename P>
  void send(const P& p, hal::Apid apid, const std::string& file, int line) {
    std::uint8_t buf[hal::kMaxPacketBytes];
    std::uint16_t& seq = seq_[static_cast<int>(apid)];
    const hal::EncodeResult r = hal::encode(p, seq, buf, sizeof buf);
    if (!r.ok()) {
      throw RinexError(file, line,
                       std::string("the ICD refuses the ") + hal::apid_name(apid) +
                           " packet made from it: " + hal::hal_status_name(r.status));
    }
    seq = static_cast<std::uint16_t>((seq + 1) % 16384);
    out_->insert(out_->end(), buf, buf + r.size);
    ++packets_;
  }
  std::uint64_t packets() const { return packets_; }

 private:
  std::vector<std::uint8_t>* out_;
  std::map<int, std::uint16_t> seq_;
  std::uint64_t packets_ = 0;
};

// Per antenna and PRN: the tracking history the packets carry and RINEX does not.
struct Track {
  std::int64_t last_epoch = -2;  // the receiver epoch it was last seen at
  double first_s = 0.0;
  std::uint8_t slips = 0;
};

}  // namespace

std::vector<std::uint8_t> buildStream(const std::array<std::string, hal::kAntennas>& obs_paths,
                                      const std::string& nav_path, const StreamOptions& opt,
                                      StreamStats* stats) {
  std::array<std::vector<ObsEpoch>, hal::kAntennas> obs;
  for (std::size_t a = 0; a < hal::kAntennas; ++a) {
    obs[a] = readObservations(obs_paths[a]);
  }
  std::vector<NavRecord> nav = readNavigation(nav_path);
  std::stable_sort(nav.begin(), nav.end(), [](const NavRecord& x, const NavRecord& y) {
    return seconds(x.eph.time) < seconds(y.eph.time);
  });
  // The receiver's epochs: every time any antenna's file has.
  std::map<std::pair<int, std::uint64_t>, std::array<const ObsEpoch*, hal::kAntennas>> epochs;
  for (std::size_t a = 0; a < hal::kAntennas; ++a) {
    for (const ObsEpoch& e : obs[a]) {
      epochs[{e.time.week, e.time.tow_ns}][a] = &e;
    }
  }
  std::vector<std::uint8_t> out;
  Encoder enc(&out);
  StreamStats st;
  std::size_t next_nav = 0;
  std::map<int, const NavRecord*> current;  // PRN -> the latest set received
  std::array<std::map<int, Track>, hal::kAntennas> track;
  std::uint64_t k = 0;
  for (const auto& [key, per] : epochs) {
    hal::GpsTime now;
    now.week = static_cast<std::uint16_t>(key.first);
    now.tow_ns = key.second;
    const double t_s = seconds(now);
    std::size_t lead = 0;  // the file that names this epoch in errors
    while (per[lead] == nullptr) {
      ++lead;
    }
    const std::string& lead_file = obs_paths[lead];
    const int lead_line = per[lead]->line;
    if (k == 0) {
      hal::Telecommand tc;
      tc.time = now;
      tc.opcode = hal::Opcode::SetInertialEpoch;
      tc.epoch = now;
      enc.send(tc, hal::Apid::Telecommand, lead_file, lead_line);
      tc.epoch = hal::GpsTime{};
      if (opt.calibration_mode >= 0) {
        tc.opcode = hal::Opcode::SetCalibrationMode;
        tc.arg = static_cast<std::uint8_t>(opt.calibration_mode);
        enc.send(tc, hal::Apid::Telecommand, lead_file, lead_line);
      }
      if (opt.hidden_units >= 0) {
        tc.opcode = hal::Opcode::SetHiddenUnits;
        tc.arg = static_cast<std::uint8_t>(opt.hidden_units);
        enc.send(tc, hal::Apid::Telecommand, lead_file, lead_line);
      }
    }
    for (; next_nav < nav.size() && notAfter(nav[next_nav].eph.time, now); ++next_nav) {
      enc.send(nav[next_nav].eph, hal::Apid::Ephemeris, nav_path, nav[next_nav].line);
      current[nav[next_nav].eph.prn] = &nav[next_nav];
      ++st.ephemerides;
    }
    // The channels: antenna 0's satellites in its order, then the others'.
    std::vector<int> prns;
    for (std::size_t a = 0; a < hal::kAntennas; ++a) {
      if (per[a] == nullptr) {
        continue;
      }
      for (const ObsRecord& r : per[a]->sats) {
        if (r.phase_cycles != 0.0 && std::find(prns.begin(), prns.end(), r.prn) == prns.end()) {
          prns.push_back(r.prn);
        }
      }
    }
    if (prns.size() > hal::kMaxChannels) {
      throw RinexError(lead_file, lead_line,
                       std::to_string(prns.size()) +
                           " GPS satellites with L1C at this epoch: the ICD has " +
                           std::to_string(hal::kMaxChannels) + " channels");
    }
    hal::Measurement m;
    m.time = now;
    m.format = hal::kFormatRawPhase;
    m.n_channels = static_cast<std::uint8_t>(prns.size());
    std::vector<std::pair<const NavRecord*, double>> ranges;
    for (std::size_t c = 0; c < prns.size(); ++c) {
      hal::MeasurementChannel& ch = m.channels[c];
      ch.prn = static_cast<std::uint8_t>(prns[c]);
      for (std::size_t a = 0; a < hal::kAntennas; ++a) {
        const ObsRecord* r = nullptr;
        if (per[a] != nullptr) {
          for (const ObsRecord& x : per[a]->sats) {
            r = x.prn == prns[c] && x.phase_cycles != 0.0 ? &x : r;
          }
        }
        if (r == nullptr) {
          continue;  // antenna a does not track it: status 0, fields 0
        }
        Track& tr = track[a][prns[c]];
        if (tr.last_epoch + 1 != static_cast<std::int64_t>(k)) {  // (re)acquired
          tr.first_s = t_s;
          tr.slips = 0;
        }
        tr.last_epoch = static_cast<std::int64_t>(k);
        if ((r->lli & 1) != 0) {
          tr.slips = static_cast<std::uint8_t>(tr.slips + 1U);
        }
        ch.antenna_status[a] = sim::statusOfLli(r->lli);
        ch.antenna_slips[a] = tr.slips;
        ch.lock_time_s[a] =
            static_cast<std::uint16_t>(std::min(65535.0, std::floor(t_s - tr.first_s + 1e-9)));
        ch.cn0_dbhz[a] = r->snr_dbhz;
        ch.phase_cycles[a] = -r->phase_cycles;  // RINEX's sign is the range's (sim/rinex.hpp)
        const bool in_range =
            r->pseudorange_m >= hal::kMinPseudorangeM && r->pseudorange_m <= hal::kMaxPseudorangeM;
        ch.pseudorange_m[a] = in_range ? r->pseudorange_m : 0.0;
        if (a == lead && in_range && current.count(prns[c]) != 0) {
          ranges.emplace_back(current[prns[c]], r->pseudorange_m);
        }
      }
    }
    hal::Navigation n;
    n.time = now;
    const Fix f = pointPosition(ranges, t_s);
    if (f.ok) {
      n.valid = hal::kNavPositionValid;  // no velocity: RINEX has no Doppler here
      for (int i = 0; i < 3; ++i) {
        n.position_m[static_cast<std::size_t>(i)] = f.r(i);
      }
      ++st.navigation_fixes;
    }
    enc.send(n, hal::Apid::Navigation, lead_file, lead_line);
    enc.send(m, hal::Apid::Measurement, lead_file, lead_line);
    ++k;
  }
  st.epochs = k;
  st.packets = enc.packets();
  if (stats != nullptr) {
    *stats = st;
  }
  return out;
}

}  // namespace gpsatt::rinex
