// Demo 05: closed-chain motion of two arms holding a bar.
//
//   05_closed_chain_bar [TWO_ARM.urdf] [--space projected|atlas|tangent] [--time SECONDS]
//                       [--seed N]
//
// The two-arm model (default models/dual_arm.urdf, run from the repository root) holds a
// 0.3 m bar between its tools, which face each other, and carries it from in front of a box on
// the table, just above the box's top, to behind the box and lower: the bar has to go over the
// box (the direct motion on the constraint is blocked by the bar against the box; the arms
// alone would pass beside it), which the demo checks and prints. The
// closed chain is one serial chain from the left tool through the torso to the right tool
// (UrdfChain{"left_tool", "right_tool"}); the constraint keeps the right tool's pose in the left
// tool's frame (cyclik::planners::ClosedChainConstraint: analytic Jacobian, cyclik projection) on
// OMPL's ProjectedStateSpace (or AtlasStateSpace / TangentBundleStateSpace). The validity
// checker sees both arms, the torso and the box in the URDF root frame (the collision model of
// such a chain is anchored there). The bar is a collision body of the left tool.
//
// Prints the planning time, the path length and the largest closed-chain error along the
// simplified and interpolated path, measured independently with the two single-arm models
// (base_link to each tool): the rotation (rad) and translation (m) of the relative tool pose.

#include <ompl/base/ConstrainedSpaceInformation.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/constraint/AtlasStateSpace.h>
#include <ompl/base/spaces/constraint/ProjectedStateSpace.h>
#include <ompl/base/spaces/constraint/TangentBundleStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>

#include "cyclik/collision/collision_model.hpp"
#include "cyclik/collision/collision_world.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/kinematics/random.hpp"
#include "cyclik/kinematics/solver.hpp"
#include "cyclik/planners/constraints.hpp"
#include "cyclik/planners/joint_state_space.hpp"
#include "cyclik/planners/state_validity_checker.hpp"
#include "cyclik/urdf/urdf_collision.hpp"
#include "cyclik/urdf/urdf_loader.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using namespace cyclik;

