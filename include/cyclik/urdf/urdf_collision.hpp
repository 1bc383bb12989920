#pragma once

/// Reads the geometry description (cyclik/kinematics/geometry.hpp) of a whole URDF robot: for
/// every link, the frame of the KinematicModel it moves with (links that do not lie below the
/// chain's base stand still, attached to the base), the joints off the chain between that frame
/// and the link, and its `<collision>` (or `<visual>`) elements with mesh paths resolved. No
/// urdfdom, FCL or assimp type appears here.

#include <map>
#include <string>
#include <vector>

#include "cyclik/kinematics/geometry.hpp"
#include "cyclik/kinematics/kinematic_model.hpp"

namespace cyclik {

/// What loadUrdfGeometry() reads and how it finds mesh files.
struct UrdfGeometryOptions {
  /// Directories that hold ROS packages: `package://pkg/path` is looked up as
  /// `<dir>/pkg/path` in each, in order. They are also the roots a mesh may be in (with the
  /// URDF's own directory): see resolveResourceUri().
  std::vector<std::string> package_dirs;
  /// Read the `<visual>` elements instead of the `<collision>` elements.
  bool visual = false;
  /// Values (rad or m) of joints off the chain that no chain joint drives through `<mimic>`,
  /// by joint name: below the chain (fingers), above its base (a torso under an arm) or beside
  /// it (the other arm, the head). A joint not listed stands at 0 moved into its limits (the
  /// Panda's fingers: 0, closed). Mimic joints follow their leader.
  std::map<std::string, double> joint_values;
  /// Links whose geometry is left out, by name (the only way a link with geometry leaves the
  /// model; RobotGeometry::excluded_links lists those that had geometry, for the caller to say).
  std::vector<std::string> excluded_links;
};

/// The geometry of the URDF file `path` for a model loaded from the same file (loadUrdfModel()
/// with any base and tip): which links there are, the chain frame each moves with (the
/// model's frames are the chain's links), the joints off the chain, and every `<collision>`
/// element with its mesh file resolved (the file must exist; it is not read here).
///
/// @throws cyclik::Error naming the file and the element (link, `<collision>` element, joint)
/// for: what loadUrdfModel() rejects; a model whose frames are not links of this URDF; a
/// geometry urdfdom cannot read (an unsupported `<capsule>`, a `<mesh>` without filename);
/// non-finite or non-positive sizes, radii or lengths, zero mesh scales; a mesh URI that cannot be
/// resolved or resolves outside the allowed directories; an unknown joint or a value outside
/// the limits in options.joint_values; an unknown link in options.excluded_links.
RobotGeometry loadUrdfGeometry(const std::string& path, const KinematicModel& model,
                               const UrdfGeometryOptions& options = {});

/// The same from a URDF document in memory. Relative mesh URIs resolve against `base_dir`
/// (which is also an allowed root); `source_name` stands for the file in messages.
RobotGeometry loadUrdfGeometryFromString(const std::string& xml, const KinematicModel& model,
                                         const UrdfGeometryOptions& options,
                                         const std::string& source_name,
                                         const std::string& base_dir);

/// Resolves a mesh URI to an existing file, as ROS tools and Pinocchio do:
/// - `package://pkg/rest`: `<dir>/pkg/rest` for the first `dir` in `package_dirs` that has it;
/// - `file:///abs/path` (or `file://rel/path`, relative to `base_dir`);
/// - a plain path, absolute or relative to `base_dir`;
/// - any other scheme (`http://`, `model://`) is refused.
/// The file, with symbolic links and `..` resolved, must lie inside `base_dir` or one of
/// `package_dirs`; a URI that resolves outside them is refused.
/// @return the canonical absolute path.
/// @throws cyclik::Error(source, element, ...) when it cannot be resolved or is refused.
std::string resolveResourceUri(const std::string& uri, const std::string& base_dir,
                               const std::vector<std::string>& package_dirs,
                               const std::string& source, const std::string& element);

}  // namespace cyclik
