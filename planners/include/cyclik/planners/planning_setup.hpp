#pragma once

/// From a URDF, a scene file and a goal (Cartesian or a joint configuration) to a ready
/// ompl::geometric::SimpleSetup: JointStateSpace, StateValidityChecker, the goal and the start
/// state; then solving with path simplification and interpolation, and writing the path as CSV
/// or JSON.

#include <ompl/base/PlannerStatus.h>
#include <ompl/geometric/SimpleSetup.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cyclik/collision/collision_model.hpp"
#include "cyclik/collision/collision_world.hpp"
#include "cyclik/collision/sphere_model.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/planners/certified_motion_validator.hpp"
#include "cyclik/planners/goal_sampler.hpp"
#include "cyclik/planners/joint_state_space.hpp"
#include "cyclik/planners/path_simplifier.hpp"
#include "cyclik/planners/state_validity_checker.hpp"
#include "cyclik/urdf/urdf_collision.hpp"
#include "cyclik/urdf/urdf_loader.hpp"

namespace cyclik::planners {

/// A goal in joint space: the configuration q (the model's nq values), reached when the OMPL
/// distance of the space (Euclidean in joint space, continuous joints modulo 2 pi) is at most
/// `tolerance` (rad or m, positive and finite). Planned to through an ompl::base::GoalState.
struct JointGoal {
  VectorXd q;
  double tolerance = 1e-6;
};

/// How PlanningSetup::plan() simplifies an exact solution.
enum class Simplification {
  kBounded,  ///< simplifyPath() (path_simplifier.hpp): motion-check budget and time limit
  kOmpl,     ///< SimpleSetup::simplifySolution(simplify_time) (OMPL's PathSimplifier)
  kNone,     ///< none (the path is still interpolated when `interpolate` is set)
};

/// Options of PlanningSetup.
struct PlanningOptions {
  /// From files, the robot is loaded by loadRobot() (cyclik/collision/robot_loader.hpp): the
  /// whole URDF, the SRDF's group (or `chain`) planned, the other joints held at
  /// geometry.joint_values.
  std::string srdf;                ///< the SRDF (groups, world frame, allowed collisions)
  std::string group;               ///< the SRDF planning group; empty: `chain`
  bool strict_srdf = false;        ///< refuse SRDF pairs naming links the URDF lacks
  UrdfChain chain;                 ///< which chain of the URDF plans (without a group)
  /// Mesh lookup of the robot (package dirs; empty: the URDF's folder and its parent), the
  /// values of the joints not planned, links left out.
  UrdfGeometryOptions geometry;
  SceneOptions scene;              ///< mesh lookup of a JSON scene
  /// Allowed-collision matrix: the SRDF's pairs, and this file's (format of
  /// allowed_collision_matrix.hpp) added to them and to the adjacent pairs; with neither,
  /// sampled with acm_samples configurations from acm_rng_seed.
  std::string acm_file;
  int acm_samples = 2000;
  std::uint64_t acm_rng_seed = 1;
  /// State validity; validity.tier picks the collision tier (FCL alone by default,
  /// CollisionTier::kTiered for the sphere tier with FCL behind it and certified motions).
  ValidityOptions validity;
  /// How the sphere model is made (the sphere tiers; built once per setup).
  SphereCoverOptions spheres;
  /// A sphere model of the same collision model to use instead of building one (several setups
  /// on one robot can share it); checked against the model's links and variables.
  std::shared_ptr<const SphereModel> sphere_model;
  /// The motion validator of the sphere tiers (CertifiedMotionValidator). CollisionTier::kMeshes,
  /// or a positive validity.min_clearance, uses OMPL's DiscreteMotionValidator instead.
  CertifiedMotionOptions motion;
  GoalSamplerOptions goal;  ///< its q_start defaults to the start (see below)
  /// Start the goal sampler's first IK attempt of each run at the start configuration (when
  /// goal.q_start is empty), for the goal state nearest to it; false: a random one.
  bool goal_ik_from_start = true;
  bool lazy_goal = false;   ///< LazyCartesianGoal (a sampling thread) instead of CartesianGoalRegion
  double max_displacement = 0.01;  ///< m, see JointStateSpace::setMaxDisplacement()
  /// The range (joint-space distance, rad or m) of the default planner's extensions; 0: OMPL's
  /// default, 0.2 of the space's maximum extent (about 2.5 rad on the Panda).
  double planner_range = 0.0;
  /// Which simplification plan() runs on an exact solution (the bounded one by default).
  Simplification simplification = Simplification::kBounded;
  /// s, the time limit of the simplification. kOmpl: given to SimpleSetup::simplifySolution(),
  /// 0 is OMPL's simplifyMax() (no time limit, it ends when the path stops improving);
  /// kBounded: 0 is no time limit (the budgets of `simplify` end it). Negative, NaN and
  /// infinite are refused.
  double simplify_time = 0.5;
  /// Budgets of the bounded simplification (kBounded).
  SimplifyOptions simplify;
  /// Interpolate the path at the motion-check resolution (kBounded's result is interpolated
  /// anyway: its shortcuts end on interpolated vertices).
  bool interpolate = true;
  /// Seed of the planner's state samplers; unset: OMPL's own seeding (a new sequence per
  /// sampler, from OMPL's process-wide seed). When set, PlanningSetup installs a state sampler
  /// allocator on the space whose k-th sampler of a run (counted from the first plan() after the
  /// construction or a clear(), after SimpleSetup::setup()) is seeded from (planner_rng_seed, k) with RNG::setLocalSeed(). What that
  /// guarantees: a planner whose randomness all comes from state samplers (RRTConnect and the
  /// default MultiGoalRRTConnect) returns the same path for the same seed, goal and options in
  /// every run after clear(), in one process or across processes, provided the attempt caps,
  /// not the time budgets, end the goal sampler's searches (GoalSamplerOptions::rng_seed) and
  /// the planner ends by a solution, not by its time limit. Planners that also draw from an
  /// RNG member of their own (RRT's and RRT*'s goal bias, PRM, KPIECE1, BIT*, AIT*) are not made
  /// reproducible by it: OMPL seeds those members from its process-wide seed, which
  /// ompl::RNG::setSeed() can set only once, before OMPL makes its first RNG (OMPL 1.5.2 refuses
  /// a later call with an error), so cyclik leaves that call to the program's start.
  /// The bounded simplification has its own seed (SimplifyOptions::rng_seed).
  std::optional<std::uint32_t> planner_rng_seed;
  /// A start or joint goal at most this far (rad or m) beyond a joint limit is moved onto the
  /// limit (startAdjustments(), goalAdjustments() say which); further out it is refused, naming
  /// the variable, the value, the limit and the excess. See kLimitTolerance.
  double limit_tolerance = kLimitTolerance;
};

/// What plan() did.
struct PlanResult {
  ompl::base::PlannerStatus status;
  /// status == EXACT_SOLUTION (approximate is not success) and every state of the final path
  /// valid by the validity checker (checked when the motion validator is not OMPL's discrete
  /// one; an invalid state: exact false, no path, `message` says which).
  bool exact = false;
  double planning_time = 0.0;       ///< s, the planner's solve()
  double simplification_time = 0.0; ///< s, simplification and interpolation
  double path_length = 0.0;         ///< joint-space length of the final path (OMPL's metric)
  double tool_path_length = 0.0;    ///< m, the tool's polyline through the path states
  /// m, final tool position against the nearest target (a joint goal: against the tool pose
  /// at the goal configuration, by forward kinematics)
  double position_error = 0.0;
  double orientation_error = 0.0;   ///< rad, the same for the orientation (0 if free)
  /// A joint goal: the OMPL distance of the final state to the goal configuration (at most its
  /// tolerance on success). A Cartesian goal: 0.
  double joint_error = 0.0;
  /// The final path (joint values), start first; empty without a solution.
  std::vector<VectorXd> path;
  /// What the goal sampler did in this run. A joint goal (or a GoalStates / GoalState set on
  /// simpleSetup() directly): goals = the number of its states, the IK fields 0.
  GoalSamplerStats goal;
  /// What the bounded simplification did (Simplification::kBounded; zeros otherwise).
  SimplifyStats simplify;
  /// Why there is no exact solution (empty when there is one).
  std::string message;
};

/// A planning problem put together. Owns the SimpleSetup and what it needs; the planner is
/// MultiGoalRRTConnect (RRTConnect that keeps asking a Cartesian goal for new goal states while
/// its goal tree stalls) unless simpleSetup().setPlanner() sets another.
///
/// The goal is a CartesianGoal (sampled by IK: CartesianGoalRegion or LazyCartesianGoal) or a
/// JointGoal (an ompl::base::GoalState). A goal set on simpleSetup() directly afterwards is the
/// one plan() reports on: statuses and statistics come from the problem definition's goal.
class PlanningSetup {
 public:
  /// Loads the robot (loadRobot(): the whole URDF, the group or chain planned, the
  /// allowed-collision matrix), the scene (a MoveIt PlanningScene .yaml in the robot's frames,
  /// or a JSON scene file; empty path: no obstacles), and sets up the space, the validity
  /// checker, the goal and the start. warnings() says what loading left out.
  /// @throws cyclik::Error for files that cannot be loaded (as the loaders do).
  /// @throws std::invalid_argument for a start of the wrong size, not finite, outside the limits
  /// by more than PlanningOptions::limit_tolerance (naming the variable, the value, the limit
  /// and the excess) or in collision (naming the pairs), for an invalid goal (CartesianGoal::validate()), and for a
  /// simplify_time that is negative, NaN or infinite.
  PlanningSetup(const std::string& urdf_path, const std::string& scene_path,
                const CartesianGoal& goal, const Eigen::Ref<const VectorXd>& start,
                const PlanningOptions& options = {});
  /// The same from a collision model and world already built (acm_* and file options unused).
  PlanningSetup(std::shared_ptr<const CollisionModel> model, const CollisionWorld& world,
                const CartesianGoal& goal, const Eigen::Ref<const VectorXd>& start,
                const PlanningOptions& options = {});
  /// To a joint goal, from files. The goal is validated as the start is: its size, finite values
  /// inside the joint limits, free of collision (naming the pairs), and a positive, finite
  /// tolerance, else std::invalid_argument.
  PlanningSetup(const std::string& urdf_path, const std::string& scene_path, const JointGoal& goal,
                const Eigen::Ref<const VectorXd>& start, const PlanningOptions& options = {});
  /// To a joint goal, from a collision model and world already built.
  PlanningSetup(std::shared_ptr<const CollisionModel> model, const CollisionWorld& world,
                const JointGoal& goal, const Eigen::Ref<const VectorXd>& start,
                const PlanningOptions& options = {});
  ~PlanningSetup();
  PlanningSetup(const PlanningSetup&) = delete;
  PlanningSetup& operator=(const PlanningSetup&) = delete;

