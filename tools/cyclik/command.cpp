#include "command.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "cyclik/collision/moveit_scene.hpp"
#include "cyclik/kinematics/format.hpp"

namespace cyclik::tool {

void robotOptions(ArgParser& p, UrdfChain* chain, std::vector<std::string>* package_dirs) {
  p.option("--base", "LINK", "base of the chain (default: the URDF root)", &chain->base_link)
      .option("--tip", "LINK", "tip of the chain (default: the only leaf)", &chain->tip_link);
  if (package_dirs != nullptr) {
    p.repeated("--package-dir", "DIR", "directory holding ROS packages (package:// URIs)",
               package_dirs);
  }
}

void wholeRobotOptions(ArgParser& p, RobotArguments* robot) {
  p.option("--srdf", "FILE",
           "the robot's SRDF: planning groups, world frame, allowed collisions (stock files: "
           "pairs of links the URDF lacks are skipped and said)",
           &robot->srdf)
      .option("--group", "NAME", "the SRDF planning group to plan (one chain; needs --srdf)",
              &robot->group)
      .repeated("--hold", "JOINT=VALUE",
                "the value of a joint that is not planned (rad, m; default 0 moved into its "
                "limits)",
                &robot->hold)
      .repeated("--exclude-link", "LINK", "leave the link's geometry out of collision checks",
                &robot->exclude)
      .flag("--strict-srdf", "refuse SRDF pairs naming links the URDF lacks", &robot->strict_srdf);
  robotOptions(p, &robot->chain, &robot->package_dirs);
}

LoadedRobot loadRobotOf(const ArgParser& p, const RobotArguments& a, const std::string& acm_file,
                        int samples, std::uint64_t seed) {
  if (!a.group.empty() && a.srdf.empty()) throw p.error("--group needs --srdf");
  if (!a.group.empty() && (!a.chain.base_link.empty() || !a.chain.tip_link.empty())) {
    throw p.error("give --group or --base/--tip, not both");
  }
  RobotDescription d;
  d.urdf = a.urdf;
  d.srdf = a.srdf;
  d.group = a.group;
  d.base_link = a.chain.base_link;
  d.tip_link = a.chain.tip_link;
  d.package_dirs = a.package_dirs;
  d.excluded_links = a.exclude;
  d.strict_srdf = a.strict_srdf;
  d.acm_file = acm_file;
  d.acm_samples = samples;
  d.acm_rng_seed = seed;
  for (const std::string& h : a.hold) {
    const size_t eq = h.find('=');
    char* end = nullptr;
    const double value = eq == std::string::npos ? 0.0 : std::strtod(h.c_str() + eq + 1, &end);
    if (eq == std::string::npos || eq == 0 || end == h.c_str() + eq + 1 || *end != '\0' ||
        !std::isfinite(value)) {
      throw p.error("--hold takes JOINT=VALUE (a finite number), not '" + h + "'");
    }
    d.joint_values[h.substr(0, eq)] = value;
  }
  const LoadedRobot robot = loadRobot(d);
  const CollisionModel& m = *robot.model;
  const KinematicModel& km = m.kinematics();
  std::printf("robot %s: %s %s -> %s, %d variables; world frame %s\n", m.robotName().c_str(),
              robot.group.empty() ? "chain" : ("group " + robot.group + ":").c_str(),
              km.baseFrame().c_str(), km.tipFrame().c_str(), km.nq(), robot.world_frame.c_str());
  if (!robot.held_values.empty()) {
    std::string held;
    for (const auto& h : robot.held_values) {
      held += (held.empty() ? "" : ", ") + h.first + "=" + formatNumber(h.second);
    }
    std::printf("  held: %s\n", held.c_str());
  }
  std::printf("  %zu links with geometry, %zu shapes, %d mesh files; %zu links stand still\n",
              m.links().size(), m.shapes().size(), m.numMeshes(), robot.fixed_links.size());
  for (const std::string& w : robot.warnings) std::printf("  warning: %s\n", w.c_str());
  return robot;
}

CollisionWorld loadWorldOf(const std::string& path, const LoadedRobot& robot,
                           const std::vector<std::string>& package_dirs,
                           const std::string& mesh_dir) {
  const auto ends = [&](const char* suffix) {
    const std::string s(suffix);
    return path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
  };
  if (ends(".yaml") || ends(".yml")) return loadMoveItScene(path, robot.sceneOptions(mesh_dir)).world;
  SceneOptions options;
  options.package_dirs = package_dirs;
  return loadScene(path, options);
}

Isometry3d poseFromXyzRpy(const std::vector<double>& v) {
  Isometry3d X = Isometry3d::Identity();
  X.translation() = Vector3d(v[0], v[1], v[2]);
  if (v.size() == 6) {
    const double deg = kPi / 180.0;
    X.linear() = (Eigen::AngleAxisd(v[5] * deg, Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(v[4] * deg, Vector3d::UnitY()) *
                  Eigen::AngleAxisd(v[3] * deg, Vector3d::UnitX()))
                     .toRotationMatrix();
  }
  return X;
}

VectorXd configuration(const ArgParser& parser, const std::string& name,
                       const std::vector<double>& values, const KinematicModel& model) {
  if (static_cast<int>(values.size()) != model.nq()) {
    throw parser.error(name + " takes " + std::to_string(model.nq()) +
                       " numbers (one per variable of " + model.name() + "), not " +
                       std::to_string(values.size()));
  }
  return Eigen::Map<const VectorXd>(values.data(), model.nq());
}

}  // namespace cyclik::tool
