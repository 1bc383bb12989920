// The robot from its MoveIt files (loadRobot(), cyclik/collision/robot_loader.hpp) and the
// readers of MoveIt's files: the SRDF and its planning groups, a PlanningScene, a
// MotionPlanRequest.

#include <map>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "cyclik/collision/moveit_scene.hpp"
#include "cyclik/collision/robot_loader.hpp"
#include "cyclik/planners/motion_plan_request.hpp"
#include "cyclik/urdf/srdf.hpp"

namespace cyclik::python {
namespace {

py::dict groupDict(const PlanningGroup& g) {
  py::dict d;
  d["name"] = g.name;
  d["joints"] = g.joints;
  d["variables"] = g.variables;
  d["links"] = g.links;
  d["is_chain"] = g.is_chain;
  d["base_link"] = g.base_link;
  d["tip_link"] = g.tip_link;
  d["end_effector"] = g.end_effector ? py::cast(g.end_effector->name) : py::none();
  d["subgroups"] = g.subgroups;
  return d;
}

py::dict requestDict(const planners::MotionPlanRequest& r) {
  py::dict d;
  d["group_name"] = r.group_name;
  d["start"] = r.start;
  d["goal"] = r.goal;
  d["allowed_planning_time"] = r.allowed_planning_time;
  d["start_names"] = r.start_names;
  d["start_positions"] = r.start_positions;
  return d;
}

}  // namespace

void bindRobot(py::module_& m) {
  py::class_<LoadedRobot>(m, "Robot",
                          "A robot loaded from its files (load_robot()): the whole URDF in its "
                          "world frame, the group's chain planned, the other joints held.")
      .def_property_readonly("model",
                             [](const LoadedRobot& r) {
                               return std::const_pointer_cast<CollisionModel>(r.model);
                             })
      .def_readonly("group", &LoadedRobot::group)
      .def_readonly("world_frame", &LoadedRobot::world_frame)
      .def_readonly("held_values", &LoadedRobot::held_values)
      .def_property_readonly("fixed_links",
                             [](const LoadedRobot& r) {
                               std::map<std::string, Eigen::Matrix4d> out;
                               for (const auto& l : r.fixed_links) out[l.first] = toMatrix(l.second);
                               return out;
                             })
      .def_readonly("moving_links", &LoadedRobot::moving_links)
      .def_readonly("warnings", &LoadedRobot::warnings)
      .def(
          "load_scene",
          [](const LoadedRobot& r, const std::string& path, const std::string& mesh_dir) {
            py::gil_scoped_release release;
            return loadMoveItScene(path, r.sceneOptions(mesh_dir)).world;
          },
          py::arg("path"), py::arg("mesh_dir") = "",
          "A MoveIt PlanningScene YAML in this robot's frames (the world frame by its names, "
          "links that stand still); objects in moving links are refused as attached.")
      .def(
          "held_values_of",
          [](const LoadedRobot& r, const std::vector<std::string>& names,
             const std::vector<double>& positions) {
            std::vector<std::string> ignored;
            std::map<std::string, double> held = heldValuesOf(r, names, positions, &ignored);
            return py::make_tuple(held, ignored);
          },
          py::arg("names"), py::arg("positions"),
          "(held, ignored): a joint state's values for the joints this robot holds, and the "
          "names of the joints it does not move.");

  m.def(
      "load_robot",
      [](const std::string& urdf, const std::string& srdf, const std::string& group,
         const std::string& base, const std::string& tip,
         const std::vector<std::string>& package_dirs,
         const std::map<std::string, double>& joint_values,
         const std::vector<std::string>& excluded_links, bool strict_srdf,
         const std::string& acm_file, int acm_samples, std::uint64_t acm_rng_seed) {
        RobotDescription d;
        d.urdf = urdf;
        d.srdf = srdf;
        d.group = group;
        d.base_link = base;
        d.tip_link = tip;
        d.package_dirs = package_dirs;
        d.joint_values = joint_values;
        d.excluded_links = excluded_links;
        d.strict_srdf = strict_srdf;
        d.acm_file = acm_file;
        d.acm_samples = acm_samples;
        d.acm_rng_seed = acm_rng_seed;
        py::gil_scoped_release release;
        return loadRobot(d);
      },
      py::arg("urdf"), py::arg("srdf") = "", py::arg("group") = "", py::arg("base") = "",
      py::arg("tip") = "", py::arg("package_dirs") = std::vector<std::string>(),
      py::arg("joint_values") = std::map<std::string, double>(),
      py::arg("excluded_links") = std::vector<std::string>(), py::arg("strict_srdf") = false,
      py::arg("acm_file") = "", py::arg("acm_samples") = 2000, py::arg("acm_rng_seed") = 1,
      "The robot from its files, as the cyclik tool loads it: the SRDF's group (or the chain "
      "base -> tip) planned, joint_values holding the other joints, every link with geometry "
      "checked unless excluded.");

  m.def(
      "load_srdf_group",
      [](const std::string& srdf, const std::string& urdf, const std::string& group) {
        const PlanningGroup g = resolvePlanningGroup(loadSrdf(srdf), urdf, group);
        return groupDict(g);
      },
      py::arg("srdf"), py::arg("urdf"), py::arg("group"),
      "A planning group of the SRDF resolved against the URDF as MoveIt resolves it (joints, "
      "variables, links, is_chain, base_link, tip_link, end_effector, subgroups).");
  m.def(
      "srdf_groups", [](const std::string& srdf) {
        std::vector<std::string> names;
        for (const SrdfGroup& g : loadSrdf(srdf).groups) names.push_back(g.name);
        return names;
      },
      py::arg("srdf"), "The names of the SRDF's planning groups, in file order.");
  m.def(
      "load_motion_plan_request",
      [](const std::string& path, const py::object& robot) {
        if (robot.is_none()) return requestDict(planners::loadMotionPlanRequest(path));
        const LoadedRobot& r = robot.cast<const LoadedRobot&>();
        return requestDict(planners::loadMotionPlanRequest(path, r.model->kinematics()));
      },
      py::arg("path"), py::arg("robot") = py::none(),
      "A MoveIt MotionPlanRequest YAML: group_name, the start state as given (start_names, "
      "start_positions) and, for a robot, start and goal in its variables' order.");
}

}  // namespace cyclik::python
