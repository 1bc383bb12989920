// Demo 01: inverse kinematics to a Cartesian goal with one of the paper's five methods.
//
//   01_ik_cartesian_goal ROBOT.urdf --goal X Y Z [ROLL PITCH YAW] [options]
//
// The goal is the pose of the tip frame in the base frame (m; roll/pitch/yaw in degrees, URDF
// convention R = Rz(yaw) Ry(pitch) Rx(roll)); without ROLL PITCH YAW only the position counts.
// Attempts start from random configurations drawn from --seed until one reaches the goal.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "cyclik/kinematics/error.hpp"
#include "cyclik/kinematics/ik.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/kinematics/random.hpp"
#include "cyclik/urdf/urdf_loader.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

const char* const kUsage =
    "usage: 01_ik_cartesian_goal ROBOT.urdf --goal X Y Z [ROLL PITCH YAW] [options]\n"
    "  --base LINK --tip LINK      chain (default: URDF root to its only leaf)\n"
    "  --method nccd|fccd|pccd|jt|jp  IK method (default nccd)\n"
    "  --grouped                   N-CCD: update coupled variables in groups (Eq. 16)\n"
    "  --sigma S                   kappa = 1/(S W), Eq. 17 (default 0.15)\n"
    "  --tolerance P R             position (m) and orientation (rad) tolerance\n"
    "                              (default 1e-4 1e-3)\n"
    "  --iterations N              iterations per attempt (default 1000)\n"
    "  --attempts N                random starts (default 20)\n"
    "  --seed N                    seed of the random starts (default 1)\n";

struct Arguments {
  std::string urdf;
  cyclik::UrdfChain chain;
  std::vector<double> goal;
  cyclik::IkOptions options;
  int attempts = 20;
  unsigned long seed = 1;
};

[[noreturn]] void fail(const std::string& message) {
  std::fprintf(stderr, "error: %s\n%s", message.c_str(), kUsage);
  std::exit(2);
}

double number(const std::string& flag, const char* text) {
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(value)) {
    fail("argument of " + flag + " is not a finite number: '" + text + "'");
  }
  return value;
}

Arguments parse(int argc, char** argv) {
  Arguments args;
  args.options.max_iterations = 1000;
  args.options.position_tolerance = 1e-4;
  args.options.orientation_tolerance = 1e-3;
  std::vector<std::string> a(argv + 1, argv + argc);
  auto need = [&](size_t i, size_t count, const std::string& flag) {
    if (i + count >= a.size()) {
      fail(flag + " needs " + std::to_string(count) + " value(s)");
    }
  };
  for (size_t i = 0; i < a.size(); ++i) {
    const std::string& flag = a[i];
    if (flag == "--help" || flag == "-h") {
      std::printf("%s", kUsage);
      std::exit(0);
    } else if (flag == "--goal") {
      size_t k = i + 1;
      while (k < a.size() && a[k].rfind("--", 0) != 0 && args.goal.size() < 6) {
        args.goal.push_back(number(flag, a[k].c_str()));
        ++k;
      }
      if (args.goal.size() != 3 && args.goal.size() != 6)
        fail("--goal needs X Y Z [ROLL PITCH YAW]");
      i = k - 1;
    } else if (flag == "--base" || flag == "--tip" || flag == "--method" || flag == "--sigma" ||
               flag == "--iterations" || flag == "--attempts" || flag == "--seed") {
      need(i, 1, flag);
      const std::string value = a[++i];
      if (flag == "--base") args.chain.base_link = value;
      if (flag == "--tip") args.chain.tip_link = value;
      if (flag == "--sigma") args.options.sigma = number(flag, value.c_str());
      if (flag == "--iterations")
        args.options.max_iterations = static_cast<int>(number(flag, value.c_str()));
      if (flag == "--attempts") args.attempts = static_cast<int>(number(flag, value.c_str()));
      if (flag == "--seed") args.seed = static_cast<unsigned long>(number(flag, value.c_str()));
      if (flag == "--method") {
        if (value == "nccd")
          args.options.method = cyclik::IkMethod::kNccd;
        else if (value == "fccd")
          args.options.method = cyclik::IkMethod::kFccd;
        else if (value == "pccd")
          args.options.method = cyclik::IkMethod::kPccd;
        else if (value == "jt")
          args.options.method = cyclik::IkMethod::kJacobianTranspose;
        else if (value == "jp")
          args.options.method = cyclik::IkMethod::kPseudoInverse;
        else
          fail("--method must be one of nccd, fccd, pccd, jt, jp, not '" + value + "'");
      }
    } else if (flag == "--tolerance") {
      need(i, 2, flag);
      args.options.position_tolerance = number(flag, a[++i].c_str());
      args.options.orientation_tolerance = number(flag, a[++i].c_str());
    } else if (flag == "--grouped") {
      args.options.coupling = cyclik::CouplingUpdate::kGrouped;
    } else if (flag.rfind("--", 0) == 0) {
      fail("unknown option '" + flag + "'");
    } else if (args.urdf.empty()) {
      args.urdf = flag;
    } else {
      fail("unexpected argument '" + flag + "'");
    }
  }
  if (args.urdf.empty()) fail("no URDF file given");
  if (args.goal.empty()) fail("no --goal given");
  if (!(args.options.sigma > 0.0)) fail("--sigma must be positive");
  if (!(args.options.position_tolerance > 0.0) || !(args.options.orientation_tolerance > 0.0)) {
    fail("--tolerance values must be positive");
  }
  if (args.options.max_iterations < 1) fail("--iterations must be at least 1");
  if (args.attempts < 1) fail("--attempts must be at least 1");
  return args;
}

}  // namespace

