// The one header through which the project sees Eigen.
//
// It fixes Eigen's configuration for the whole project before Eigen is
// included: the stack-object limit (raised deliberately, see below) and the
// assertion hook. Including Eigen anywhere before this header is an error.
#pragma once

#if defined(EIGEN_WORLD_VERSION)
#error "Eigen was included before fsw/core/eigen.hpp: include it only through this header"
#endif

#include "fsw/core/assert.hpp"

// Eigen refuses fixed-size objects over 128 KiB. The calibration window and
// the Levenberg-Marquardt solver hold arrays of that order (the packed normal
// matrix of the 80-unit network is 402 x 403 / 2 doubles, 633 KiB, kept in a
// std::array), so the limit is raised here, once, to 512 KiB for any Eigen
// object that may join them. Such objects are only ever
// members of statically allocated objects; the stack report
// (tests/rules/check_stack.py) proves no function frame holds one.
#define EIGEN_STACK_ALLOCATION_LIMIT (512 * 1024)

// Eigen's internal checks go to the project's assertion hook, so a broken
// invariant inside a matrix operation reaches the fault handler like any other.
#define eigen_assert(x) GPSATT_ASSERT(x)

#include <Eigen/Core>
#include <Eigen/Geometry>
