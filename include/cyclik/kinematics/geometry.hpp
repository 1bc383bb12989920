#pragma once

/// The geometry of a robot as a plain description (shapes per link), the input of
/// cyclik::collision: for every link, the KinematicModel frame it moves with, the joints off the
/// chain between that frame and the link, and its geometry elements (primitives, or meshes with
/// their files resolved); and the shapes of obstacles. Eigen only: loadUrdfGeometry()
/// (cyclik/urdf/urdf_collision.hpp) reads it from a URDF, scenes and code build it directly.

#include <map>
#include <string>
#include <vector>

#include "cyclik/kinematics/joint.hpp"
#include "cyclik/kinematics/types.hpp"

namespace cyclik {

/// The kinds of geometry (URDF's four).
enum class ShapeType { kBox, kCylinder, kSphere, kMesh };

/// "box", "cylinder", "sphere" or "mesh".
const char* shapeTypeName(ShapeType type);

/// A primitive or a mesh in its own frame S, in URDF's conventions: a box centred on S with full
/// side lengths `size`; a cylinder of `radius` and `length` centred on S along its z axis; a
/// sphere of `radius` centred on S; a mesh file whose vertices (in S) are multiplied per axis by
/// `scale`. Lengths in metres.
struct ShapeDescription {
  ShapeType type = ShapeType::kBox;
  Vector3d size = Vector3d::Zero();   ///< box: full side lengths
  double radius = 0.0;                ///< cylinder, sphere
  double length = 0.0;                ///< cylinder
  std::string mesh_uri;               ///< mesh: the URI as written (URDF filename, scene "uri")
  std::string mesh_path;              ///< mesh: the file it resolved to (absolute, canonical)
  Vector3d scale = Vector3d::Ones();  ///< mesh: per-axis scale, non-zero (negative: mirrored)

  static ShapeDescription box(const Vector3d& size);
  static ShapeDescription cylinder(double radius, double length);
  static ShapeDescription sphere(double radius);
  /// A mesh file given by its path (used as both URI and resolved path).
  static ShapeDescription mesh(const std::string& path, const Vector3d& scale = Vector3d::Ones());
};

/// A URDF joint off the kinematic chain between a chain frame and a link below it, e.g. the
/// Panda's finger joints below panda_hand, or the Robotiq 2F-85's mimic joints on the side the
/// chain does not take. Its value is either driven by a chain actuator through `<mimic>`
/// (theta = multiplier * theta_actuator + offset, transitively through other mimic joints) or
/// fixed at `value`.
struct BranchJoint {
  std::string name;
  /// The joint frame J in the previous moving frame (the chain frame F for the first branch
  /// joint), fixed joints before it folded in.
  Isometry3d X_PJ = Isometry3d::Identity();
  JointMotion motion = RevoluteMotion{Vector3d::UnitZ()};
  int actuator = -1;  ///< KinematicModel actuator that drives it, or -1 (fixed at `value`)
  double multiplier = 1.0;
  double offset = 0.0;
  double value = 0.0;  ///< rad or m, when actuator < 0
};

/// One `<collision>` (or `<visual>`) element of a link.
struct GeometryElement {
  int index = 0;     ///< position among the link's elements of that kind, from 0
  std::string name;  ///< the element's name attribute (often empty)
  Isometry3d X_LS = Isometry3d::Identity();  ///< the shape frame S in the link frame L
  ShapeDescription shape;
};

/// A URDF link and how it moves with the chain. Its pose in the base frame B is
/// X_BL = X_BF * [X_PJ_1 * X_JM(theta_1)] * ... * [X_PJ_k * X_JM(theta_k)] * X_ML,
/// with F = model.frames()[frame] and the branch joints 1..k (none for a link on the chain or
/// rigidly attached to it).
struct LinkGeometry {
  std::string link;
  std::string parent_link;  ///< the URDF parent link; empty for the chain's base
  int frame = 0;            ///< index into KinematicModel::frames() of the chain frame F
  std::vector<BranchJoint> branch;
  Isometry3d X_ML = Isometry3d::Identity();  ///< L in the last branch joint's moving frame (or F)
  std::vector<GeometryElement> elements;     ///< may be empty
};

/// The geometry of the whole robot: every link of the URDF from its root W (the world frame),
/// parents before children.
///
/// Links below the chain's base B move with q (on the chain, or through branch joints off it).
/// Every other link (above the base, e.g. a mobile base under an arm's torso, or beside the path
/// from the root to it, e.g. the other arm or the head) stands still at its joint values: it is
/// rigidly attached to B (frame = the base frame, no branch joints), and B stands in W at X_WB,
/// the forward kinematics of the joints from the root to B at their values.
///
/// For a chain through a common ancestor (UrdfChain with the base not above the tip, e.g. from
/// one arm's tool to the other's) the base moves with q, so the geometry is anchored instead:
/// `anchor_frame` is the model frame of the common ancestor N, X_WN the pose of A in W (joints
/// above A at their joint_values or 0). Links above A, or beside the path from the root to A,
/// are rigidly attached to A (frame = anchor_frame, no branch joints). A link's pose in W is
/// X_WN * X_BN(q)^-1 * X_BL(q).
struct RobotGeometry {
  std::string source;   ///< the URDF file (or the source name given for a string)
  std::string robot;    ///< the URDF robot name
  bool visual = false;  ///< read from `<visual>` rather than `<collision>` elements
  std::vector<LinkGeometry> links;
  int anchor_frame = -1;    ///< model frame of the common ancestor N; -1: not anchored (W = B)
  std::string anchor_link;  ///< the URDF link A (anchored geometry only)
  std::string world_link;   ///< the URDF root link W
  Isometry3d X_WN = Isometry3d::Identity();  ///< A in W (anchored geometry only)
  Isometry3d X_WB = Isometry3d::Identity();  ///< the base B in W (geometry not anchored)
  /// The joints off the chain that move and follow no chain joint (neither fixed nor mimic),
  /// at the values they stand at (UrdfGeometryOptions::joint_values, or 0 moved into the limits).
  std::map<std::string, double> held_joints;
  /// What was read otherwise than written, one sentence each (a joint off the chain whose
  /// `<mimic>` names a joint the URDF lacks: held at its own value).
  std::vector<std::string> warnings;
  /// Links with geometry left out on request (UrdfGeometryOptions::excluded_links): they are in
  /// `links` without elements.
  std::vector<std::string> excluded_links;
};

}  // namespace cyclik
