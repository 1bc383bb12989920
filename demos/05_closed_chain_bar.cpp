// Demo 05: closed-chain motion of two arms holding a bar.
//
//   05_closed_chain_bar [TWO_ARM.urdf] [--space projected|atlas|tangent] [--time SECONDS]
//                       [--seed N]
//
// The two-arm model (default models/dual_arm.urdf, run from the repository root) holds a
// 0.3 m bar between its tools, which face each other, and carries it from in front of a box on
// the table, just above the box's top, to behind the box and lower: the bar has to go over the
// box (the direct motion on the constraint is blocked by the bar against the box; the arms
// alone would pass beside it), which the demo checks and prints (the problem is
// demos::barProblem() in constrained_problems.hpp, shared with its benchmark). The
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

#include <ompl/geometric/SimpleSetup.h>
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

#include "constrained_problems.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/urdf/urdf_loader.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;
using namespace cyclik;

namespace {

const char* const kUsage =
    "usage: 05_closed_chain_bar [TWO_ARM.urdf] [--space projected|atlas|tangent] "
    "[--time SECONDS] [--seed N]\n";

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
    const demos::ConstrainedProblem problem = demos::barProblem(urdf, seed);
    const KinematicModel& chain = *problem.model;
    // The single-arm models, for the independent check of the closed chain along the path.
    const KinematicModel left = loadUrdfModel(urdf, {"base_link", "left_tool"});
    const KinematicModel right = loadUrdfModel(urdf, {"base_link", "right_tool"});
    const auto& constraint = problem.constraint;
    const demos::ConstrainedSpace space = demos::constrainedSpace(problem, space_name);
    og::SimpleSetup ss = demos::simpleSetup(space, problem);
    const bool direct = demos::directMotionFree(ss);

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
    const Isometry3d X_ref = relative(problem.start);
    double worst_angle = 0.0, worst_distance = 0.0;
    bool valid = true;
    for (size_t i = 0; i < path.getStateCount(); ++i) {
      const double* x = planners::jointValues(*space.space, path.getState(i));
      const VectorXd q = Eigen::Map<const VectorXd>(x, chain.nq());
      const Isometry3d X_lr = relative(q);
      worst_angle = std::max(worst_angle,
                             Eigen::AngleAxisd(X_ref.linear().transpose() * X_lr.linear()).angle());
      worst_distance = std::max(worst_distance, (X_lr.translation() - X_ref.translation()).norm());
      valid = valid && space.validity->isValidConfiguration(q);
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
