#pragma once
#include <Eigen/Core>

namespace tumble {
using Vec3 = Eigen::Vector3d;
} // namespace tumble
