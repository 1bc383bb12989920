#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cyclik {

using Vector3d = Eigen::Vector3d;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using VectorXd = Eigen::VectorXd;
using Matrix3d = Eigen::Matrix3d;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Isometry3d = Eigen::Isometry3d;

/// A spatial velocity or twist, angular part first: [omega; v] (the paper's Eq. 1 and Drake's
/// order).
using Twist = Vector6d;

}  // namespace cyclik
