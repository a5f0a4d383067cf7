#include "sim/truth_writer.hpp"

#include <charconv>

namespace gpsatt::sim {

const char* const kTruthHeader =
    "t_s,phase,prn,ref_x,ref_y,ref_z,body_x,body_y,body_z,qw,qx,qy,qz,sd1_cyc,sd2_cyc,sd3_cyc,"
    "mp1_cyc,mp2_cyc,mp3_cyc,user_x,user_y,user_z,gps_x,gps_y,gps_z";

std::string formatDouble(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

TruthWriter::TruthWriter(std::ostream& out) : out_(out) {
  out_ << kTruthHeader << '\n';
}

void TruthWriter::write(const EpochTruth& ep, const Eigen::Quaterniond& q) {
  const std::string head = formatDouble(ep.t) + (ep.calibration ? ",cal," : ",eval,");
  for (const auto& c : ep.channels) {
    std::string row = head + std::to_string(c.prn);
    auto add = [&row](double v) {
      row += ',';
      row += formatDouble(v);
    };
    for (int i = 0; i < 3; ++i)
      add(c.ref(i));
    for (int i = 0; i < 3; ++i)
      add(c.body(i));
    add(q.w());
    add(q.x());
    add(q.y());
    add(q.z());
    for (double v : c.sd.sd_cycles)
      add(v);
    for (double v : c.sd.multipath_cycles)
      add(v);
    for (int i = 0; i < 3; ++i)
      add(ep.user.r(i));
    for (int i = 0; i < 3; ++i)
      add(c.gps(i));
    out_ << row << '\n';
  }
}

}  // namespace gpsatt::sim
