// Demo 03: plan a collision-free motion to a Cartesian goal with OMPL's RRTConnect.
//
//   03_plan_cartesian_goal ROBOT.urdf --scene SCENE.json --start Q1 ... Qn
//       --goal X Y Z ROLL PITCH YAW [options]
//
// Loads the robot and its collision geometry, samples its allowed-collision matrix, reads the
// scene (obstacles, meshes through assimp), then plans from the start configuration to the tool
// pose: goal states are collision-free, within-limits IK solutions of cyclik's solver, the path
// is simplified and interpolated at the motion-check resolution. Prints the planning time, the
// path length and the final tool error, and writes the path (joint values and tool poses) as
// CSV, or JSON for a file name ending in .json. Example (from the repository root, one line):
//
//   03_plan_cartesian_goal models/kr16.urdf --scene demos/data/kr16_bin_scene.json
//       --start -1.1 -1.0 0.6 0 1.5 0 --goal 1.25 -0.85 0.55 180 0 17 --out path.csv

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "cyclik/kinematics/error.hpp"
#include "cyclik/planners/planning_setup.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

const char* const kUsage =
    "usage: 03_plan_cartesian_goal ROBOT.urdf --start Q1 ... Qn --goal X Y Z [R P Y] [options]\n"
    "  --scene FILE        obstacles (JSON scene file; mesh URIs relative to it)\n"
    "  --start Q1 ... Qn   start configuration (rad, m)\n"
    "  --goal X Y Z [ROLL PITCH YAW]  tool goal in the base frame (m, degrees; position only\n"
    "                      without angles)\n"
    "  --free-z            leave the rotation about the tool z axis free\n"
    "  --tolerance T       IK and goal tolerance per axis (default 1e-5)\n"
    "  --time S            planning time limit (default 5 s)\n"
    "  --lazy              sample goals in a thread (GoalLazySamples) instead of on demand\n"
    "  --seed N            seed of OMPL, the IK and the matrix sampling (default 1)\n"
    "  --out FILE          path file (default: path.csv in the working directory)\n"
    "  --base LINK --tip LINK  chain (default: URDF root to its only leaf)\n"
    "  --package-dir DIR   directory holding ROS packages; repeatable\n";

[[noreturn]] void fail(const std::string& message) {
  std::fprintf(stderr, "error: %s\n%s", message.c_str(), kUsage);
  std::exit(2);
}

double number(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(value)) {
    fail("argument of " + flag + " is not a finite number: '" + text + "'");
  }
  return value;
}

struct Arguments {
  std::string urdf, scene, out = "path.csv";
  cyclik::UrdfChain chain;
  std::vector<std::string> package_dirs;
  std::vector<double> start, goal;
  bool free_z = false, lazy = false;
  double tolerance = 1e-5, time = 5.0;
  unsigned long seed = 1;
};

