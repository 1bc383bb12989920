#pragma once

/// The immutable collision model of a robot (the Model half of the Model/Data split): the FCL
/// geometry of every link, meshes loaded once and shared, and the allowed-collision matrix.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cyclik/collision/allowed_collision_matrix.hpp"
#include "cyclik/collision/fcl_fwd.hpp"
#include "cyclik/kinematics/geometry.hpp"
#include "cyclik/kinematics/kinematic_data.hpp"
#include "cyclik/kinematics/kinematic_model.hpp"
#include "cyclik/kinematics/types.hpp"

namespace cyclik {

struct UrdfGeometryOptions;  // cyclik/urdf/urdf_collision.hpp

/// A link with geometry.
struct CollisionLink {
  std::string name;
  /// The nearest ancestor link with geometry (index into CollisionModel::links()), -1 if none:
  /// the two are adjacent.
  int parent = -1;
  /// The KinematicModel frame the link moves with.
  int frame = 0;
  /// The joints off the chain between that frame and the link (see LinkGeometry).
  std::vector<BranchJoint> branch;
  Isometry3d X_ML = Isometry3d::Identity();
  /// True if a branch joint follows a chain actuator (the pose is recomputed per state);
  /// otherwise the link is rigidly attached to its frame.
  bool driven_branch = false;
};

/// One geometry of a link (a URDF `<collision>` element).
struct RobotShape {
  int link = 0;     ///< index into CollisionModel::links()
  int element = 0;  ///< index of its `<collision>` element in the link
  ShapeDescription description;
  Isometry3d X_LS = Isometry3d::Identity();  ///< the geometry frame in the link frame
  /// The FCL geometry: Boxd, Cylinderd, Sphered, or a shared MeshGeometry (BVHModel<OBBRSS>).
  /// Never modified after the model is built.
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
};

/// The collision model. Build it with loadCollisionModel() or buildCollisionModel(); it starts
/// with the adjacency matrix (adjacentLinksMatrix()). Copies share the meshes. Per-thread state
/// lives in CollisionData.
class CollisionModel {
 public:
  /// The kinematic model it was built for (a copy).
  const KinematicModel& kinematics() const { return kinematics_; }
  const std::string& source() const { return source_; }
  const std::string& robotName() const { return robot_; }

  /// The links with geometry, parents before children.
  const std::vector<CollisionLink>& links() const { return links_; }
  const CollisionLink& link(int i) const { return links_.at(static_cast<size_t>(i)); }
  /// Index of a link with geometry. @throws std::invalid_argument if there is none.
  int linkIndex(const std::string& name) const;
  /// -1 if there is no link with geometry of that name.
  int findLink(const std::string& name) const;
  /// True if `name` is a link of the URDF (the whole tree), with or without geometry.
  bool isUrdfLink(const std::string& name) const;
  /// Links with geometry that the caller left out (UrdfGeometryOptions::excluded_links).
  const std::vector<std::string>& excludedLinks() const { return excluded_links_; }

  const std::vector<RobotShape>& shapes() const { return shapes_; }
  /// Number of distinct mesh files (file and scale) loaded; shapes share them.
  int numMeshes() const { return num_meshes_; }

  const AllowedCollisionMatrix& allowedCollisions() const { return acm_; }
  /// A copy with another matrix (over the same links, in the order of links()).
  /// @throws std::invalid_argument if the matrix's links differ.
  CollisionModel withAllowedCollisions(const AllowedCollisionMatrix& acm) const;

  /// The shape pairs (i < j) self-collision queries check: different links whose pair the
  /// matrix does not allow.
  const std::vector<std::pair<int, int>>& selfCheckPairs() const { return self_pairs_; }

