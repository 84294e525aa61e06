// Vector and matrix types used throughout the engine (Eigen, fixed size).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace edwards {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
}  // namespace edwards
