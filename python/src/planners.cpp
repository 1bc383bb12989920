// cyclik._core: planning with OMPL to a Cartesian or joint goal (PlanningSetup), paths as NumPy arrays.

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "cyclik/planners/planning_setup.hpp"

namespace cyclik::python {
namespace {

using planners::CartesianGoal;
using planners::JointGoal;
using planners::PlanningOptions;
using planners::PlanningSetup;
using planners::PlanResult;

std::vector<VectorXd> statesOf(const Eigen::Ref<const Eigen::MatrixXd>& rows) {
  std::vector<VectorXd> states;
  states.reserve(static_cast<size_t>(rows.rows()));
  for (Eigen::Index i = 0; i < rows.rows(); ++i) states.emplace_back(rows.row(i).transpose());
  return states;
}

/// A CartesianGoal, or what targetOf() reads (a 4x4 pose, 3 numbers, an IkTarget) as a goal
/// within `tolerance` per axis.
CartesianGoal goalOf(const py::handle& goal) {
  if (py::isinstance<CartesianGoal>(goal)) return goal.cast<CartesianGoal>();
  CartesianGoal g;
  g.targets.push_back(targetOf(goal));
  return g;
}

void bindGoal(py::module_& m) {
  py::class_<CartesianGoal>(m, "CartesianGoal",
                            "A region of tool poses: targets (any of them), each within "
                            "`tolerance` per goal-frame axis [rx ry rz x y z] (inf: free).")
      .def_static(
          "pose", [](const Eigen::Matrix4d& X) { return CartesianGoal::pose(toIsometry(X, "pose")); },
          py::arg("X_BG"))
      .def_static("position", &CartesianGoal::position, py::arg("p_BG"))
      .def_static(
          "pose_with_tolerance",
          [](const Eigen::Matrix4d& X, const Vector6d& tolerance) {
            return CartesianGoal::poseWithTolerance(toIsometry(X, "pose"), tolerance);
          },
          py::arg("X_BG"), py::arg("tolerance"))
      .def_static(
          "any_of",
          [](const std::vector<Eigen::Matrix4d>& poses) {
            std::vector<Isometry3d> X;
            for (const Eigen::Matrix4d& p : poses) X.push_back(toIsometry(p, "poses"));
            return CartesianGoal::anyOf(X);
          },
          py::arg("poses"))
      .def_readwrite("tolerance", &CartesianGoal::tolerance)
      .def_property_readonly("poses",
                             [](const CartesianGoal& g) {
                               std::vector<Eigen::Matrix4d> poses;
                               for (const IkTarget& t : g.targets) poses.push_back(t.X_BG.matrix());
                               return poses;
                             },
                             "the targets' poses (4x4)");

  py::class_<JointGoal>(m, "JointGoal",
                        "A goal configuration: the path ends within `tolerance` (joint-space "
                        "distance) of q.")
      .def(py::init([](const Eigen::Ref<const VectorXd>& q, double tolerance) {
             return JointGoal{q, tolerance};
           }),
           py::arg("q"), py::arg("tolerance") = 1e-6)
      .def_readwrite("q", &JointGoal::q)
      .def_readwrite("tolerance", &JointGoal::tolerance);
}

void bindOptions(py::module_& m) {
  py::class_<PlanningOptions>(m, "PlanningOptions", "Options of PlanningSetup.")
      .def(py::init<>())
      .def_property(
          "base", [](const PlanningOptions& o) { return o.chain.base_link; },
          [](PlanningOptions& o, const std::string& v) { o.chain.base_link = v; },
          "the chain's base link (default: the URDF root)")
      .def_property(
          "tip", [](const PlanningOptions& o) { return o.chain.tip_link; },
          [](PlanningOptions& o, const std::string& v) { o.chain.tip_link = v; },
          "the chain's tip link (default: the only leaf)")
      .def_property(
          "package_dirs", [](const PlanningOptions& o) { return o.geometry.package_dirs; },
          [](PlanningOptions& o, const std::vector<std::string>& dirs) {
            o.geometry.package_dirs = dirs;
            o.scene.package_dirs = dirs;
          },
          "directories of ROS packages (robot and scene meshes)")
      .def_readwrite("srdf", &PlanningOptions::srdf, "the SRDF (groups, world frame, pairs)")
      .def_readwrite("group", &PlanningOptions::group, "the SRDF planning group to plan")
      .def_property(
          "joint_values", [](const PlanningOptions& o) { return o.geometry.joint_values; },
          [](PlanningOptions& o, const std::map<std::string, double>& v) {
            o.geometry.joint_values = v;
          },
          "values of the joints not planned (rad, m)")
      .def_property(
          "excluded_links", [](const PlanningOptions& o) { return o.geometry.excluded_links; },
          [](PlanningOptions& o, const std::vector<std::string>& v) {
            o.geometry.excluded_links = v;
          },
          "links left out of collision checks")
      .def_readwrite("acm_file", &PlanningOptions::acm_file)
      .def_readwrite("acm_samples", &PlanningOptions::acm_samples)
      .def_readwrite("acm_rng_seed", &PlanningOptions::acm_rng_seed)
      .def_property(
          "goal_seed", [](const PlanningOptions& o) { return o.goal.rng_seed; },
          [](PlanningOptions& o, std::uint64_t seed) { o.goal.rng_seed = seed; },
          "seed of the goal sampler's IK")
      .def_property(
          "max_goals", [](const PlanningOptions& o) { return o.goal.max_goals; },
          [](PlanningOptions& o, int n) { o.goal.max_goals = n; })
      .def_property(
          "min_clearance", [](const PlanningOptions& o) { return o.validity.min_clearance; },
          [](PlanningOptions& o, double d) { o.validity.min_clearance = d; }, "m")
      .def_readwrite("lazy_goal", &PlanningOptions::lazy_goal)
      .def_readwrite("max_displacement", &PlanningOptions::max_displacement)
      .def_readwrite("simplify_time", &PlanningOptions::simplify_time)
      .def_readwrite("interpolate", &PlanningOptions::interpolate)
      .def_property(
          "tier",
          [](const PlanningOptions& o) {
            switch (o.validity.tier) {
              case planners::CollisionTier::kTiered: return std::string("tiered");
              case planners::CollisionTier::kSpheresOnly: return std::string("spheres");
              case planners::CollisionTier::kMeshes: break;
            }
            return std::string("meshes");
          },
          [](PlanningOptions& o, const std::string& v) {
            if (v == "meshes") {
              o.validity.tier = planners::CollisionTier::kMeshes;
            } else if (v == "tiered") {
              o.validity.tier = planners::CollisionTier::kTiered;
            } else if (v == "spheres") {
              o.validity.tier = planners::CollisionTier::kSpheresOnly;
            } else {
              throw std::invalid_argument("tier: 'meshes', 'tiered' or 'spheres', not '" + v + "'");
            }
          },
          "collision checks: 'meshes' (FCL, the default), 'tiered' (spheres, FCL where they "
          "touch, certified motions) or 'spheres' (spheres only)")
      .def_readwrite("planner_rng_seed", &PlanningOptions::planner_rng_seed,
                     "seed of the planner's state samplers (None: OMPL's own sequence)")
      .def_property(
          "simplification",
          [](const PlanningOptions& o) {
            switch (o.simplification) {
              case planners::Simplification::kBounded: return std::string("bounded");
              case planners::Simplification::kOmpl: return std::string("ompl");
              case planners::Simplification::kNone: break;
            }
            return std::string("none");
          },
          [](PlanningOptions& o, const std::string& v) {
            if (v == "bounded") {
              o.simplification = planners::Simplification::kBounded;
            } else if (v == "ompl") {
              o.simplification = planners::Simplification::kOmpl;
            } else if (v == "none") {
              o.simplification = planners::Simplification::kNone;
            } else {
              throw std::invalid_argument("simplification: 'bounded', 'ompl' or 'none', not '" +
                                          v + "'");
            }
          },
          "'bounded' (simplifyPath, the default), 'ompl' (OMPL's simplifier) or 'none'");
}

void bindResult(py::module_& m) {
  py::class_<PlanResult>(m, "PlanResult", "What PlanningSetup.plan() did.")
      .def_property_readonly("status", [](const PlanResult& r) { return r.status.asString(); })
      .def_readonly("exact", &PlanResult::exact)
      .def_readonly("planning_time", &PlanResult::planning_time, "s")
      .def_readonly("simplification_time", &PlanResult::simplification_time, "s")
      .def_readonly("path_length", &PlanResult::path_length, "joint-space length")
      .def_readonly("tool_path_length", &PlanResult::tool_path_length, "m")
      .def_readonly("position_error", &PlanResult::position_error, "m")
      .def_readonly("orientation_error", &PlanResult::orientation_error, "rad")
      .def_readonly("joint_error", &PlanResult::joint_error,
                    "joint-space distance of the last state to a joint goal (0 for Cartesian)")
      .def_readonly("message", &PlanResult::message)
      .def_property_readonly(
          "path",
          [](const PlanResult& r) {
            return rowsOf(r.path, r.path.empty() ? 0 : static_cast<int>(r.path.front().size()));
          },
          "the path, start first, one state a row (N x nq); empty without a solution")
      .def_property_readonly("goal_states", [](const PlanResult& r) { return r.goal.goals; })
      .def_property_readonly("ik_attempts", [](const PlanResult& r) { return r.goal.ik_attempts; })
      .def("__bool__", [](const PlanResult& r) { return r.exact; })
      .def("__repr__", [](const PlanResult& r) {
        return "<cyclik.PlanResult " + r.status.asString() + ", " +
               std::to_string(r.path.size()) + " states>";
      });
}

/// A PlanningSetup of the robot and world `robot`, `world` (files, or models), the GIL released
/// while it loads and samples the allowed-collision matrix.
template <typename Robot, typename World>
std::unique_ptr<PlanningSetup> makeSetup(const Robot& robot, const World& world,
                                         const py::handle& goal,
                                         const Eigen::Ref<const VectorXd>& start,
                                         const PlanningOptions& options) {
  const VectorXd q = start;
  if (py::isinstance<JointGoal>(goal)) {
    const JointGoal g = goal.cast<JointGoal>();
    py::gil_scoped_release release;
    return std::make_unique<PlanningSetup>(robot, world, g, q, options);
  }
  const CartesianGoal g = goalOf(goal);
  py::gil_scoped_release release;
  return std::make_unique<PlanningSetup>(robot, world, g, q, options);
}

void bindSetup(py::module_& m) {
  py::class_<PlanningSetup>(
      m, "PlanningSetup",
      "A planning problem (OMPL's SimpleSetup with RRTConnect): the robot and its collision "
      "geometry, the scene, a Cartesian goal whose goal states are collision-free IK "
      "solutions, and the start.")
      .def(py::init(&makeSetup<std::string, std::string>),
           py::arg("urdf"), py::arg("scene"), py::arg("goal"), py::arg("start"),
           py::arg("options") = PlanningOptions(),
           "From a URDF and a scene file ('' for none); goal: a JointGoal, a CartesianGoal, a 4x4 "
           "pose or a position (3 numbers) within 1e-5.")
      .def_static(
          "from_models", &makeSetup<std::shared_ptr<CollisionModel>, CollisionWorld>,
          py::arg("model"), py::arg("world"), py::arg("goal"), py::arg("start"),
          py::arg("options") = PlanningOptions(),
          "From a collision model and a world already built.")
      .def("plan", &PlanningSetup::plan, py::arg("time_limit") = 5.0,
           py::call_guard<py::gil_scoped_release>(),
           "Plans within time_limit s; an exact solution is simplified and interpolated.")
      .def("clear", py::overload_cast<>(&PlanningSetup::clear), "A new run.")
      .def("clear", py::overload_cast<std::uint64_t>(&PlanningSetup::clear), py::arg("goal_seed"))
      .def_property_readonly(
          "model", [](const PlanningSetup& s) { return std::make_shared<KinematicModel>(s.model()); })
      .def_property_readonly("collision_model",
                             [](const PlanningSetup& s) {
                               return std::const_pointer_cast<CollisionModel>(
                                   s.sharedCollisionModel());
                             })
      .def_property_readonly("world", &PlanningSetup::world)
      .def_property_readonly("goal", &PlanningSetup::cartesianGoal,
                             "the Cartesian goal (no poses for a joint goal)")
      .def_property_readonly("joint_goal", &PlanningSetup::jointGoal,
                             "the joint goal (None for a Cartesian goal)")
      .def_property_readonly("start", &PlanningSetup::start)
      .def_property_readonly("warnings", &PlanningSetup::warnings,
                             "what loading the robot from files left out or changed")
      .def_property_readonly(
          "goal_configurations",
          [](const PlanningSetup& s) { return rowsOf(s.goalConfigurations(), s.model().nq()); },
          "the goal states the sampler made in this run (one a row)");

  m.def(
      "save_path",
      [](const std::string& file, const KinematicModel& model,
         const Eigen::Ref<const Eigen::MatrixXd>& path) {
        planners::savePath(file, model, statesOf(path));
      },
      py::arg("file"), py::arg("model"), py::arg("path"),
      "Writes a path (N x nq) with the tool poses: JSON for a name ending in .json, CSV else.",
      py::call_guard<py::gil_scoped_release>());
  m.def(
      "seed_planners",
      [](std::uint64_t seed) { ompl::RNG::setSeed(seed); }, py::arg("seed"),
      "Seeds OMPL's random numbers; to take effect, call it once, before any PlanningSetup.");
  m.def(
      "set_ompl_log_level",
      [](const std::string& level) {
        const std::vector<std::pair<std::string, ompl::msg::LogLevel>> levels = {
            {"debug", ompl::msg::LOG_DEBUG}, {"info", ompl::msg::LOG_INFO},
            {"warn", ompl::msg::LOG_WARN},   {"error", ompl::msg::LOG_ERROR},
            {"none", ompl::msg::LOG_NONE}};
        for (const auto& l : levels) {
          if (l.first == level) return ompl::msg::setLogLevel(l.second);
        }
        throw std::invalid_argument("level: debug, info, warn, error or none, not '" + level + "'");
      },
      py::arg("level"));
}

}  // namespace

void bindPlanners(py::module_& m) {
  bindGoal(m);
  bindOptions(m);
  bindResult(m);
  bindSetup(m);
}

}  // namespace cyclik::python
