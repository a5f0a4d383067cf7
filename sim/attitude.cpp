#include "sim/attitude.hpp"

namespace gpsatt::sim {

AttitudeModel::AttitudeModel(const Eigen::Vector4d& q_wxyz, const Eigen::Vector3d& misalignment_rad)
    : q_(q_wxyz(0), q_wxyz(1), q_wxyz(2), q_wxyz(3)) {
  q_.normalize();
  a_ = q_.toRotationMatrix();
  const double angle = misalignment_rad.norm();
  if (angle > 0.0) {
    const Eigen::Matrix3d m = Eigen::AngleAxisd(angle, misalignment_rad / angle).toRotationMatrix();
    b2a_ = m.transpose();
  } else {
    b2a_.setIdentity();
  }
}

}  // namespace gpsatt::sim
