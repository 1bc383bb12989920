#pragma once

/// The planning dataset job (`cyclik batch plan`, docs/batch_plan.md): a list of planning
/// problems, read from MotionBenchMaker problem folders or from cyclik's own JSON list, planned
/// with PlanningSetup for every pipeline (collision tier) and goal kind asked, each returned path
/// checked independently (planners::PathChecker), into a CSV with one row per run, the paths
/// (one CSV per solved run, readable by `cyclik view --path`) and the summary table of the MBM
/// benchmark (planners::planSummaryRow()).
///
/// Chunk c holds problems [c * problems_per_chunk, (c + 1) * problems_per_chunk) of the list, in
/// its order; what a chunk computes depends on the problems, the options and the chunk's index
/// alone. Each run's planner seeds derive from the job's seed and the problem's index. Times are
/// measured, so the chunk results are reproducible only in their other columns, and those only
/// when the planner ends by its solution (not its time limit) and the simplification by its
/// budget (docs/batch_plan.md says which columns are deterministic).

#include <cstdint>
#include <memory>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cyclik/batch/job.hpp"
#include "cyclik/kinematics/types.hpp"
#include "cyclik/urdf/urdf_loader.hpp"

namespace cyclik::batch {

/// A robot the problems plan for.
struct PlanRobot {
  std::string urdf;  ///< the URDF file
  /// The SRDF whose disable_collisions pairs are the allowed-collision matrix; empty: the
  /// matrix is sampled (2000 configurations, seed 1) as PlanningSetup does from files.
  std::string srdf;
  /// The SRDF planning group (one chain; its tip is the tool of Cartesian goals); empty: each
  /// request's group_name when there is an SRDF and no chain is given, else `chain`.
  std::string group;
  UrdfChain chain;   ///< the planning chain when there is no group
  /// For package:// URIs of the robot and the scenes; empty: the URDF's folder and its parent.
  std::vector<std::string> package_dirs;
  /// Values of joints that are not planned (a request's start state overrides them).
  std::map<std::string, double> joint_values;
};

/// One planning problem.
struct PlanProblem {
  std::string id;      ///< unique in the set: "table_pick_panda/0001", or the JSON's "id"
  std::string group;   ///< the summary's group: the MBM folder's name, or the JSON's "group"
  int robot = 0;       ///< index into PlanProblemSet::robots
  /// The obstacles: a MoveIt PlanningScene (.yaml, .yml) or a cyclik JSON scene file; empty:
  /// none.
  std::string scene;
  /// A MoveIt MotionPlanRequest (.yaml) that gives the start and the joint goal (read when the
  /// problem is planned); empty: `start` and `goal_q` below.
  std::string request;
  VectorXd start;                     ///< in the model's variable order (without `request`)
  std::optional<VectorXd> goal_q;     ///< the joint goal (without `request`)
  /// The tool pose goal; unset: the tip's pose at the joint goal (as the MBM benchmark does).
  std::optional<Isometry3d> goal_pose;
  double time_limit = 0.0;  ///< s; 0: PlanJobOptions::time_limit
  std::string source;       ///< the file that defines the problem, for errors
};

/// The problems and the robots they name.
struct PlanProblemSet {
  std::vector<PlanRobot> robots;
  std::vector<PlanProblem> problems;
};

/// The problems of MotionBenchMaker folders, in the order given, each folder's sceneNNNN.yaml /
/// requestNNNN.yaml pairs in the order of NNNN (at most `first` of each when positive). The
/// robot: `robot` where its urdf is set, else the folder's only .urdf (and only .srdf, if any),
/// else its parent folder's; `robot.chain` in both cases.
/// @throws cyclik::Error naming the folder: missing, no request files, a request without its
/// scene, no URDF or several.
PlanProblemSet loadMbmProblems(const std::vector<std::string>& folders, const PlanRobot& robot,
                               int first = 0);

/// The problems of a JSON list (the format is in docs/batch_plan.md):
///
///     {"robot": {"urdf": "panda.urdf", "srdf": "panda.srdf", "base": "panda_link0",
///                "tip": "panda_hand", "package_dirs": ["..."]},
///      "group": "my_set", "time_limit": 2.0,
///      "problems": [
///        {"id": "reach_1", "scene": "scene.json",
///         "start": [0, -0.785, 0, -2.356, 0, 1.571, 0.785],
///         "goal": {"q": {"panda_joint1": 0.5, "...": 0}}},
///        {"id": "reach_2", "scene": "scene0001.yaml", "request": "request0001.yaml"},
///        {"id": "reach_3", "start": [...], "goal": {"xyz": [0.5, 0, 0.4], "rpy": [180, 0, 0]},
///         "robot": {...}, "time_limit": 5}]}
///
/// File names are relative to the list's folder. Joint values are an array in the chain's
/// variable order or an object naming every variable. Robots and models are loaded to check
/// the joint values.
/// @throws cyclik::Error naming the list file and the problem (`problems[2] 'reach_3'`) for a
/// JSON error, a missing file, an unknown or missing joint, a wrong count of values, a goal
/// that is neither joints nor a pose, a duplicate id.
PlanProblemSet loadPlanProblemList(const std::string& json_path);

/// Which goal the runs of a problem plan to.
enum class PlanGoalKind {
  kCartesian,  ///< the tool pose (planners::CartesianGoal::pose), goal states by IK
  kJoint,      ///< the joint goal (planners::JointGoal, tolerance 1e-6)
};
const char* goalKindName(PlanGoalKind kind);  ///< "cartesian", "joint"

/// The pipeline options of every run.
struct PlanJobOptions {
  double time_limit = 1.0;  ///< s per run (a problem's own time_limit overrides it)
  /// Collision tiers, one pipeline each, in this order: "meshes" (FCL alone, OMPL's discrete
  /// motion validator) and/or "tiered" (the sphere tier with FCL behind it, certified motions).
  std::vector<std::string> tiers = {"meshes"};
  /// Goal kinds, in this order; a problem without a joint goal runs its Cartesian goal only.
  std::vector<PlanGoalKind> goals = {PlanGoalKind::kCartesian, PlanGoalKind::kJoint};
  /// "multigoal_rrtconnect" (PlanningSetup's default), "rrtconnect", "rrt", "rrtstar", "prm",
  /// "kpiece". Only the first two are reproducible with a seed (PlanningOptions::
  /// planner_rng_seed).
  std::string planner = "multigoal_rrtconnect";
  std::string simplification = "bounded";  ///< "bounded", "ompl", "none"
  double simplify_time = 0.5;              ///< s, PlanningOptions::simplify_time
  double goal_tolerance = 1e-5;  ///< per axis of a Cartesian goal (m, rad)
  std::uint64_t seed = 1;        ///< the job's seed, from which every run's seeds derive
  int problems_per_chunk = 2;    ///< problems in one chunk (positive)
  /// Write the paths that fail the independent check too (such a run is never `solved`).
  bool keep_invalid_paths = false;
};

/// The job. Loads every robot (collision models; the sphere model for "tiered") when made, and
/// reads every input file for the fingerprint; scenes and requests are parsed by the workers.
/// assemble() writes, for `path` OUT:
/// - OUT: the CSV, one row per run in problem order, then pipeline, then goal kind (columns in
///   docs/batch_plan.md);
/// - OUT.paths/NNNNNN_TIER_GOAL.csv: the path of each solved run (planners::formatPathCsv()),
///   NNNNNN the problem's index in the list (the folder is emptied first);
/// - OUT.summary.md: the summary table (per group, pipeline and goal, then over all groups),
///   also printed on standard output.
/// @throws std::invalid_argument for options out of range or an empty set of problems;
/// cyclik::Error for a robot that does not load.
std::unique_ptr<Job> makePlanJob(PlanProblemSet problems, const PlanJobOptions& options);

/// The seed of problem `index`'s planner (PlanningOptions::planner_rng_seed) in a job of seed
/// `seed` (the goal sampler's and the simplifier's derive from it the same way).
std::uint32_t planProblemSeed(std::uint64_t seed, std::int64_t index);

}  // namespace cyclik::batch
