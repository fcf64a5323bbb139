#pragma once
/// \file linalg.hpp
/// Vector and matrix aliases used across tcbench's public interfaces.

#include <Eigen/Core>

namespace tcbench {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
/// Read-only view of any contiguous vector (no copy, no allocation).
using VectorView = Eigen::Ref<const Eigen::VectorXd>;
/// Writable view of a preallocated vector.
using VectorOut = Eigen::Ref<Eigen::VectorXd>;
/// Writable view of a preallocated matrix.
using MatrixOut = Eigen::Ref<Eigen::MatrixXd>;

}  // namespace tcbench
