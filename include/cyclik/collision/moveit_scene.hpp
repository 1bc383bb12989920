#pragma once

/// MoveIt's files: a `moveit_msgs/PlanningScene` as YAML (what MoveIt and MotionBenchMaker write)
/// into a CollisionWorld, and the `disable_collisions` pairs of an SRDF into an
/// AllowedCollisionMatrix.
///
/// PlanningScene YAML, what is read (every other key is ignored; keys in any order):
///
///     world:
///       collision_objects:
///         - id: table
///           header: {frame_id: world}              # optional: "" or one of base_frames
///           pose: {position: [...], orientation: [...]}   # optional (newer MoveIt)
///           operation: 0                           # optional: 0 / ADD only
///           primitives: [{type: box, dimensions: [x, y, z]}]
///           primitive_poses: [{position: [x, y, z], orientation: [x, y, z, w]}]
///           meshes: [{vertices: [[x, y, z], ...], triangles: [{vertex_indices: [a, b, c]}]}]
///           mesh_poses: [...]
///     allowed_collision_matrix: {entry_names: [...], entry_values: [[true, false, ...], ...]}
///     robot_state: {joint_state: {name: [...], position: [...]}}
///
/// - Primitive types (shape_msgs/SolidPrimitive) by name (`box`, `sphere`, `cylinder`, any
///   case) or number (1, 2, 3): box dimensions [x, y, z] (full sides), sphere [radius],
///   cylinder [height, radius] (MoveIt's order, along z). Cones (4) are refused.
/// - A position is [x, y, z] or {x:, y:, z:}; an orientation a quaternion [x, y, z, w] (ROS's
///   order) or {x:, y:, z:, w:}; its norm must be within 1e-3 of 1 (then normalized). A
///   missing orientation is the identity. An object's `pose`, if present, is composed:
///   X_BO = pose * primitive_pose.
/// - An object with one shape becomes an obstacle named by its `id`; with several, the
///   obstacles are `id`, `id/1`, `id/2`, ... (primitives first, then meshes, in file order).
/// - Meshes (shape_msgs/Mesh, vertices [x, y, z] or {x:, y:, z:}) are inline in the YAML, and a
///   CollisionWorld loads meshes from files: they are written as binary STL (single precision)
///   into MoveItSceneOptions::mesh_dir, named by a hash of their content; without a mesh_dir a
///   scene with meshes is refused.
/// - Refused by name: `robot_state.attached_collision_objects` not empty, a `world.octomap`
///   with data, `planes` on an object, an `operation` other than ADD (REMOVE, APPEND, MOVE),
///   a `header.frame_id` that is not a base frame, a `header` or `robot_state` that is not a
///   map, a name given twice in `entry_names`, an inline mesh whose triangles all have zero
///   area (it could never collide).
/// - The file is read whole or refused (what yaml-cpp's tree would hide): a key given twice in
///   a map (two `world:`, two `id:`), a second YAML document (`---`), an alias (`*name`: MoveIt
///   never writes them, and each would be expanded into obstacles of its own), a key that is
///   not a scalar, nesting deeper than 64 lists and maps. Strings (ids, names, frames) are
///   UTF-8 text, not `!!binary`.
/// Errors (cyclik::Error) name the file, the object (`collision object 'id'`) and the YAML line
/// and column.

#include <string>
#include <utility>
#include <vector>

#include "cyclik/collision/allowed_collision_matrix.hpp"
#include "cyclik/collision/collision_world.hpp"

namespace cyclik {

class CollisionModel;

/// How loadMoveItScene() reads.
struct MoveItSceneOptions {
  /// Where inline meshes are written as STL files (an existing directory); empty: refused.
  std::string mesh_dir;
  /// Frame ids taken as the robot's base frame B (an empty frame_id is B too).
  std::vector<std::string> base_frames = {"world"};
};

/// What a PlanningScene file holds that cyclik uses.
struct MoveItScene {
  std::string name;      ///< the scene's `name`
  CollisionWorld world;  ///< its collision objects (world.source() is the file)
  /// The scene's allowed_collision_matrix: the pairs (a, b) marked true, a before b in
  /// entry_names, each once (apply them with allowCollisions()).
  std::vector<std::pair<std::string, std::string>> allowed_pairs;
  /// robot_state.joint_state (empty if there is none).
  std::vector<std::string> joint_names;
  std::vector<double> joint_positions;
};

/// Reads a PlanningScene YAML file. @throws cyclik::Error as described above, and naming the
/// file if it cannot be read.
MoveItScene loadMoveItScene(const std::string& path, const MoveItSceneOptions& options = {});
/// The same from text.
MoveItScene parseMoveItScene(const std::string& text, const MoveItSceneOptions& options = {},
                             const std::string& source_name = "<string>");

/// `acm` with the pairs allowed (reason kUser); pairs naming a link it does not hold (links
/// without geometry) are skipped and, if `skipped` is given, appended to it.
AllowedCollisionMatrix allowCollisions(
    AllowedCollisionMatrix acm, const std::vector<std::pair<std::string, std::string>>& pairs,
    std::vector<std::pair<std::string, std::string>>* skipped = nullptr);

/// The model's allowed-collision matrix with the SRDF's `<disable_collisions link1= link2=
/// reason=>` pairs added: reason "Adjacent" as kAdjacent, "Never" as kNever, "Always" as
/// kAlways, any other ("Default", "User", ...) as kUser. Other SRDF elements are ignored.
/// A pair naming a URDF link without geometry has no effect; it is appended to `skipped` if
/// given.
/// @throws cyclik::Error naming the file and the line of the element for XML errors, a missing
/// attribute, a link that is not a link of the robot, a link paired with itself, or a `<robot
/// name=>` other than the model's robot.
AllowedCollisionMatrix loadSrdfAllowedCollisions(
    const CollisionModel& model, const std::string& path,
    std::vector<std::pair<std::string, std::string>>* skipped = nullptr);
/// The same from text.
AllowedCollisionMatrix parseSrdfAllowedCollisions(
    const CollisionModel& model, const std::string& text, const std::string& source_name,
    std::vector<std::pair<std::string, std::string>>* skipped = nullptr);

}  // namespace cyclik