  /// The world frame W is the URDF root (worldLink()); obstacles and placements are in W.
  /// -1, or for a chain through a common ancestor (see RobotGeometry) the KinematicModel frame
  /// of that ancestor N: the model is anchored, the chain's base B moves with q.
  int anchorFrame() const { return anchor_frame_; }
  bool anchored() const { return anchor_frame_ >= 0; }
  /// The pose of A in W (identity when not anchored).
  const Isometry3d& X_WN() const { return X_WN_; }
  /// The pose of the base B in W when not anchored: the joints from the root to B at their
  /// values (identity when B is the root, and for an anchored model).
  const Isometry3d& X_WB() const { return X_WB_; }
  /// True if W and B are one frame for every q (not anchored, X_WB the identity).
  bool baseIsWorld() const { return base_is_world_; }
  /// The URDF link of W: the root (or the chain's base for a geometry built without one).
  const std::string& worldLink() const { return world_link_; }

  /// X_MS: shape i in the moving frame of KinematicModel actuator actuatorOf(i) (-1: the base
  /// frame), valid for shapes of links without a driven branch.
  const Isometry3d& shapeInActuator(int i) const { return X_MS_[static_cast<size_t>(i)]; }
  int actuatorOf(int i) const { return shape_actuator_[static_cast<size_t>(i)]; }

 private:
  friend CollisionModel buildCollisionModel(const KinematicModel& kinematics,
                                            const RobotGeometry& geometry);
  explicit CollisionModel(const KinematicModel& kinematics) : kinematics_(kinematics) {}
  void updatePairs();

  KinematicModel kinematics_;
  std::string source_;
  std::string robot_;
  std::vector<CollisionLink> links_;
  std::vector<std::string> urdf_links_;  // sorted
  std::vector<RobotShape> shapes_;
  std::vector<Isometry3d> X_MS_;
  std::vector<int> shape_actuator_;
  int num_meshes_ = 0;
  int anchor_frame_ = -1;
  Isometry3d X_WN_ = Isometry3d::Identity();
  Isometry3d X_WB_ = Isometry3d::Identity();
  bool base_is_world_ = true;
  std::string world_link_;
  std::vector<std::string> excluded_links_;
  AllowedCollisionMatrix acm_;
  std::vector<std::pair<int, int>> self_pairs_;
};

/// The FCL model of a robot geometry description (loadUrdfGeometry()): boxes, cylinders and
/// spheres as FCL primitives, meshes through loadMesh() (each file and scale loaded once).
/// Links without geometry are left out of links().
/// @throws cyclik::Error naming the description's file and the link's `<collision>` element
/// when a mesh cannot be loaded (missing, unreadable, corrupt, empty) or a size is not positive.
CollisionModel buildCollisionModel(const KinematicModel& kinematics, const RobotGeometry& geometry);

/// loadUrdfGeometry() then buildCollisionModel(). The options (UrdfGeometryOptions) are declared
/// in cyclik/urdf/urdf_collision.hpp, which cyclik::collision does not include in its headers.
CollisionModel loadCollisionModel(const std::string& urdf_path, const KinematicModel& kinematics);
CollisionModel loadCollisionModel(const std::string& urdf_path, const KinematicModel& kinematics,
                                  const UrdfGeometryOptions& options);

/// X_WB: the chain's base frame B in the model's world frame W at the state of
/// `kinematic_data`: X_WN * X_BN(q)^-1 for an anchored model, the constant X_WB() otherwise.
/// @pre forwardKinematics(model.kinematics(), kinematic_data, q) was called.
Isometry3d worldFromBase(const CollisionModel& model, const KinematicData& kinematic_data);

/// X_WL of link `link` (an index into model.links()) at the state of `kinematic_data`, in the
/// model's world frame W.
/// @pre forwardKinematics(model.kinematics(), kinematic_data, q) was called.
Isometry3d linkPlacement(const CollisionModel& model, const KinematicData& kinematic_data,
                         int link);

/// W for a motion check's resolution (JointStateSpace::setReach()): the chain's length from its
/// first joint to its tip plus the farthest any moving shape reaches from the frame that carries
/// it (its bounding sphere), so that no point the variables move lies farther than W from any
/// joint of the chain: the hand and fingers below an arm group's tip count too.
double robotReach(const CollisionModel& model);

/// X_WG of shape `shape` at the state of `kinematic_data` (the pose its FCL object gets).
Isometry3d shapePlacement(const CollisionModel& model, const KinematicData& kinematic_data,
                          int shape);

}  // namespace cyclik
