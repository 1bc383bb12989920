#pragma once

/// The independent check of a planned path, for benchmarks and datasets (bench/planners/
/// mbm_bench, `cyclik batch plan`): not the planner's own validity checker or motion validator
/// but the exact mesh check (FCL, the model's allowed-collision matrix) of every state, every
/// motion re-checked at finer steps than the planner's, the joint limits, the start and the goal
/// (joint values, or the tool pose).

#include <memory>
#include <string>
#include <vector>

#include "cyclik/collision/collision_data.hpp"
#include "cyclik/collision/collision_model.hpp"
#include "cyclik/collision/collision_world.hpp"
#include "cyclik/kinematics/kinematic_data.hpp"
#include "cyclik/planners/joint_state_space.hpp"

namespace cyclik::planners {

/// Tolerances of PathChecker.
struct PathCheckOptions {
  double start_tolerance = 1e-9;       ///< per joint, the first state against the start
  double joint_goal_tolerance = 1e-6;  ///< per joint, the last state against a joint goal
  double position_tolerance = 1e-4;    ///< m, the tool's final position against a pose goal
  double orientation_tolerance = 1e-4; ///< rad, the same for the orientation
  double limit_tolerance = 1e-9;       ///< how far outside the joint limits a state may be
  /// Each motion is checked at `refinement` times the segment count the planner's motion
  /// validator uses for it (JointStateSpace::validSegmentCount()).
  unsigned refinement = 10;
};

/// Checks paths in one world; not thread-safe (one per thread: it owns a CollisionData).
class PathChecker {
 public:
  /// `model` must outlive the checker; `world` is copied into its CollisionData.
  PathChecker(const CollisionModel& model, const CollisionWorld& world,
              const PathCheckOptions& options = {});

  /// Why `path` (start first) is not a valid motion from `start` to the joint goal `q_goal` in
  /// `space` (the planner's, for the motion resolution); empty if it is.
  std::string checkToJoints(const std::vector<VectorXd>& path, const VectorXd& start,
                            const VectorXd& q_goal,
                            const std::shared_ptr<JointStateSpace>& space);
  /// The same to the tool pose X_BG (the model's tip in its base frame).
  std::string checkToPose(const std::vector<VectorXd>& path, const VectorXd& start,
                          const Isometry3d& X_BG, const std::shared_ptr<JointStateSpace>& space);

 private:
  std::string checkStart(const std::vector<VectorXd>& path, const VectorXd& start) const;
  std::string checkStates(const std::vector<VectorXd>& path,
                          const std::shared_ptr<JointStateSpace>& space);
  /// The colliding pairs at q, as "link-obstacle, link-link".
  std::string pairs(const VectorXd& q);

  const CollisionModel& model_;
  PathCheckOptions options_;
  CollisionData data_;
  KinematicData kinematics_;
};

}  // namespace cyclik::planners
