// The user satellite's attitude: inertially fixed, with the optional
// deliberate misalignment of the antenna frame (docs/method.md section 9).
#pragma once

#include <Eigen/Dense>

namespace gpsatt::sim {

class AttitudeModel {
 public:
  // q: reference (inertial) -> body, scalar first (w, x, y, z), normalised
  // here. misalignment_rad: the rotation vector (about body x, y, z) that turns
  // the body axes into the antenna axes.
  AttitudeModel(const Eigen::Vector4d& q_wxyz, const Eigen::Vector3d& misalignment_rad);

  // A_true: u_body = A s_reference (Eigen's Quaterniond(w, x, y, z).toRotationMatrix()).
  const Eigen::Matrix3d& referenceToBody() const { return a_; }
  const Eigen::Quaterniond& quaternion() const { return q_; }

  // Body coordinates -> antenna-frame coordinates: u_antenna = M^T u_body,
  // with M the rotation of the misalignment vector. Identity when it is zero.
  const Eigen::Matrix3d& bodyToAntenna() const { return b2a_; }

 private:
  Eigen::Quaterniond q_;
  Eigen::Matrix3d a_;
  Eigen::Matrix3d b2a_;
};

}  // namespace gpsatt::sim