Arguments parse(int argc, char** argv) {
  Arguments args;
  const std::vector<std::string> a(argv + 1, argv + argc);
  const auto value = [&](size_t& i) -> const std::string& {
    if (i + 1 >= a.size()) fail(a[i] + " needs a value");
    return a[++i];
  };
  const auto numbers = [&](size_t& i, std::vector<double>& out) {
    const std::string flag = a[i];
    while (i + 1 < a.size() && a[i + 1].rfind("--", 0) != 0) out.push_back(number(flag, a[++i]));
  };
  for (size_t i = 0; i < a.size(); ++i) {
    const std::string& flag = a[i];
    if (flag == "--help" || flag == "-h") {
      std::printf("%s", kUsage);
      std::exit(0);
    } else if (flag == "--scene") {
      args.scene = value(i);
    } else if (flag == "--start") {
      numbers(i, args.start);
    } else if (flag == "--goal") {
      numbers(i, args.goal);
      if (args.goal.size() != 3 && args.goal.size() != 6) fail("--goal takes 3 or 6 numbers");
    } else if (flag == "--free-z") {
      args.free_z = true;
    } else if (flag == "--tolerance") {
      args.tolerance = number(flag, value(i));
    } else if (flag == "--time") {
      args.time = number(flag, value(i));
    } else if (flag == "--lazy") {
      args.lazy = true;
    } else if (flag == "--seed") {
      args.seed = static_cast<unsigned long>(number(flag, value(i)));
    } else if (flag == "--out") {
      args.out = value(i);
    } else if (flag == "--base") {
      args.chain.base_link = value(i);
    } else if (flag == "--tip") {
      args.chain.tip_link = value(i);
    } else if (flag == "--package-dir") {
      args.package_dirs.push_back(value(i));
    } else if (flag.rfind("--", 0) == 0) {
      fail("unknown option " + flag);
    } else if (args.urdf.empty()) {
      args.urdf = flag;
    } else {
      fail("more than one URDF given");
    }
  }
  if (args.urdf.empty()) fail("no URDF given");
  if (args.start.empty()) fail("no --start given");
  if (args.goal.empty()) fail("no --goal given");
  return args;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cyclik;
  using namespace cyclik::planners;
  const Arguments args = parse(argc, argv);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(args.seed);  // before any planner or sampler exists
  try {
    Isometry3d X_BG = Isometry3d::Identity();
    X_BG.translation() = Vector3d(args.goal[0], args.goal[1], args.goal[2]);
    CartesianGoal goal;
    if (args.goal.size() == 6) {
      const double d = kPi / 180.0;
      X_BG.linear() = (Eigen::AngleAxisd(args.goal[5] * d, Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(args.goal[4] * d, Vector3d::UnitY()) *
                       Eigen::AngleAxisd(args.goal[3] * d, Vector3d::UnitX()))
                          .toRotationMatrix();
      Vector6d tolerance = Vector6d::Constant(args.tolerance);
      if (args.free_z) tolerance[2] = std::numeric_limits<double>::infinity();
      goal = CartesianGoal::poseWithTolerance(X_BG, tolerance);
    } else {
      goal = CartesianGoal::position(X_BG.translation());
      goal.tolerance.setConstant(args.tolerance);
    }

    PlanningOptions options;
    options.chain = args.chain;
    options.geometry.package_dirs = args.package_dirs;
    options.scene.package_dirs = args.package_dirs;
    options.acm_seed = args.seed;
    options.goal.seed = args.seed;
    options.lazy_goal = args.lazy;
    VectorXd start(static_cast<int>(args.start.size()));
    for (size_t i = 0; i < args.start.size(); ++i) start[static_cast<int>(i)] = args.start[i];

    PlanningSetup setup(args.urdf, args.scene, goal, start, options);
    std::printf("robot %s: %d joints, %zu collision shapes, %d mesh files\n",
                setup.collisionModel().robotName().c_str(), setup.model().nq(),
                setup.collisionModel().shapes().size(), setup.collisionModel().numMeshes());
    int meshes = 0;
    for (const Obstacle& o : setup.world().obstacles()) meshes += o.shape.type == ShapeType::kMesh;
    std::printf("scene %s: %d obstacles (%d meshes)\n",
                args.scene.empty() ? "(none)" : args.scene.c_str(), setup.world().size(), meshes);
    std::printf("planning with RRTConnect, %s goal sampler, %.1f s limit\n",
                args.lazy ? "lazy (thread)" : "on-demand", args.time);

    const PlanResult result = setup.plan(args.time);
    std::printf("motion checks every %.4f rad of joint motion (at most %.3f m of robot motion)\n",
                setup.space()->getLongestValidSegmentLength(), setup.space()->maxDisplacement());
    const GoalSamplerStats g = setup.goalStats();
    std::printf("goal sampler: %ld goal states from %ld IK attempts (%ld IK solutions in collision "
                "rejected)\n",
                g.goals, g.ik_attempts, g.ik_rejected);
    std::printf("status: %s\n", result.status.asString().c_str());
    if (!result.exact) {
      std::fprintf(stderr, "%s (time limit %.1f s)\n", result.message.c_str(), args.time);
      return 1;
    }
    std::printf("planning time: %.4f s (simplification and interpolation %.4f s)\n",
                result.planning_time, result.simplification_time);
    std::printf("path: %zu states, joint-space length %.4f rad, tool path %.4f m\n",
                result.path.size(), result.path_length, result.tool_path_length);
    std::printf("final tool error: position %.3g m, orientation %.3g rad\n",
                result.position_error, result.orientation_error);
    savePath(args.out, setup.model(), result.path);
    std::printf("path written to %s\n", args.out.c_str());
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
