#pragma once

/// MoveIt's files: a `moveit_msgs/PlanningScene` as YAML (what MoveIt and MotionBenchMaker write)
/// into a CollisionWorld, and the `disable_collisions` pairs of an SRDF into an
/// AllowedCollisionMatrix (the SRDF's groups: cyclik/urdf/srdf.hpp).
///
/// PlanningScene YAML, what is read (every other key is ignored; keys in any order):
///
///     world:
///       collision_objects:
///         - id: table
///           header: {frame_id: world}              # optional: see MoveItSceneOptions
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
///   a `header.frame_id` that is neither a world frame nor a fixed frame (a frame that moves
///   with the planned joints is named as such: the object would be an attached object),
///   a `header` or `robot_state` that is not a map, a name given twice in `entry_names`, an
///   inline mesh whose triangles all have zero area (it could never collide).
/// - The file is read whole or refused (what yaml-cpp's tree would hide): a key given twice in
///   a map (two `world:`, two `id:`), a second YAML document (`---`), an alias (`*name`: MoveIt
///   never writes them, and each would be expanded into obstacles of its own), a key that is
///   not a scalar, nesting deeper than 64 lists and maps. Strings (ids, names, frames) are
///   UTF-8 text, not `!!binary`.
/// Errors (cyclik::Error) name the file, the object (`collision object 'id'`) and the YAML line
/// and column.

#include <map>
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
  /// Frame ids that name the world frame W, in which the robot model places its links (an
  /// empty frame_id is W too). loadRobot() gives the URDF root and the SRDF virtual joint's
  /// parent frame (sceneOptionsFor() in cyclik/collision/robot_loader.hpp).
  std::vector<std::string> world_frames = {"world"};
  /// Other frames an object may be given in, with their pose X_WF: links that stand still in W.
  std::map<std::string, Isometry3d> fixed_frames;
  /// Links that move with the planned joints: an object in one of them is refused by name.
  std::vector<std::string> moving_frames;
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

/// How loadSrdfAllowedCollisions() reads.
struct SrdfCollisionOptions {
  /// Refuse a pair that names a link the robot model lacks (isUrdfLink()) instead of skipping
  /// it with a warning as MoveIt does.
  bool strict = false;
};

/// The model's allowed-collision matrix with the SRDF's `<disable_collisions link1= link2=
/// reason=>` pairs added: reason "Adjacent" as kAdjacent, "Never" as kNever, "Always" as
/// kAlways, any other ("Default", "User", ...) as kUser. The SRDF is read by parseSrdf()
/// (cyclik/urdf/srdf.hpp), with its checks; its other elements are not used here.
///
/// - A pair naming a link that is not a link of the model (CollisionModel::isUrdfLink()) is
///   skipped, as MoveIt skips it: one warning appended to `warnings` counts and names them all
///   ("fetch.srdf: 87 of 162 disable_collisions pairs name 7 links the URDF lacks, skipped:
///   bellows_link2, estop_link, ..."); with `options.strict` the first is refused.
/// - A pair naming a URDF link without geometry has no effect; it is appended to `skipped`.
/// - The SRDF reader's warnings (SrdfModel::warnings) are appended to `warnings` too.
/// Nothing is printed: a caller that passes no `warnings` does not learn of skipped pairs.
/// @throws cyclik::Error naming the file, the element and its line for what parseSrdf()
/// refuses, a link paired with itself, a `<robot name=>` other than the model's robot, and (in
/// strict mode) a pair naming a link the model lacks.
AllowedCollisionMatrix loadSrdfAllowedCollisions(
    const CollisionModel& model, const std::string& path,
    std::vector<std::pair<std::string, std::string>>* skipped = nullptr,
    std::vector<std::string>* warnings = nullptr, const SrdfCollisionOptions& options = {});
/// The same from text.
AllowedCollisionMatrix parseSrdfAllowedCollisions(
    const CollisionModel& model, const std::string& text, const std::string& source_name,
    std::vector<std::pair<std::string, std::string>>* skipped = nullptr,
    std::vector<std::string>* warnings = nullptr, const SrdfCollisionOptions& options = {});

}  // namespace cyclik
