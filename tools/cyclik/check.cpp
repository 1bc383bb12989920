// cyclik check: collision checking of a URDF robot with its meshes in a scene, and
// collision-free IK. Loads the robot's <collision> geometry (meshes through assimp), samples its
// allowed-collision matrix (or reads one), reads a scene file, then reports for a configuration
// whether it is in collision, which pairs, and the clearances; with --ik it solves for a tool
// pose with collision-free IK from that configuration.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "command.hpp"
#include "cyclik/collision/allowed_collision_matrix.hpp"
#include "cyclik/collision/collision.hpp"
#include "cyclik/collision/collision_free_ik.hpp"
#include "cyclik/collision/collision_world.hpp"
#include "cyclik/collision/robot_loader.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/urdf/urdf_collision.hpp"
#include "cyclik/urdf/urdf_loader.hpp"

namespace cyclik::tool {
namespace {

struct CheckArguments {
  RobotArguments robot;
  std::string scene, acm, save_acm;
  int samples = 10000;
  std::vector<double> q, ik;
  std::uint64_t seed = 1;
};

void report(const CollisionModel& model, CollisionData& data, const VectorXd& q) {
  forwardKinematics(model.kinematics(), data.kinematics(), q);
  const KinematicData& kd = data.kinematics();
  const std::vector<CollisionPair> pairs = collidingPairs(model, data, q);
  std::printf("q = [");
  for (int i = 0; i < q.size(); ++i) std::printf("%s%.4f", i > 0 ? " " : "", q[i]);
  std::printf("]: %s\n", pairs.empty() ? "collision-free" : "IN COLLISION");
  for (const CollisionPair& p : pairs) {
    std::printf("  in contact: %s\n", pairName(model, data, p).c_str());
  }
  const DistanceResult self = minimumSelfDistance(model, data, kd);
  if (std::isfinite(self.distance)) {
    std::printf("  self clearance %.4f m (%s)\n", self.distance,
                pairName(model, data, self.pair).c_str());
  }
  if (data.numObstacles() > 0) {
    const DistanceResult world = minimumWorldDistance(model, data, kd);
    std::printf("  world clearance %.4f m (%s)\n", world.distance,
                pairName(model, data, world.pair).c_str());
  }
}

void reportMatrix(const CheckArguments& a, const CollisionModel& model) {
  const AllowedCollisionMatrix& acm = model.allowedCollisions();
  if (!a.robot.srdf.empty()) {
    std::printf("allowed-collision matrix from %s%s\n", a.robot.srdf.c_str(),
                a.acm.empty() ? "" : (" and " + a.acm).c_str());
  } else if (!a.acm.empty()) {
    std::printf("allowed-collision matrix from %s\n", a.acm.c_str());
  } else {
    std::printf("allowed-collision matrix sampled from %d configurations\n", a.samples);
  }
  std::printf("  allowed pairs: %d adjacent, %d always, %d never, %d user\n",
              acm.count(AllowedReason::kAdjacent), acm.count(AllowedReason::kAlways),
              acm.count(AllowedReason::kNever), acm.count(AllowedReason::kUser));
  if (!a.save_acm.empty()) {
    saveAllowedCollisionMatrix(acm, model.robotName(), a.save_acm);
    std::printf("  written to %s\n", a.save_acm.c_str());
  }
}

/// Collision-free IK for the --ik goal from q; reports the solution.
int collisionFreeIk(const CheckArguments& a, const CollisionModel& model, CollisionData& data,
                    const VectorXd& q) {
  const Isometry3d X_BG = poseFromXyzRpy(a.ik);
  const IkTarget target =
      a.ik.size() == 3 ? IkTarget::position(X_BG.translation()) : IkTarget::pose(X_BG);
  IkWorkspace workspace(model.kinematics());
  IkOptions options;
  options.timeout = 0.5;
  options.max_attempts = 200;
  options.rng_seed = a.seed;
  CollisionFreeIkStats stats;
  const IkResult r = solveCollisionFree(model, data, workspace, target, q, options, {}, &stats);
  std::printf("collision-free IK: %s after %d attempts (%d solutions, %d in collision), %.2f ms\n",
              statusName(r.status), stats.attempts, stats.solutions, stats.rejected,
              1e3 * r.seconds);
  if (!r.success()) return 1;
  std::printf("  position error %.2e m, orientation error %.2e rad\n", r.position_error,
              r.orientation_error);
  report(model, data, r.q);
  return 0;
}

}  // namespace

int runCheck(const std::vector<std::string>& args) {
  CheckArguments a;
  ArgParser p("cyclik check",
              "Collision check of a configuration of the robot (its <collision> geometry,\n"
              "meshes through assimp) in a scene: the verdict, the pairs in contact, the\n"
              "clearances; with --ik, collision-free IK from it. The scene file format is in\n"
              "include/cyclik/collision/collision_world.hpp, the matrix file format in\n"
              "include/cyclik/collision/allowed_collision_matrix.hpp.");
  p.positional("ROBOT.urdf", "the robot", &a.robot.urdf)
      .numbers("--q", "Q1 ... Qn", "the configuration (default: 0 moved into the limits)", &a.q)
      .option("--scene", "FILE",
              "obstacles: a MoveIt PlanningScene (.yaml) in the robot's world frame, or a JSON "
              "scene file",
              &a.scene)
      .option("--acm", "FILE",
              "allowed pairs to add to the adjacent (and the SRDF's) pairs instead of sampling",
              &a.acm)
      .option("--samples", "N", "configurations sampled for the matrix (without an SRDF)",
              &a.samples)
      .option("--save-acm", "FILE", "write the matrix", &a.save_acm)
      .numbers("--ik", "X Y Z [ROLL PITCH YAW]",
               "collision-free IK for the tool (m, degrees, in the chain's base frame; position\n"
               "only without the angles), starting from q",
               &a.ik, {3, 6})
      .option("--seed", "N", "seed of the matrix sampling and the IK restarts", &a.seed);
  wholeRobotOptions(p, &a.robot);
  if (!p.parse(args)) return 0;
  if (a.samples < 1) throw p.error("--samples must be at least 1");

  const LoadedRobot robot = loadRobotOf(p, a.robot, a.acm, a.samples, a.seed);
  const CollisionModel& model = *robot.model;
  const KinematicModel& kinematics = model.kinematics();
  VectorXd q = VectorXd::Zero(kinematics.nq());
  if (p.given("--q")) q = configuration(p, "--q", a.q, kinematics);
  reportMatrix(a, model);
  CollisionWorld world;
  if (!a.scene.empty()) {
    world = loadWorldOf(a.scene, robot, a.robot.package_dirs, "");
    std::printf("scene %s: %d obstacles\n", a.scene.c_str(), world.size());
  }
  CollisionData data(model, world);
  if (p.given("--q")) {
    for (const LimitAdjustment& moved :
         moveIntoLimits(kinematics, q, "--q", kLimitTolerance)) {
      std::printf("--q: %s\n", describe(kinematics, moved).c_str());
    }
  } else {
    for (int i = 0; i < kinematics.nq(); ++i) {
      if (kinematics.variable(i).bounded()) {
        q[i] = std::min(std::max(q[i], kinematics.lowerLimits()[i]), kinematics.upperLimits()[i]);
      }
    }
  }
  report(model, data, q);
  return a.ik.empty() ? 0 : collisionFreeIk(a, model, data, q);
}

}  // namespace cyclik::tool
