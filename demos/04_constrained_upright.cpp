// Demo 04: constrained planning with the tool kept upright.
//
//   04_constrained_upright [ROBOT.urdf] [--space projected|atlas|tangent] [--time SECONDS]
//                          [--seed N] [--down]
//
// A single 7-axis arm (default models/lwa3.urdf, run from the repository root) carries a full
// cup: its tool z axis stays vertical (up; lwa3's tool0 z points back along the last link, so
// the hand points down; free rotation about the vertical) while it moves from one side of a post to
// the other, 10 cm below the post's top, so that the arm has to go around it (the direct motion
// on the constraint is blocked, which the demo checks and prints). The goal configuration is the
// IK solution nearest to the start, on the start's branch (the problem is
// demos::uprightProblem() in constrained_problems.hpp, shared with its benchmark). The constraint is
// cyclik::planners::AxisConstraint (analytic Jacobian, cyclik's projection) on OMPL's
// ProjectedStateSpace (or AtlasStateSpace / TangentBundleStateSpace); the states are checked by
// cyclik's validity checker (limits, self collision, the post). Prints the planning time, the
// path length, and the largest constraint error (the tool axis' angle from the vertical,
// measured with forward kinematics) along the simplified and interpolated path.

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

namespace ob = ompl::base;
namespace og = ompl::geometric;
using namespace cyclik;

namespace {

const char* const kUsage =
    "usage: 04_constrained_upright [ROBOT.urdf] [--space projected|atlas|tangent] "
    "[--time SECONDS] [--seed N] [--down]\n"
    "  --down   hold the tool z axis down instead of up\n";

}  // namespace

int main(int argc, char** argv) {
  std::string urdf = "models/lwa3.urdf";
  std::string space_name = "projected";
  double time_limit = 10.0;
  std::uint64_t seed = 1;
  bool down = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    if (a == "--space" && has) {
      space_name = argv[++i];
    } else if (a == "--time" && has) {
      time_limit = std::atof(argv[++i]);
    } else if (a == "--seed" && has) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--down") {
      down = true;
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
    const demos::ConstrainedProblem problem = demos::uprightProblem(urdf, seed, down);
    const KinematicModel& model = *problem.model;
    const auto& constraint = problem.constraint;
    const Vector3d vertical(0.0, 0.0, down ? -1.0 : 1.0);
    const demos::ConstrainedSpace space = demos::constrainedSpace(problem, space_name);
    og::SimpleSetup ss = demos::simpleSetup(space, problem);
    const bool direct = demos::directMotionFree(ss);

    const auto t0 = std::chrono::steady_clock::now();
    const ob::PlannerStatus status = ss.solve(time_limit);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("robot %s, %d joints, space %s, constraint: tool z vertical (co-dimension %u)\n",
                model.name().c_str(), model.nq(), space_name.c_str(), constraint->getCoDimension());
    std::printf("direct motion on the constraint from start to goal: %s\n",
                direct ? "free" : "blocked (the post, a limit or the manifold)");
    std::printf("status: %s, planning time %.3f s\n", status.asString().c_str(), seconds);
    if (status != ob::PlannerStatus::EXACT_SOLUTION) return 1;
    ss.simplifySolution(1.0);
    og::PathGeometric& path = ss.getSolutionPath();
    path.interpolate();
    // Independent check: tool axis angle from the vertical by forward kinematics.
    KinematicData data(model);
    double worst = 0.0;
    bool valid = true;
    for (size_t i = 0; i < path.getStateCount(); ++i) {
      const double* x = planners::jointValues(*space.space, path.getState(i));
      const VectorXd q = Eigen::Map<const VectorXd>(x, model.nq());
      forwardKinematics(model, data, q);
      const Vector3d z = data.X_BE.linear().col(2);
      worst = std::max(worst, std::atan2(z.cross(vertical).norm(), z.dot(vertical)));
      valid = valid && space.validity->isValidConfiguration(q);
    }
    std::printf("path: %zu states (interpolated), length %.3f (joint space, rad)\n",
                path.getStateCount(), path.length());
    std::printf("max constraint error along the path: %.2e rad (tolerance %.0e)\n", worst,
                constraint->getTolerance());
    std::printf("every state valid (limits, self collision, post): %s\n", valid ? "yes" : "NO");
    return valid ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