  ompl::geometric::SimpleSetup& simpleSetup() { return *setup_; }
  const KinematicModel& model() const { return model_->kinematics(); }
  const CollisionModel& collisionModel() const { return *model_; }
  const std::shared_ptr<const CollisionModel>& sharedCollisionModel() const { return model_; }
  const CollisionWorld& world() const { return world_; }
  const std::shared_ptr<JointStateSpace>& space() const { return space_; }
  const std::shared_ptr<StateValidityChecker>& validityChecker() const { return checker_; }
  /// The sphere model of the sphere tiers (nullptr for CollisionTier::kMeshes).
  const std::shared_ptr<const SphereModel>& sphereModel() const { return spheres_; }
  /// The motion validator the space information uses (CertifiedMotionValidator or OMPL's
  /// DiscreteMotionValidator, see PlanningOptions::motion).
  const ompl::base::MotionValidatorPtr& motionValidator() const { return motion_validator_; }
  /// The goal plan() plans to: the problem definition's (the one this setup made, unless
  /// simpleSetup().setGoal() replaced it).
  const ompl::base::GoalPtr& goal() const;
  /// The Cartesian goal given to the constructor (no targets for a joint goal).
  const CartesianGoal& cartesianGoal() const { return cartesian_goal_; }
  /// The joint goal given to the constructor (empty for a Cartesian goal).
  const std::optional<JointGoal>& jointGoal() const { return joint_goal_; }
  /// The start, moved into the limits where it was within PlanningOptions::limit_tolerance.
  const VectorXd& start() const { return start_; }
  /// What loading the robot from files left out or changed (loadRobot()'s warnings).
  const std::vector<std::string>& warnings() const { return warnings_; }
  /// The start's and the joint goal's values that were moved onto a limit.
  const std::vector<LimitAdjustment>& startAdjustments() const { return adjustments_; }
  const std::vector<LimitAdjustment>& goalAdjustments() const { return goal_adjustments_; }
  /// The goal's statistics in this run (see PlanResult::goal).
  GoalSamplerStats goalStats() const;
  /// The goal states of this run: the ones the Cartesian sampler made, or the states of a
  /// GoalState / GoalStates goal.
  std::vector<VectorXd> goalConfigurations() const;

