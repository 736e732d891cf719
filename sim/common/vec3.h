#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry> // cross products

namespace tumble {
using Vec3 = Eigen::Vector3d;
} // namespace tumble
