// cyclik plan: a collision-free motion to a Cartesian goal with OMPL's RRTConnect. Loads the
// robot and its collision geometry, samples its allowed-collision matrix, reads the scene
// (obstacles, meshes through assimp), then plans from the start configuration to the tool pose:
// goal states are collision-free, within-limits IK solutions of cyclik's solver; the path is
// simplified, interpolated at the motion-check resolution and written as CSV (JSON for a file
// name ending in .json).

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "cyclik/kinematics/format.hpp"
#include "cyclik/planners/motion_plan_request.hpp"
#include "cyclik/planners/planning_setup.hpp"

namespace cyclik::tool {
namespace {

struct PlanArguments {
  RobotArguments robot;
  std::string scene, request, out = "path.csv", tier = "meshes";
  std::vector<double> start, goal;
  bool free_z = false, lazy = false;
  double tolerance = 1e-5, time = 5.0;
  std::uint64_t seed = 1;
};

/// The --goal given in the world frame W, as the goal of the chain's tip in its base frame B.
planners::CartesianGoal cartesianGoal(const PlanArguments& a, const CollisionModel& model) {
  const Isometry3d X_BG = model.X_WB().inverse() * poseFromXyzRpy(a.goal);
  if (a.goal.size() == 3) {
    planners::CartesianGoal goal = planners::CartesianGoal::position(X_BG.translation());
    goal.tolerance.setConstant(a.tolerance);
    return goal;
  }
  Vector6d tolerance = Vector6d::Constant(a.tolerance);
  if (a.free_z) tolerance[2] = std::numeric_limits<double>::infinity();
  return planners::CartesianGoal::poseWithTolerance(X_BG, tolerance);
}

}  // namespace

int runPlan(const std::vector<std::string>& args) {
  using namespace cyclik::planners;
  PlanArguments a;
  ArgParser p("cyclik plan",
              "Plans a collision-free motion of the robot from --start to a tool pose --goal in\n"
              "the robot's world frame (the URDF root or the SRDF's virtual joint parent; m,\n"
              "degrees; position only without the angles) with RRTConnect; goal states are\n"
              "collision-free IK solutions. With --request (a MoveIt MotionPlanRequest), from its\n"
              "start to its joint goal (or to --goal), its other joints held at its start state.\n"
              "Prints the planning time, the path length and the final tool error; writes the\n"
              "path (joint values and tool poses). Exit status 0 with an exact solution, 1\n"
              "without.");
  p.positional("ROBOT.urdf", "the robot", &a.robot.urdf)
      .numbers("--start", "Q1 ... Qn", "start configuration (rad, m)", &a.start)
      .numbers("--goal", "X Y Z [ROLL PITCH YAW]", "tool goal in the world frame", &a.goal, {3, 6})
      .option("--request", "FILE",
              "a MoveIt MotionPlanRequest (.yaml): start, joint goal, group_name, held joints",
              &a.request)
      .option("--scene", "FILE",
              "obstacles: a MoveIt PlanningScene (.yaml) or a JSON scene file (mesh URIs "
              "relative to it)",
              &a.scene)
      .flag("--free-z", "leave the rotation about the tool z axis free", &a.free_z)
      .option("--tolerance", "T", "IK and goal tolerance per axis", &a.tolerance)
      .option("--time", "S", "planning time limit (s)", &a.time)
      .flag("--lazy", "sample goals in a thread (GoalLazySamples), not on demand", &a.lazy)
      .option("--seed", "N", "seed of OMPL, the IK and the matrix sampling", &a.seed)
      .option("--tier", "T",
              "collision checks: meshes (FCL, motions checked at discrete steps; the default), "
              "tiered (spheres, FCL where they touch; certified motions), spheres (spheres only)",
              &a.tier)
      .option("--out", "FILE", "path file (.csv or .json)", &a.out);
  wholeRobotOptions(p, &a.robot);
  if (!p.parse(args)) return 0;
  if (!(a.tolerance > 0.0)) throw p.error("--tolerance must be positive");
  if (!(a.time > 0.0)) throw p.error("--time must be positive");
  if (a.request.empty() && (!p.given("--start") || !p.given("--goal"))) {
    throw p.error("give --start and --goal, or a --request");
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(a.seed);  // before any planner or sampler exists

  PlanningOptions options;
  options.acm_rng_seed = a.seed;
  options.goal.rng_seed = a.seed;
  options.lazy_goal = a.lazy;
  if (a.tier == "tiered") {
    options.validity.tier = CollisionTier::kTiered;
  } else if (a.tier == "meshes") {
    options.validity.tier = CollisionTier::kMeshes;
  } else if (a.tier == "spheres") {
    options.validity.tier = CollisionTier::kSpheresOnly;
  } else {
    throw p.error("--tier must be tiered, meshes or spheres, not '" + a.tier + "'");
  }
  RobotArguments robot_arguments = a.robot;
  MotionPlanRequest request;
  if (!a.request.empty()) {
    request = loadMotionPlanRequest(a.request);
    if (robot_arguments.group.empty() && !robot_arguments.srdf.empty() &&
        robot_arguments.chain.base_link.empty() && robot_arguments.chain.tip_link.empty()) {
      robot_arguments.group = request.group_name;
    }
  }
  LoadedRobot robot =
      loadRobotOf(p, robot_arguments, "", options.acm_samples, options.acm_rng_seed);
  if (!a.request.empty()) {
    std::vector<std::string> ignored;
    const std::map<std::string, double> held =
        heldValuesOf(robot, request.start_names, request.start_positions, &ignored);
    if (!ignored.empty()) {
      std::string names;
      for (const std::string& n : ignored) names += (names.empty() ? "" : ", ") + n;
      std::printf("request: %zu joints of its start state do not move in this URDF, ignored: "
                  "%s\n", ignored.size(), names.c_str());
    }
    bool differs = false;
    for (const auto& h : held) differs = differs || robot.held_values.at(h.first) != h.second;
    if (differs) {
      std::printf("request: the joints not planned held at its start state\n");
      for (const auto& h : held) {
        robot_arguments.hold.push_back(h.first + "=" + formatNumber(h.second));
      }
      robot = loadRobotOf(p, robot_arguments, "", options.acm_samples, options.acm_rng_seed);
    }
    request = loadMotionPlanRequest(a.request, robot.model->kinematics());
  }
  const KinematicModel& kinematics = robot.model->kinematics();
  const VectorXd start =
      p.given("--start") ? configuration(p, "--start", a.start, kinematics) : request.start;
  CollisionWorld world;
  if (!a.scene.empty()) world = loadWorldOf(a.scene, robot, a.robot.package_dirs, "");
  std::unique_ptr<PlanningSetup> made;
  if (p.given("--goal")) {
    made = std::make_unique<PlanningSetup>(robot.model, world, cartesianGoal(a, *robot.model),
                                           start, options);
  } else {
    made = std::make_unique<PlanningSetup>(robot.model, world, JointGoal{request.goal, 1e-6},
                                           start, options);
  }
  PlanningSetup& setup = *made;
  for (const LimitAdjustment& m : setup.startAdjustments()) {
    std::printf("start: %s\n", describe(kinematics, m).c_str());
  }
  for (const LimitAdjustment& m : setup.goalAdjustments()) {
    std::printf("goal: %s\n", describe(kinematics, m).c_str());
  }
  int meshes = 0;
  for (const Obstacle& o : setup.world().obstacles()) meshes += o.shape.type == ShapeType::kMesh;
  std::printf("scene %s: %d obstacles (%d meshes)\n", a.scene.empty() ? "(none)" : a.scene.c_str(),
              setup.world().size(), meshes);
  std::printf("planning with MultiGoalRRTConnect, %s goal sampler, %s collision checks, %.1f s "
              "limit\n",
              a.lazy ? "lazy (thread)" : "on-demand", a.tier.c_str(), a.time);

  const PlanResult result = setup.plan(a.time);
  std::printf("motion checks every %.4f rad of joint motion (at most %.3f m of robot motion)\n",
              setup.space()->getLongestValidSegmentLength(), setup.space()->maxDisplacement());
  const GoalSamplerStats g = setup.goalStats();
  std::printf(
      "goal sampler: %ld goal states from %ld IK attempts (%ld IK solutions in collision "
      "rejected)\n",
      g.goals, g.ik_attempts, g.ik_rejected);
  std::printf("status: %s\n", result.status.asString().c_str());
  if (!result.exact) {
    std::fprintf(stderr, "%s (time limit %.1f s)\n", result.message.c_str(), a.time);
    return 1;
  }
  std::printf("planning time: %.4f s (simplification and interpolation %.4f s)\n",
              result.planning_time, result.simplification_time);
  std::printf("path: %zu states, joint-space length %.4f rad, tool path %.4f m\n",
              result.path.size(), result.path_length, result.tool_path_length);
  std::printf("final tool error: position %.3g m, orientation %.3g rad\n", result.position_error,
              result.orientation_error);
  savePath(a.out, setup.model(), result.path);
  std::printf("path written to %s\n", a.out.c_str());
  return 0;
}

}  // namespace cyclik::tool