  /// Replaces the goal by one built with another IK (everything else unchanged).
  /// @throws std::invalid_argument for a setup with a joint goal.
  void setGoalIkSolver(std::unique_ptr<GoalIkSolver> solver);
  /// A new run: the planner cleared (if it was set up: OMPL 1.5.2's AITstar::clear() crashes
  /// on a planner never set up), solution paths dropped, the goal's states, budget and random
  /// sequence reset (sampling restarted for the lazy goal), the planner's sampler seeds
  /// restarted (PlanningOptions::planner_rng_seed).
  void clear();
  /// clear() with the goal sampler reseeded (GoalSamplerOptions::rng_seed).
  void clear(std::uint64_t goal_seed);

  /// Solves within `time_limit` s; on an exact solution simplifies and interpolates the path.
  /// The lazy goal's thread is stopped when solve() returns. Never throws for planning
  /// failures: they are the status. When a Cartesian goal sampler (the problem definition's
  /// goal) found no goal state at all the status is INVALID_GOAL (OMPL's RRTConnect says
  /// TIMEOUT then, even before its deadline) and `message` says how many IK solutions were
  /// rejected in collision; when the time limit ended the planner before one IK attempt was
  /// made (a limit such as 1e-300 s), the status is TIMEOUT and `message` says the limit is too
  /// small for one IK attempt. Other goals keep the planner's status.
  /// There is no unlimited planning: unlike solveIk()'s attempt cap, nothing else would end a
  /// planner on a problem without a solution. For that, call simpleSetup().solve() with a
  /// termination condition of your own.
  /// @throws std::invalid_argument, before anything starts, for a time_limit that is not
  /// positive (0, negative, NaN), infinite, or beyond what OMPL's clock can count (~7e9 s):
  /// a bad call, not a planning failure.
  PlanResult plan(double time_limit);

