#pragma once

/// The world around the robot: obstacles (primitives and meshes with poses) built in code or read
/// from a scene file.
///
/// Scene file format (JSON, RFC 8259, UTF-8, a leading byte order mark allowed; version 1). Poses
/// are in the robot's base frame B (for an anchored CollisionModel, a chain through a common
/// ancestor: its world frame, the URDF root; see CollisionModel::anchored()); lengths in metres,
/// angles in radians:
///
///     {
///       "cyclik_scene": 1,
///       "obstacles": [
///         {"name": "table", "box": {"size": [1.2, 0.8, 0.04]}, "xyz": [0.5, 0, -0.03]},
///         {"name": "post", "cylinder": {"radius": 0.04, "length": 0.8},
///          "xyz": [0.6, 0.4, 0.4], "rpy": [0, 0, 0.5]},
///         {"name": "ball", "sphere": {"radius": 0.08}, "xyz": [0.5, -0.3, 0.6]},
///         {"name": "bracket", "mesh": {"uri": "meshes/bracket.stl", "scale": [0.001, 0.001,
///         0.001]},
///          "xyz": [0.4, 0, 0.3], "quaternion": [1, 0, 0, 0], "allowed_links": ["panda_hand"]}
///       ]
///     }
///
/// - The top level is an object with exactly the keys `cyclik_scene` (the number 1) and
///   `obstacles` (an array, possibly empty).
/// - An obstacle is an object with `name` (a non-empty string, unique in the scene), exactly one
///   geometry key, and optionally `xyz` (3 numbers, default 0), one of `rpy` (roll, pitch, yaw
///   about the fixed x, y, z axes: R = Rz(yaw) Ry(pitch) Rx(roll), as URDF) or `quaternion`
///   ([w, x, y, z], normalized on reading, not zero), and `allowed_links` (names of robot links
///   allowed to touch it, e.g. the base on its table).
/// - Geometries (as URDF): `box` {`size`: 3 full side lengths}, `cylinder` {`radius`,
///   `length`} along z, `sphere` {`radius`}, `mesh` {`uri`, optional `scale`: 3 numbers,
///   default 1}; sizes, radii and lengths positive, scales non-zero (negative: mirrored). A
///   mesh `uri` is resolved as in URDFs (resolveResourceUri()): relative to the scene file's
///   directory, `file://`, or
///   `package://` against SceneOptions::package_dirs, and must lie inside those directories.
/// - Any other key, a missing one, a wrong type or a duplicate key is an error. Numbers must be
///   finite; strings (names among them) valid UTF-8; nesting at most 64 levels deep.
/// saveScene() writes this format, one obstacle a line, with `xyz` and `quaternion` and numbers
/// in a form that reads back to the same double, so loading what it wrote gives the same world.

#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "cyclik/collision/fcl_fwd.hpp"
#include "cyclik/kinematics/geometry.hpp"
#include "cyclik/kinematics/types.hpp"

namespace cyclik {

/// An obstacle: a shape at a pose in the robot's base frame B.
struct Obstacle {
  std::string name;
  ShapeDescription shape;
  Isometry3d X_BO = Isometry3d::Identity();  ///< the shape's frame O in the base frame
  std::vector<std::string> allowed_links;    ///< robot links allowed to touch it
};

/// The obstacles of a scene, with their FCL geometry (meshes of the same file and scale shared).
/// Build it single-threaded; afterwards it is read-only for CollisionData.
class CollisionWorld {
 public:
  CollisionWorld() = default;

  /// Adds an obstacle. A mesh is loaded from shape.mesh_path (shape.mesh_uri is what
  /// saveScene() writes; empty: the path).
  /// @return its index.
  /// @throws cyclik::Error naming the obstacle for an empty or duplicate name, a name, allowed
  /// link or mesh uri that is not UTF-8 (a scene file could not hold it), a size that is not
  /// positive and finite, a non-finite pose, or a mesh that cannot be loaded.
  int add(Obstacle obstacle);
  int addBox(const std::string& name, const Vector3d& size, const Isometry3d& X_BO);
  int addCylinder(const std::string& name, double radius, double length, const Isometry3d& X_BO);
  int addSphere(const std::string& name, double radius, const Isometry3d& X_BO);
  int addMesh(const std::string& name, const std::string& path, const Vector3d& scale,
              const Isometry3d& X_BO);

  int size() const { return static_cast<int>(obstacles_.size()); }
  bool empty() const { return obstacles_.empty(); }
  const std::vector<Obstacle>& obstacles() const { return obstacles_; }
  const Obstacle& obstacle(int i) const { return obstacles_.at(static_cast<size_t>(i)); }
  /// Index by name, or -1.
  int find(const std::string& name) const;
  const std::shared_ptr<fcl::CollisionGeometryd>& geometry(int i) const {
    return geometries_.at(static_cast<size_t>(i));
  }

  /// The scene file it was read from (empty when built in code); named in errors.
  const std::string& source() const { return source_; }
  void setSource(std::string source) { source_ = std::move(source); }

 private:
  std::vector<Obstacle> obstacles_;
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> geometries_;
  std::unordered_map<std::string, int> index_;  ///< obstacles by name
  std::string source_;
};

/// Where a scene's mesh URIs may point.
struct SceneOptions {
  /// Directories holding ROS packages for `package://` URIs (see UrdfGeometryOptions).
  std::vector<std::string> package_dirs;
};

/// Reads a scene file. @throws cyclik::Error naming the file, the obstacle and the line and column
/// of the value at fault (for a JSON syntax error: its line and column, and the way to the value
/// being read, as `obstacles[2].name`) for anything the format above does not allow, and for
/// meshes that cannot be resolved or loaded.
CollisionWorld loadScene(const std::string& path, const SceneOptions& options = {});
/// The same from text; relative mesh URIs resolve against `base_dir`.
CollisionWorld parseScene(const std::string& text, const SceneOptions& options,
                          const std::string& source_name, const std::string& base_dir);

/// The world in the scene format.
std::string formatScene(const CollisionWorld& world);
/// Writes formatScene(world) to `path`. @throws cyclik::Error(path, ...) if it cannot.
void saveScene(const CollisionWorld& world, const std::string& path);

}  // namespace cyclik
