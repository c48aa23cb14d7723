#pragma once
// Small-vector types shared by every kernel. Eigen fixed-size vectors keep the
// arithmetic readable and compile to plain scalar code.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <cstdint>

namespace rockdem {

using Vec3 = Eigen::Vector3d;
using GlobalId = std::int64_t;

}  // namespace rockdem
