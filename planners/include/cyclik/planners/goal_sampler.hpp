#pragma once

/// Cartesian goals for OMPL planners: the tool must reach a pose, a position, a pose within
/// per-axis tolerances (e.g. free rotation about the tool z axis), or any of several poses.
/// Goal states are collision-free, within-limits IK solutions (cyclik::solveCollisionFree),
/// checked again independently of the IK before they are handed out.
///
/// Two goal classes share one sampling core:
/// - CartesianGoalRegion (a GoalSampleableRegion): IK runs synchronously in the thread that
///   asks for a goal (PlannerInputStates::nextGoal() in the planner's thread, PRM's second
///   thread); best for planners that pull goals themselves and for reproducible runs;
/// - LazyCartesianGoal (a GoalLazySamples): IK runs in the goal's own thread while the planner
///   plans; the planner waits in nextGoal() for the first solution.
///
/// Both are bounded, so that every OMPL 1.5.2 planner terminates with them: at most
/// GoalSamplerOptions::max_goals distinct goal states and max_attempts IK attempts per run.
/// maxSampleCount() is never larger than max_goals (BIT*/AIT* loop `do nextGoal() while
/// (haveMoreGoalStates())`, and the informed samplers draw maxSampleCount() goals at
/// construction: an unbounded count hangs them).

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalLazySamples.h>
#include <ompl/base/goals/GoalSampleableRegion.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "cyclik/collision/collision.hpp"
#include "cyclik/collision/collision_model.hpp"
#include "cyclik/collision/collision_world.hpp"
#include "cyclik/kinematics/ik.hpp"
#include "cyclik/kinematics/ik_methods.hpp"
#include "cyclik/kinematics/kinematic_data.hpp"
#include "cyclik/kinematics/random.hpp"
#include "cyclik/kinematics/ik.hpp"

namespace cyclik::planners {

/// Where the tool (the model's tip frame E) must go, in the base frame B: any one of `targets`,
/// each an IkTarget (a pose, a position, or a pose with axes left free through its weights),
/// within `tolerance` per axis of the goal frame G ([rx ry rz x y z], rad and m; the IK solves
/// to this tolerance and goal states are checked against it).
struct CartesianGoal {
  std::vector<IkTarget> targets;
  Vector6d tolerance = Vector6d::Constant(1e-5);

  /// The full pose X_BG.
  static CartesianGoal pose(const Isometry3d& X_BG);
  /// The position p_BG, any orientation.
  static CartesianGoal position(const Vector3d& p_BG);
  /// The pose X_BG within `tolerance` per goal-frame axis [rx ry rz x y z]; an infinite
  /// component leaves that axis free (e.g. tolerance[2] = inf: any rotation about the tool z).
  static CartesianGoal poseWithTolerance(const Isometry3d& X_BG, const Vector6d& tolerance);
  /// Any of the poses.
  static CartesianGoal anyOf(const std::vector<Isometry3d>& poses);

