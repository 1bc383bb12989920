#pragma once

/// A `moveit_msgs/MotionPlanRequest` as YAML (what MoveIt and MotionBenchMaker write), reduced
/// to what a joint-space problem needs: the start and the goal configuration of a model.
///
///     group_name: panda_arm
///     start_state: {joint_state: {name: [...], position: [...]}}
///     goal_constraints:
///       - joint_constraints: [{joint_name: panda_joint1, position: 0.45}, ...]
///
/// Both are mapped to the model's variable order (KinematicModel::variables() names): joints of
/// the state or the constraints that are not variables of the model (fingers, other groups) are
/// ignored; a variable missing from either is an error. Only the first goal constraint is
/// read, and only its joint constraints (position and orientation constraints are ignored:
/// `goal_constraints[0]` without joint constraints is an error). Other keys are ignored.
/// `allowed_planning_time` is 0 or more; `group_name` UTF-8 text (not `!!binary`). As for the
/// PlanningScene (moveit_scene.hpp), the file is read whole or refused: a key given twice, a
/// second YAML document, an alias, nesting deeper than 64 lists and maps are errors.

#include <string>
#include <vector>

#include "cyclik/kinematics/kinematic_model.hpp"
#include "cyclik/kinematics/types.hpp"

namespace cyclik::planners {

/// What a MotionPlanRequest asks, for one model.
struct MotionPlanRequest {
  std::string group_name;  ///< `group_name` (empty if absent)
  VectorXd start;          ///< start_state.joint_state, in the model's variable order
  VectorXd goal;           ///< goal_constraints[0].joint_constraints, in the same order
  double allowed_planning_time = 0.0;  ///< s, `allowed_planning_time` (0 if absent)
  /// start_state.joint_state as given, every joint (the other groups', the fingers'): what
  /// heldValuesOf() (cyclik/collision/robot_loader.hpp) holds the joints that are not planned at.
  std::vector<std::string> start_names;
  std::vector<double> start_positions;
};

/// Reads a MotionPlanRequest YAML file for `model`.
/// @throws cyclik::Error naming the file, the entry and its YAML line for a missing key, a wrong
/// type, a variable of the model missing from the start or the goal, a joint given twice, or
/// any refusal above.
MotionPlanRequest loadMotionPlanRequest(const std::string& path, const KinematicModel& model);
/// The same from text.
MotionPlanRequest parseMotionPlanRequest(const std::string& text, const KinematicModel& model,
                                         const std::string& source_name = "<string>");

/// The request read for no model yet (its group_name, to load the robot by): the same checks,
/// `start` and `goal` empty, `start_names` and `start_positions` as given.
MotionPlanRequest loadMotionPlanRequest(const std::string& path);
/// The same from text.
MotionPlanRequest parseMotionPlanRequest(const std::string& text,
                                         const std::string& source_name);

}  // namespace cyclik::planners