 private:
  void build(const Eigen::Ref<const VectorXd>& start);
  /// The validity checker and the motion validator the space information uses: one function
  /// each, the place another collision tier plugs in.
  std::shared_ptr<StateValidityChecker> makeValidityChecker() const;
  ompl::base::MotionValidatorPtr makeMotionValidator() const;
  /// Throws std::invalid_argument naming `what` for a configuration of the wrong size, not
  /// finite, outside the limits or in collision (naming the pairs).
  void checkConfiguration(const char* what, const Eigen::Ref<const VectorXd>& q) const;
  void makeGoal(std::unique_ptr<GoalIkSolver> solver);
  void clearPlanner();

  PlanningOptions options_;
  std::shared_ptr<const CollisionModel> model_;
  CollisionWorld world_;
  CartesianGoal cartesian_goal_;
  std::optional<JointGoal> joint_goal_;
  VectorXd start_;
  std::vector<LimitAdjustment> adjustments_, goal_adjustments_;
  std::vector<std::string> warnings_;
  std::shared_ptr<unsigned long> sampler_count_;  // samplers made in this run (seeded mode)
  bool new_run_ = true;  // no plan() since the construction or clear()
  std::shared_ptr<JointStateSpace> space_;
  std::shared_ptr<const SphereModel> spheres_;
  std::shared_ptr<StateValidityChecker> checker_;
  ompl::base::MotionValidatorPtr motion_validator_;
  ompl::base::GoalPtr goal_;
  std::unique_ptr<ompl::geometric::SimpleSetup> setup_;
};

/// The tool pose along a path, one row per state: step, the joint values, then the tool frame
/// (the model's tip) in the base frame as x y z (m) and the quaternion qw qx qy qz.
/// CSV has a header line naming the columns (q_<variable name>).
std::string formatPathCsv(const KinematicModel& model, const std::vector<VectorXd>& path);
/// The same as JSON: {"robot", "base_frame", "tip_frame", "joints": [names],
/// "states": [{"q": [...], "xyz": [...], "quaternion": [w, x, y, z]}, ...]}.
std::string formatPathJson(const KinematicModel& model, const std::vector<VectorXd>& path);
/// Writes formatPathJson() if `path` ends in ".json", formatPathCsv() otherwise.
/// @throws cyclik::Error(file, ...) if the file cannot be written.
/// @throws std::invalid_argument for states of the wrong size.
void savePath(const std::string& file, const KinematicModel& model,
              const std::vector<VectorXd>& path);

}  // namespace cyclik::planners
