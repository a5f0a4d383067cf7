// Fixed-size math types of the flight code. Every matrix alias lives here.
#pragma once

#include "fsw/core/eigen.hpp"

#include <cstddef>
#include <cstdint>

namespace gpsatt {

using Vec2 = Eigen::Matrix<double, 2, 1>;
using Vec3 = Eigen::Matrix<double, 3, 1>;
using Vec4 = Eigen::Matrix<double, 4, 1>;
using Mat2 = Eigen::Matrix<double, 2, 2>;
using Mat3 = Eigen::Matrix<double, 3, 3>;
using Mat4 = Eigen::Matrix<double, 4, 4>;
// Attitude quaternion, Hamilton product, A = R(q) maps reference to body
// (docs/conventions.md); stored scalar first in every packet and file.
using Quat = Eigen::Quaternion<double>;

template <int Rows, int Cols>
using Mat = Eigen::Matrix<double, Rows, Cols>;

template <int N>
using Vec = Eigen::Matrix<double, N, 1>;

}  // namespace gpsatt
