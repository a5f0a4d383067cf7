#include "sim/visibility.hpp"

#include <algorithm>
#include <cmath>

namespace gpsatt::sim {

bool earthOccults(const Eigen::Vector3d& r_user, const Eigen::Vector3d& r_gps, double radius) {
  const Eigen::Vector3d d = r_gps - r_user;
  const double dd = d.squaredNorm();
  // Closest point of the segment to the centre: r_user + s d, s in [0, 1].
  double s = -r_user.dot(d) / dd;
  s = std::clamp(s, 0.0, 1.0);
  const Eigen::Vector3d closest = r_user + s * d;
  return closest.norm() < radius;
}

double antennaElevation(const Eigen::Vector3d& u_antenna) {
  return std::asin(std::clamp(u_antenna.z(), -1.0, 1.0));
}

std::vector<Candidate> selectChannels(std::vector<Candidate> candidates, double mask_rad,
                                      int max_channels) {
  candidates.erase(
      std::remove_if(candidates.begin(), candidates.end(),
                     [mask_rad](const Candidate& c) { return c.elevation < mask_rad; }),
      candidates.end());
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.elevation != b.elevation ? a.elevation > b.elevation : a.index < b.index;
  });
  if (static_cast<int>(candidates.size()) > max_channels) {
    candidates.resize(static_cast<std::size_t>(max_channels));
  }
  return candidates;
}

}  // namespace gpsatt::sim
