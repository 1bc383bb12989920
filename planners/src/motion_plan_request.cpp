#include "cyclik/planners/motion_plan_request.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "cyclik/kinematics/error.hpp"
#include "yaml_reader.hpp"

namespace cyclik::planners {

namespace {

namespace yml = internal::yaml;
using yml::Context;

/// values[i] for names[i] put at the model's variable of that name; others ignored.
VectorXd toModelOrder(const KinematicModel& model, const std::vector<std::string>& names,
                      const std::vector<double>& values, const YAML::Node& node,
                      const Context& context) {
  VectorXd q = VectorXd::Constant(model.nq(), std::numeric_limits<double>::quiet_NaN());
  for (size_t i = 0; i < names.size(); ++i) {
    for (int v = 0; v < model.nq(); ++v) {
      if (model.variable(v).name != names[i]) continue;
      if (!std::isnan(q[v])) yml::fail(context, node, "the joint '" + names[i] + "' is given twice");
      q[v] = values[i];
    }
  }
  for (int v = 0; v < model.nq(); ++v) {
    if (std::isnan(q[v])) {
      yml::fail(context, node,
                "the joint '" + model.variable(v).name + "' of the model '" + model.name() +
                    "' is missing");
    }
  }
  return q;
}

/// The request; its start and goal in `model`'s order when a model is given.
MotionPlanRequest readMotionPlanRequest(const std::string& text, const KinematicModel* model,
                                        const std::string& source_name) {
  const YAML::Node root = yml::parse(text, source_name);
  const Context context{source_name, {}};
  if (!root.IsMap()) yml::fail(context, root, "a MotionPlanRequest is a map");
  MotionPlanRequest request;
  if (yml::has(root, "group_name")) {
    request.group_name = yml::string(root["group_name"], "group_name", context);
  }
  if (yml::has(root, "allowed_planning_time")) {
    const YAML::Node time = root["allowed_planning_time"];
    request.allowed_planning_time = yml::number(time, "allowed_planning_time", context);
    if (request.allowed_planning_time < 0.0) {
      yml::fail(context, time, "allowed_planning_time is negative (" + time.Scalar() + " s)",
                "a time budget in seconds, 0 or more (MoveIt's default is 0: its planner's own)");
    }
  }

  const Context start_context = context.at("start_state.joint_state");
  const YAML::Node state = yml::require(yml::require(root, "start_state", context), "joint_state",
                                        context.at("start_state"));
  std::vector<std::string> names;
  std::vector<double> positions;
  yml::jointState(state, start_context, names, positions);
  if (model != nullptr) request.start = toModelOrder(*model, names, positions, state, start_context);
  request.start_names = names;
  request.start_positions = positions;

  const YAML::Node goals =
      yml::list(yml::require(root, "goal_constraints", context), "goal_constraints", context);
  if (goals.size() == 0) yml::fail(context, goals, "goal_constraints is empty");
  const Context goal_context = context.at("goal_constraints[0].joint_constraints");
  const YAML::Node joints = yml::list(yml::require(goals[0], "joint_constraints", context.at(
                                                       "goal_constraints[0]")),
                                      "joint_constraints", goal_context);
  if (joints.size() == 0) yml::fail(goal_context, joints, "there are no joint constraints");
  names.clear();
  positions.clear();
  for (size_t i = 0; i < joints.size(); ++i) {
    const Context c = context.at("goal_constraints[0].joint_constraints[" + std::to_string(i) + "]");
    names.push_back(yml::string(yml::require(joints[i], "joint_name", c), "joint_name", c));
    positions.push_back(yml::number(yml::require(joints[i], "position", c), "position", c));
  }
  if (model != nullptr) request.goal = toModelOrder(*model, names, positions, joints, goal_context);
  return request;
}

}  // namespace

MotionPlanRequest parseMotionPlanRequest(const std::string& text, const KinematicModel& model,
                                         const std::string& source_name) {
  return yml::guarded(source_name, [&] { return readMotionPlanRequest(text, &model, source_name); });
}

MotionPlanRequest parseMotionPlanRequest(const std::string& text, const std::string& source_name) {
  return yml::guarded(source_name,
                      [&] { return readMotionPlanRequest(text, nullptr, source_name); });
}

MotionPlanRequest loadMotionPlanRequest(const std::string& path) {
  return parseMotionPlanRequest(readTextFile(path), path);
}

MotionPlanRequest loadMotionPlanRequest(const std::string& path, const KinematicModel& model) {
  return parseMotionPlanRequest(readTextFile(path), model, path);
}

}  // namespace cyclik::planners
