#pragma once

/// One way in: a robot from its files as MoveIt's users give them (URDF, SRDF, a planning group
/// or a chain, package directories, the values of the joints that are not planned). PlanningSetup,
/// every `cyclik` command, the batch jobs and Python load robots through loadRobot().
///
/// The robot is the whole URDF tree in the world frame W: the URDF root, named also by the SRDF
/// virtual joint's parent frame (a virtual joint stands at the identity, as in MoveIt's default
/// state). What is planned is the chain of the group (or the chain from `chain`); every other
/// joint stands at its value in `joint_values` (0 moved into its limits when not given), and
/// every link with geometry is checked, wherever it is, unless named in `excluded_links`.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cyclik/collision/collision_model.hpp"
#include "cyclik/collision/moveit_scene.hpp"

namespace cyclik {

/// The files and choices that make a robot.
struct RobotDescription {
  std::string urdf;  ///< the URDF file (required)
  /// The SRDF file: its planning groups, virtual joint and disable_collisions pairs (the
  /// allowed-collision matrix). Empty: no SRDF (the matrix is sampled, or read from acm_file).
  std::string srdf;
  /// The SRDF planning group to plan: one chain (resolvePlanningGroup() in cyclik/urdf/srdf.hpp;
  /// its tip is the tool of Cartesian goals), whose chain moves exactly the group's variables;
  /// or a group of two chain subgroups (two arms, Baxter's both_arms), planned as the chain from
  /// the first one's tip through their common ancestor to the second one's tip (an anchored
  /// model: its variables in that chain's order; for joint goals). Empty: the chain of base_link
  /// and tip_link.
  std::string group;
  /// The chain to plan when there is no group: its base and tip links (empty: the URDF root,
  /// and the only leaf below the base; as UrdfChain in cyclik/urdf/urdf_loader.hpp).
  std::string base_link;
  std::string tip_link;
  /// Directories that hold ROS packages for `package://` mesh URIs; empty: the URDF's own
  /// directory and its parent (a package named like a folder beside the URDF, as the MBM Fetch's
  /// `package://meshes/...`, or the URDF inside its package).
  std::vector<std::string> package_dirs;
  /// Values (rad or m) of joints that are not planned, by joint name (a start state's values of
  /// the other joints). Joints the URDF lacks, fixed joints, mimic joints and joints of the
  /// planned chain are refused by name; see heldValues() for what else may be given.
  std::map<std::string, double> joint_values;
  /// Links whose geometry is left out of collision checking (LoadedRobot::warnings says so).
  std::vector<std::string> excluded_links;
  /// SRDF disable_collisions pairs naming links the URDF lacks: skipped with one warning in
  /// LoadedRobot::warnings (false, as MoveIt does) or refused (true).
  bool strict_srdf = false;
  /// An allowed-collision matrix file (allowed_collision_matrix.hpp) whose pairs are added to
  /// the adjacent pairs (and to the SRDF's); empty: none.
  std::string acm_file;
  /// Without an SRDF or acm_file, the matrix is sampled (generateAllowedCollisionMatrix) with
  /// this many configurations from this seed; 0 samples: the adjacent pairs only.
  int acm_samples = 2000;
  std::uint64_t acm_rng_seed = 1;
};

/// A robot loaded by loadRobot().
struct LoadedRobot {
  std::shared_ptr<const CollisionModel> model;  ///< the kinematics of the planned chain inside
  std::string group;        ///< the planning group ("" when a chain was given)
  std::string world_frame;  ///< the name of W: the SRDF virtual joint's parent, else the root
  /// The joints that are not planned and move, each at the value it stands at.
  std::map<std::string, double> held_values;
  /// The links that stand still in W (not moved by the planned joints), with their pose X_WL.
  std::map<std::string, Isometry3d> fixed_links;
  /// The links the planned joints move.
  std::vector<std::string> moving_links;
  /// What was left out or changed, one sentence each (SRDF pairs naming links the URDF lacks,
  /// excluded links): for the caller to print.
  std::vector<std::string> warnings;

  /// MoveItSceneOptions whose frames are this robot's: W by its names ("world", the root, the
  /// virtual joint's parent), the fixed links; the moving links refused as attached objects.
  MoveItSceneOptions sceneOptions(const std::string& mesh_dir = "") const;
};

/// Loads a robot. @throws cyclik::Error naming the file and the element (or the
/// RobotDescription field) for what the URDF, SRDF and mesh loaders refuse, an unknown group, a
/// group that is not one chain, a held value for a joint that cannot hold one or outside its
/// limits, and an unknown excluded link.
LoadedRobot loadRobot(const RobotDescription& description);

/// The values of `names`/`positions` (a MoveIt joint state) for the joints that `robot` holds:
/// the planned chain's variables are left out (they are the start), joints the URDF does not
/// move (fixed, or absent) are listed in `ignored`. @throws std::invalid_argument if the sizes
/// differ.
std::map<std::string, double> heldValuesOf(const LoadedRobot& robot,
                                           const std::vector<std::string>& names,
                                           const std::vector<double>& positions,
                                           std::vector<std::string>* ignored = nullptr);

}  // namespace cyclik