int main(int argc, char** argv) {
  const Arguments args = parse(argc, argv);
  try {
    const cyclik::KinematicModel model = cyclik::loadUrdfModel(args.urdf, args.chain);
    std::string why;
    if (!cyclik::supportsMethod(model, args.options.method, &why)) {
      std::fprintf(stderr, "error: %s\n", why.c_str());
      return 2;
    }
    cyclik::IkTarget target;
    target.X_BG.translation() << args.goal[0], args.goal[1], args.goal[2];
    target.position_only = args.goal.size() == 3;
    if (!target.position_only) {
      const double deg = kPi / 180.0;
      target.X_BG.linear() = (Eigen::AngleAxisd(args.goal[5] * deg, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(args.goal[4] * deg, Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(args.goal[3] * deg, Eigen::Vector3d::UnitX()))
                                 .toRotationMatrix();
    }
    std::printf("robot %s: %d variables, %d actuators%s, W = %.3f m, chain %s -> %s\n",
                model.name().c_str(), model.nq(), model.numActuators(),
                model.isCoupled() ? " (coupled)" : "", model.length(), model.baseFrame().c_str(),
                model.tipFrame().c_str());
    std::printf("goal: position (%.4f, %.4f, %.4f) m%s; method %s, sigma %.3g\n", args.goal[0],
                args.goal[1], args.goal[2],
                target.position_only ? " (position only)" : " and orientation",
                cyclik::methodName(args.options.method), args.options.sigma);

    cyclik::KinematicData data(model);
    cyclik::IkWorkspace workspace(model);
    cyclik::Rng rng(args.seed);
    cyclik::IkResult best;
    int total_iterations = 0;
    for (int attempt = 1; attempt <= args.attempts; ++attempt) {
      const Eigen::VectorXd q_start = cyclik::randomConfiguration(model, rng);
      cyclik::IkResult r = cyclik::solveIk(model, data, workspace, target, q_start, args.options);
      total_iterations += r.iterations;
      r.attempts = attempt;
      if (attempt == 1 || r.success() || r.position_error < best.position_error) best = r;
      if (r.success()) break;
    }
    std::printf("status: %s after %d attempt(s), %d iterations in all (%d in the last)\n",
                cyclik::statusName(best.status), best.attempts, total_iterations, best.iterations);
    std::printf("q:\n");
    for (int i = 0; i < model.nq(); ++i) {
      std::printf("  %-24s % .6f\n", model.variable(i).name.c_str(), best.q[i]);
    }
    cyclik::forwardKinematics(model, data, best.q);
    const Eigen::Vector3d p = data.X_BE.translation();
    std::printf("tip at q: (%.6f, %.6f, %.6f) m\n", p.x(), p.y(), p.z());
    std::printf("position error: %.3e m, orientation error: %.3e rad\n", best.position_error,
                best.orientation_error);
    return best.success() ? 0 : 1;
  } catch (const cyclik::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
