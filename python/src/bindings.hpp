#pragma once

// What the binding files of the Python module `cyclik` share: pybind11 with its Eigen and STL
// casters, poses as 4x4 NumPy arrays, and the per-thread buffers the functions that take no Data
// solve in (so a call allocates nothing once a thread has used a model).

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cyclik/kinematics/ik.hpp"
#include "cyclik/kinematics/ik_target.hpp"
#include "cyclik/kinematics/kinematic_data.hpp"
#include "cyclik/kinematics/kinematic_model.hpp"

namespace cyclik::python {

namespace py = pybind11;

/// The 4x4 homogeneous matrix of a pose, as NumPy returns it.
Eigen::Matrix4d toMatrix(const Isometry3d& X);
/// The pose of a 4x4 homogeneous matrix. @throws std::invalid_argument (ValueError) naming
/// `what` for entries that are not finite or a last row other than [0 0 0 1].
Isometry3d toIsometry(const Eigen::Matrix4d& M, const char* what);

/// The KinematicData and IK workspace of the calling thread for `model`, made again when the
/// thread last used another model (a copy of a model shares its identity and buffers).
struct ThreadBuffers {
  explicit ThreadBuffers(const KinematicModel& model) : data(model), workspace(model) {}
  KinematicData data;
  IkWorkspace workspace;
};
ThreadBuffers& threadBuffers(const KinematicModel& model);

/// An IkTarget, a 4x4 pose (a full pose) or 3 numbers (a position only).
/// @throws std::invalid_argument (ValueError) for anything else.
IkTarget targetOf(const py::handle& target);

/// The states one a row (states.size() x nq).
Eigen::MatrixXd rowsOf(const std::vector<VectorXd>& states, int nq);

/// A configuration of `model`: `q`, or the zero vector moved into the limits when q is None.
VectorXd startOrDefault(const KinematicModel& model, const py::object& q);

void bindKinematics(py::module_& m);
void bindCollision(py::module_& m);
void bindPlanners(py::module_& m);
void bindViewer(py::module_& m);
void bindBatch(py::module_& m);
void bindRobot(py::module_& m);

}  // namespace cyclik::python
