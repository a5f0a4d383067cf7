// Which GPS satellites the array tracks: above the mask in the (true) antenna
// frame, the ray clear of the Earth, at most max_channels, highest first.
#pragma once

#include <vector>

#include <Eigen/Dense>

namespace gpsatt::sim {

constexpr double kMaskAngleDeg = 15.0;  // docs/method.md section 8

// True when the segment from the user to the GPS satellite passes within
// radius (Earth radius + grazing height) of the Earth's centre.
bool earthOccults(const Eigen::Vector3d& r_user, const Eigen::Vector3d& r_gps, double radius);

// Elevation above the antenna plane (rad) of the unit antenna-frame LOS.
double antennaElevation(const Eigen::Vector3d& u_antenna);

struct Candidate {
  int index = 0;           // into the constellation
  double elevation = 0.0;  // rad, antenna frame
};

// Keeps the candidates at or above the mask, sorts by elevation (highest
// first, ties by index) and keeps at most max_channels.
std::vector<Candidate> selectChannels(std::vector<Candidate> candidates, double mask_rad,
                                      int max_channels);

}  // namespace gpsatt::sim
