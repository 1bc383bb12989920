// The Python module cyclik._core (imported by the package cyclik): the exception types, the pose
// conversions and the per-thread buffers; the bindings themselves are in kinematics.cpp,
// collision.cpp, planners.cpp, viewer.cpp and batch.cpp.

#include <ompl/util/Console.h>

#include <exception>
#include <stdexcept>

#include "bindings.hpp"
#include "cyclik/kinematics/error.hpp"

namespace cyclik::python {

Eigen::Matrix4d toMatrix(const Isometry3d& X) { return X.matrix(); }

Isometry3d toIsometry(const Eigen::Matrix4d& M, const char* what) {
  if (!M.allFinite()) {
    throw std::invalid_argument(std::string(what) + ": a pose has finite entries");
  }
  if (M(3, 0) != 0.0 || M(3, 1) != 0.0 || M(3, 2) != 0.0 || M(3, 3) != 1.0) {
    throw std::invalid_argument(std::string(what) +
                                ": a pose is a 4x4 homogeneous matrix, last row [0 0 0 1]");
  }
  Isometry3d X;
  X.matrix() = M;
  return X;
}

ThreadBuffers& threadBuffers(const KinematicModel& model) {
  thread_local std::unique_ptr<ThreadBuffers> buffers;
  thread_local std::uint64_t model_id = 0;
  if (!buffers || model_id != model.id()) {
    buffers = std::make_unique<ThreadBuffers>(model);
    model_id = model.id();
  }
  return *buffers;
}

IkTarget targetOf(const py::handle& target) {
  if (py::isinstance<IkTarget>(target)) return target.cast<IkTarget>();
  // One conversion (none for a C-contiguous float64 array), then a map of its numbers.
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(target);
  if (a && a.ndim() == 2 && a.shape(0) == 4 && a.shape(1) == 4) {
    const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> M(a.data());
    return IkTarget::pose(toIsometry(M, "target"));
  }
  if (a && a.ndim() == 1 && a.shape(0) == 3) {
    return IkTarget::position(Eigen::Map<const Vector3d>(a.data()));
  }
  PyErr_Clear();  // ensure() failing leaves a Python error set
  throw std::invalid_argument(
      "target: an IkTarget, a 4x4 pose or a position of 3 numbers, not " +
      std::string(py::str(py::type::handle_of(target).attr("__name__"))));
}

Eigen::MatrixXd rowsOf(const std::vector<VectorXd>& states, int nq) {
  Eigen::MatrixXd rows(static_cast<Eigen::Index>(states.size()), nq);
  for (size_t i = 0; i < states.size(); ++i) rows.row(static_cast<Eigen::Index>(i)) = states[i];
  return rows;
}

VectorXd startOrDefault(const KinematicModel& model, const py::object& q) {
  if (q.is_none()) {
    return VectorXd::Zero(model.nq()).cwiseMax(model.lowerLimits()).cwiseMin(model.upperLimits());
  }
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(q);
  if (!a || a.ndim() != 1) {
    PyErr_Clear();
    throw std::invalid_argument("q_start: a configuration of " + std::to_string(model.nq()) +
                                " numbers");
  }
  return Eigen::Map<const VectorXd>(a.data(), a.shape(0));
}

}  // namespace cyclik::python

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  using namespace cyclik::python;
  m.doc() =
      "cyclik: inverse kinematics by cyclic coordinate descent, collision checking (FCL) and "
      "planning (OMPL).\n\nPoses are 4x4 homogeneous NumPy arrays in the robot's base frame, "
      "configurations 1-D float64 arrays (rad, m). Bad input raises ValueError; a file that "
      "does not load raises cyclik.Error, naming the file and the element.";

  static py::exception<cyclik::Error> error(m, "Error", PyExc_RuntimeError);
  error.attr("__module__") = "cyclik";
  error.doc() =
      "A file or model that cannot be loaded (a bad URDF, scene or mesh). Attributes: file, "
      "element, message, hint.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const cyclik::Error& e) {
      py::object value = py::handle(error.ptr())(py::str(e.what()));  // an instance
      value.attr("file") = e.file();
      value.attr("element") = e.element();
      value.attr("message") = e.message();
      value.attr("hint") = e.hint();
      PyErr_SetObject(error.ptr(), value.ptr());
    }
  });

  // OMPL prints every planner's progress at its default level; warnings and errors only here
  // (cyclik.set_ompl_log_level("info") for more).
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  bindKinematics(m);
  bindCollision(m);
  bindRobot(m);
  bindPlanners(m);
  bindViewer(m);
  bindBatch(m);
}