namespace {

const char* const kUsage =
    "usage: 05_closed_chain_bar [TWO_ARM.urdf] [--space projected|atlas|tangent] "
    "[--time SECONDS] [--seed N]\n";

constexpr double kHalfBar = 0.15;  // m

/// The tool poses (in base_link) holding the bar centred at c, turned by yaw about the
/// vertical: tool z axes along the bar, facing each other, tool x up.
void toolPoses(const Vector3d& c, double yaw, Isometry3d& X_left, Isometry3d& X_right) {
  const Matrix3d R = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  Matrix3d left, right;
  left.col(0) = Vector3d::UnitZ();
  left.col(2) = -Vector3d::UnitY();
  left.col(1) = left.col(2).cross(left.col(0));
  right.col(0) = Vector3d::UnitZ();
  right.col(2) = Vector3d::UnitY();
  right.col(1) = right.col(2).cross(right.col(0));
  X_left = Isometry3d::Identity();
  X_left.linear() = R * left;
  X_left.translation() = c + R * Vector3d(0, kHalfBar, 0);
  X_right = Isometry3d::Identity();
  X_right.linear() = R * right;
  X_right.translation() = c + R * Vector3d(0, -kHalfBar, 0);
}

/// IK of one arm for a tool pose, from `seed_q` first, then random restarts.
bool armIk(const KinematicModel& arm, const Isometry3d& X, const VectorXd& seed_q,
           std::uint64_t seed, VectorXd& q) {
  KinematicData data(arm);
  SolverWorkspace workspace(arm);
  SolveOptions options;
  options.timeout = 10.0;  // the attempt cap ends the solve: the same seed, the same result
  options.max_attempts = 50;
  options.seed = seed;
  options.preference = SolvePreference::kFirst;
  const IkResult r = solve(arm, data, workspace, IkTarget::pose(X), seed_q, options);
  if (!r.success()) return false;
  q = r.q;
  return true;
}

/// The two-arm configuration (chain order) holding the bar at c, yaw; collision-free. The
/// first IK attempt of each arm starts from `near` (chain order), which keeps the arms' posture.
bool holdBar(const KinematicModel& chain, const KinematicModel& left, const KinematicModel& right,
             const planners::StateValidityChecker& svc, const Vector3d& c, double yaw,
             const VectorXd& near, std::uint64_t seed, VectorXd& q) {
  Isometry3d X_l, X_r;
  toolPoses(c, yaw, X_l, X_r);
  Rng rng(seed);
  for (int attempt = 0; attempt < 30; ++attempt) {
    VectorXd sl(7), sr(7);
    for (int i = 0; i < 7; ++i) {
      sl[i] = near[chain.variableIndex(left.variable(i).name)];
      sr[i] = near[chain.variableIndex(right.variable(i).name)];
    }
    if (attempt > 0) {
      randomConfiguration(left, rng, sl);
      randomConfiguration(right, rng, sr);
    }
    VectorXd ql, qr;
    if (!armIk(left, X_l, sl, seed + 2 * static_cast<std::uint64_t>(attempt), ql) ||
        !armIk(right, X_r, sr, seed + 2 * static_cast<std::uint64_t>(attempt) + 1, qr)) {
      continue;
    }
    q.resize(chain.nq());
    for (int i = 0; i < 7; ++i) {
      q[chain.variableIndex(left.variable(i).name)] = ql[i];
      q[chain.variableIndex(right.variable(i).name)] = qr[i];
    }
    if (svc.isValidConfiguration(q)) return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  std::string urdf = "models/dual_arm.urdf";
  std::string space_name = "projected";
  double time_limit = 20.0;
  std::uint64_t seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    if (a == "--space" && has) {
      space_name = argv[++i];
    } else if (a == "--time" && has) {
      time_limit = std::atof(argv[++i]);
    } else if (a == "--seed" && has) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "-h" || a == "--help") {
      std::printf("%s", kUsage);
      return 0;
    } else if (!a.empty() && a[0] != '-') {
      urdf = a;
    } else {
      std::fprintf(stderr, "error: unknown argument '%s'\n%s", a.c_str(), kUsage);
      return 2;
    }
  }
  if (space_name != "projected" && space_name != "atlas" && space_name != "tangent") {
    std::fprintf(stderr, "error: --space must be projected, atlas or tangent\n%s", kUsage);
    return 2;
  }
  try {
    ompl::RNG::setSeed(seed);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const KinematicModel chain = loadUrdfModel(urdf, {"left_tool", "right_tool"});
    const KinematicModel left = loadUrdfModel(urdf, {"base_link", "left_tool"});
    const KinematicModel right = loadUrdfModel(urdf, {"base_link", "right_tool"});
    // The bar is a body of the left tool (a cylinder along its z axis towards the right tool,
    // 1 cm clear of both tools' spheres), so that the validity checker sees it against the
    // table, the box and both arms.
    RobotGeometry geometry = loadUrdfGeometry(urdf, chain);
    bool has_left_tool = false;
    for (LinkGeometry& link : geometry.links) {
      if (link.link != "left_tool") continue;
      GeometryElement bar;
      bar.index = static_cast<int>(link.elements.size());
      bar.name = "bar";
      bar.shape = ShapeDescription::cylinder(0.02, 2.0 * kHalfBar - 0.08);
      bar.X_LG.translation() = Vector3d(0.0, 0.0, kHalfBar);
      link.elements.push_back(bar);
      has_left_tool = true;
    }
    if (!has_left_tool) {
      std::fprintf(stderr, "error: %s: no link 'left_tool' to hold the bar\n", urdf.c_str());
      return 1;
    }
    auto collision = std::make_shared<const CollisionModel>(buildCollisionModel(chain, geometry));
    // A table in front of the robot and a box on it, in the URDF root frame.
    CollisionWorld world;
    Isometry3d X = Isometry3d::Identity();
    X.translation() = Vector3d(0.75, 0.0, 0.8);
    world.addBox("table", Vector3d(0.5, 1.2, 0.04), X);
    X.translation() = Vector3d(0.6, 0.0, 0.97);
    world.addBox("box", Vector3d(0.2, 0.2, 0.3), X);

    auto ambient = std::make_shared<planners::JointStateSpace>(chain);
    // The constraint is made from the start configuration; make a placeholder space first for
    // the validity checker that selects start and goal.
    auto plain = std::make_shared<ob::SpaceInformation>(ambient);
    const planners::StateValidityChecker select(plain, collision, world);
    VectorXd q_start, q_goal;
    // Elbows bent, hands forward: the posture the IK starts from.
    VectorXd posture = VectorXd::Zero(chain.nq());
    const double deg = M_PI / 180.0;
    const double arm_l[7] = {20, 50, 0, -70, 0, 40, 0};
    const double arm_r[7] = {-20, 50, 0, -70, 0, 40, 0};
    for (int j = 0; j < 7; ++j) {
      posture[chain.variableIndex("left_joint_" + std::to_string(j + 1))] = arm_l[j] * deg;
      posture[chain.variableIndex("right_joint_" + std::to_string(j + 1))] = arm_r[j] * deg;
    }
    if (!holdBar(chain, left, right, select, Vector3d(0.45, 0.0, 1.15), 0.0, posture, seed,
                 q_start)) {
      std::fprintf(stderr, "error: no collision-free start configuration holding the bar\n");
      return 1;
    }
    auto constraint = planners::ClosedChainConstraint::atConfiguration(chain, q_start);
    // The goal by continuation: the bar raised clear of the box, carried over it and lowered
    // behind it, each IK starting from the last solution, so that the arms keep their posture
    // (the same branch of the closed chain).
    const Vector3d c0(0.45, 0.0, 1.15);
    const Vector3d waypoints[] = {{0.45, 0.0, 1.35}, {0.75, 0.0, 1.35}, {0.75, 0.0, 1.05}};
    q_goal = q_start;
    bool reached = true;
    Vector3d from = c0;
    std::uint64_t step = 0;
    for (int w = 0; w < 3 && reached; ++w) {
      for (int k = 1; k <= 5 && reached; ++k) {
        const double t = k / 5.0;
        const Vector3d c = from + t * (waypoints[w] - from);
        VectorXd next;
        reached = holdBar(chain, left, right, select, c, 0.0, q_goal,
                          seed + 1000 + ++step, next);
        if (reached) q_goal = next;
      }
      from = waypoints[w];
    }
    if (!reached || !constraint->project(q_goal) || !select.isValidConfiguration(q_goal)) {
      std::fprintf(stderr, "error: no collision-free goal configuration holding the bar\n");
      return 1;
    }

    ob::ConstrainedStateSpacePtr css;
    ob::ConstrainedSpaceInformationPtr csi;
    if (space_name == "projected") {
      css = std::make_shared<ob::ProjectedStateSpace>(ambient, constraint);
      csi = std::make_shared<ob::ConstrainedSpaceInformation>(css);
    } else if (space_name == "atlas") {
      css = std::make_shared<ob::AtlasStateSpace>(ambient, constraint);
      csi = std::make_shared<ob::ConstrainedSpaceInformation>(css);
    } else {
      css = std::make_shared<ob::TangentBundleStateSpace>(ambient, constraint);
      csi = std::make_shared<ob::TangentBundleSpaceInformation>(css);
    }
    auto svc = std::make_shared<planners::StateValidityChecker>(csi, collision, world);
    csi->setStateValidityChecker(svc);
    css->setup();
    og::SimpleSetup ss(csi);
    ob::ScopedState<> start(css), goal(css);
    start->as<ob::ConstrainedStateSpace::StateType>()->copy(q_start);
    goal->as<ob::ConstrainedStateSpace::StateType>()->copy(q_goal);
    if (space_name != "projected") {
      css->as<ob::AtlasStateSpace>()->anchorChart(start.get());
      css->as<ob::AtlasStateSpace>()->anchorChart(goal.get());
    }
    ss.setStartAndGoalStates(start, goal);
    ss.setPlanner(std::make_shared<og::RRTConnect>(csi));
    // Whether the direct motion on the constraint (the geodesic from start to goal) is free.
    const bool direct = csi->checkMotion(start.get(), goal.get());

    const auto t0 = std::chrono::steady_clock::now();
    const ob::PlannerStatus status = ss.solve(time_limit);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf(
        "two arms %s: %d joints on the tool-to-tool chain, space %s, closed chain "
        "(co-dimension %u)\n",
        chain.name().c_str(), chain.nq(), space_name.c_str(), constraint->getCoDimension());
    std::printf("direct motion on the constraint from start to goal: %s\n",
                direct ? "free" : "blocked (the box, a limit or the manifold)");
    std::printf("status: %s, planning time %.3f s\n", status.asString().c_str(), seconds);
    if (status != ob::PlannerStatus::EXACT_SOLUTION) return 1;
    ss.simplifySolution(2.0);
    og::PathGeometric& path = ss.getSolutionPath();
    path.interpolate();

    // Independent check with the single-arm models.
    KinematicData dl(left), dr(right);
    forwardKinematics(left, dl, VectorXd::Zero(7));
    const auto relative = [&](const VectorXd& q) {
      VectorXd ql(7), qr(7);
      for (int i = 0; i < 7; ++i) {
        ql[i] = q[chain.variableIndex(left.variable(i).name)];
        qr[i] = q[chain.variableIndex(right.variable(i).name)];
      }
      forwardKinematics(left, dl, ql);
      forwardKinematics(right, dr, qr);
      return Isometry3d(dl.X_BE.inverse() * dr.X_BE);
    };
    const Isometry3d X_ref = relative(q_start);
    double worst_angle = 0.0, worst_distance = 0.0;
    bool valid = true;
    for (size_t i = 0; i < path.getStateCount(); ++i) {
      const double* x = planners::jointValues(*css, path.getState(i));
      const VectorXd q = Eigen::Map<const VectorXd>(x, chain.nq());
      const Isometry3d X_lr = relative(q);
      worst_angle = std::max(worst_angle,
                             Eigen::AngleAxisd(X_ref.linear().transpose() * X_lr.linear()).angle());
      worst_distance = std::max(worst_distance, (X_lr.translation() - X_ref.translation()).norm());
      valid = valid && svc->isValidConfiguration(q);
    }
    std::printf("path: %zu states (interpolated), length %.3f (joint space, rad)\n",
                path.getStateCount(), path.length());
    std::printf("max closed-chain error along the path: %.2e rad, %.2e m (tolerance %.0e)\n",
                worst_angle, worst_distance, constraint->getTolerance());
    std::printf("every state valid (limits, both arms, the bar, table, box): %s\n",
                valid ? "yes" : "NO");
    return valid ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