  /// @throws std::invalid_argument naming the target for no target, a target validateTarget()
  /// (ik_target.hpp) refuses (a pose not finite or whose rotation is not a rotation, weights not
  /// finite or negative), or a tolerance component that is not positive (NaN included).
  void validate() const;
};

/// One bounded search for a within-limits, collision-free IK solution: the step the goal
/// samplers repeat. The default is cyclik's (makeCcdGoalIkSolver()); a benchmark plugs in
/// another IK here with everything else equal. An instance is used by one thread at a time.
class GoalIkSolver {
 public:
  virtual ~GoalIkSolver() = default;
  struct Outcome {
    bool success = false;
    int attempts = 0;  ///< IK attempts (starts) made
    int rejected = 0;  ///< IK solutions the search itself refused (in collision, off limits)
  };
  /// Looks for q reaching `target` within `tolerance` (per goal-frame axis), inside the limits
  /// and collision-free: the first attempt from `q_start`, later ones from random starts drawn
  /// from `rng_seed`, at most `max_attempts` attempts and `timeout` seconds. On success q holds the
  /// solution (the samplers check it again).
  virtual Outcome solve(const IkTarget& target, const Vector6d& tolerance,
                        const Eigen::Ref<const VectorXd>& q_start, int max_attempts, double timeout,
                        std::uint64_t rng_seed, VectorXd& q) = 0;
  virtual std::string name() const = 0;
};

/// cyclik's collision-free IK (solveCollisionFree: N-CCD then damped least squares, limits
/// respected, solutions in collision rejected inside the search) as a GoalIkSolver.
/// `solve` gives the IK options; tolerance, max_attempts, timeout and rng_seed are set per
/// call.
std::unique_ptr<GoalIkSolver> makeCcdGoalIkSolver(std::shared_ptr<const CollisionModel> model,
                                                  const CollisionWorld& world,
                                                  const IkOptions& solve = {},
                                                  const CollisionScope& scope = {});

/// How the goal samplers sample.
struct GoalSamplerOptions {
  /// Distinct goal states per run; maxSampleCount() never exceeds it.
  int max_goals = 10;
  /// IK attempts per run (over all samples); when spent, no new goal states are made.
  int max_attempts = 2000;
  /// IK attempts per sample: one sampleGoal() call, or one call of the lazy sampling function.
  int attempts_per_sample = 50;
  /// Time budget (s) of one sample's IK search, a guard besides attempts_per_sample.
  double sample_timeout = 0.1;
  /// Goal states closer than this (OMPL distance of the space: Euclidean in joint space,
  /// continuous joints modulo 2 pi) count as the same.
  double min_distance = 1e-2;
  /// The first IK attempt of each run starts here (e.g. the start state, for the goal nearest
  /// to it); empty: a random start.
  VectorXd q_start;
  /// Seed of every random choice (IK restarts). The same seed, the same goal states, provided
  /// the attempt caps, not the time budgets, end the searches.
  std::uint64_t rng_seed = 1;
  /// IK options of the default solver (its tolerance is the goal's).
  IkOptions solve;
};

/// What the samplers did in the current run.
struct GoalSamplerStats {
  long ik_calls = 0;      ///< GoalIkSolver::solve() calls
  long ik_attempts = 0;   ///< IK attempts they made
  long ik_successes = 0;  ///< calls that returned a solution
  long ik_rejected = 0;   ///< IK solutions the search refused itself (in collision)
  long rejected = 0;      ///< solutions refused by the independent check or as duplicates
  long goals = 0;         ///< distinct goal states made
  double ik_seconds = 0;  ///< wall time spent in GoalIkSolver::solve()
};

/// A Cartesian goal as a GoalSampleableRegion: sampleGoal() runs the IK in the calling thread.
///
/// - sampleGoal() makes a new distinct goal state (a search of at most
///   options.attempts_per_sample IK attempts) until max_goals exist or the run's attempt budget
///   is spent, then hands out the states found in turn ("max samples before repeating"). While
///   no state exists, a failed search is followed by the next in the same call (up to max_goals
///   searches, each also bounded by sample_timeout: the planner's deadline is checked between
///   calls). When none of them found one, it writes a state that fails satisfiesBounds(),
///   which nextGoal() skips ("Skipping invalid goal state": one such line a run, not one a
///   search).
/// - maxSampleCount() == options.max_goals, and 0 once the run's searches found no state;
///   couldSample() turns false then too, so planners end at once with "no valid goal"
///   (RRTConnect: INVALID_GOAL) instead of waiting for their deadline.
/// - distanceGoal() is the task-space error: max over the goal-frame axes of |error_i| /
///   tolerance_i for the nearest target (dimensionless; 1 on the tolerance boundary); the
///   threshold is 1, so isSatisfied() is exactly "within the IK tolerance".
/// - clear() starts a new run (states, budget and random sequence reset).
/// Thread-safe: sampleGoal() is serialized by a mutex; distanceGoal() runs concurrently.
class CartesianGoalRegion : public ompl::base::GoalSampleableRegion {
 public:
  /// The SpaceInformation's validity checker must be a cyclik StateValidityChecker when no
  /// `solver` is given (the default IK takes its collision model, world and scope).
  /// @throws std::invalid_argument for an invalid goal (CartesianGoal::validate()), bad options,
  /// a space that is not a JointStateSpace (or a wrapper of one), or a missing solver.
  CartesianGoalRegion(const ompl::base::SpaceInformationPtr& si, const CartesianGoal& goal,
                      const GoalSamplerOptions& options = {},
                      std::unique_ptr<GoalIkSolver> solver = nullptr);
  ~CartesianGoalRegion() override;

