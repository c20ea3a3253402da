// crush/core/vec3.hpp: the 3-vector type of the library (Eigen fixed size) and small helpers.
// Eigen/Core and Eigen/Geometry (for cross) only: this header is on every hot path.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products (declared in Core, defined here)
#include <concepts>

namespace crush {

/// A 3-vector of scalar T (positions in m, forces in N, ...).
template <class T>
using vec3 = Eigen::Matrix<T, 3, 1>;

/// A 3x3 matrix of scalar T (rotations, inertia tensors).
template <class T>
using mat3 = Eigen::Matrix<T, 3, 3>;

/// The scalar types crush is tested with.
template <class T>
concept real_scalar = std::floating_point<T>;

}  // namespace crush