  void sampleGoal(ompl::base::State* state) const override;
  unsigned int maxSampleCount() const override;
  /// True if goal states exist or the first max_goals searches of the run are not all made.
  /// nextGoal() waits (until the planner's deadline) while this is true and no valid sample
  /// came: for on-demand sampling, waiting only helps while searches remain.
  bool couldSample() const override;
  double distanceGoal(const ompl::base::State* state) const override;

  /// A new run: forgets the goal states, the attempts spent, and reseeds.
  void clear();
  /// clear() with another seed (GoalSamplerOptions::rng_seed).
  void clear(std::uint64_t rng_seed);

  /// The goal states made so far (copies).
  std::vector<VectorXd> goalConfigurations() const;
  GoalSamplerStats stats() const;
  const CartesianGoal& cartesianGoal() const;

 private:
  class Core;  // the sampling core both goal classes share (goal_sampler.cpp)
  /// The run has searches left (fewer than max_goals made, budget not spent). Under mutex_.
  bool searching() const;
  mutable std::mutex mutex_;
  std::unique_ptr<Core> core_;
  mutable size_t next_ = 0;
};

/// A Cartesian goal as GoalLazySamples: a thread makes goal states while the planner plans.
///
/// - The sampling function makes one sample's search per call; it ends the thread (returns
///   false) once max_goals states exist or the run's attempt budget is spent, so couldSample()
///   turns false and planners stop waiting when no goal can be found. It never lets an
///   exception out (one ends the thread, with an OMPL error message).
/// - maxSampleCount() is the number of states found (OMPL's GoalStates), at most max_goals.
/// - distanceGoal() and the threshold as CartesianGoalRegion's; duplicates are dropped by
///   joint-space distance (options.min_distance).
/// - Sampling starts in the constructor if the SpaceInformation is set up, otherwise call
///   startSampling() after setting it up (SimpleSetup::setup()): OMPL's thread otherwise polls
///   SpaceInformation::isSetup() unsynchronized. clear() stops the thread, forgets the states,
///   the budget and the random sequence, and starts again: call it between runs (a Benchmark
///   pre-run event), because planners and SimpleSetup::clear() do not reset goals.
/// - The destructor stops the thread before the members it uses are destroyed.
class LazyCartesianGoal : public ompl::base::GoalLazySamples {
 public:
  /// As CartesianGoalRegion's constructor.
  LazyCartesianGoal(const ompl::base::SpaceInformationPtr& si, const CartesianGoal& goal,
                    const GoalSamplerOptions& options = {},
                    std::unique_ptr<GoalIkSolver> solver = nullptr);
  ~LazyCartesianGoal() override;

  double distanceGoal(const ompl::base::State* state) const override;
  /// A new run (see the class comment); restarts sampling when the SpaceInformation is set up.
  void clear() override;
  /// clear() with another seed (GoalSamplerOptions::rng_seed).
  void clear(std::uint64_t rng_seed);

  /// The goal states found so far (copies).
  std::vector<VectorXd> goalConfigurations() const;
  GoalSamplerStats stats() const;
  const CartesianGoal& cartesianGoal() const;

 private:
  class Core;  // as CartesianGoalRegion's
  bool sampleOnce(ompl::base::State* state);

  std::unique_ptr<Core> core_;
  VectorXd q_;
};

}  // namespace cyclik::planners
