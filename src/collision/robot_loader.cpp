#include "cyclik/collision/robot_loader.hpp"

#include <algorithm>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <utility>

#include "cyclik/collision/allowed_collision_matrix.hpp"
#include "cyclik/kinematics/error.hpp"
#include "cyclik/kinematics/joint.hpp"
#include "cyclik/kinematics/random.hpp"
#include "cyclik/collision/moveit_scene.hpp"
#include "cyclik/kinematics/format.hpp"
#include "cyclik/urdf/srdf.hpp"
#include "cyclik/urdf/urdf_collision.hpp"
#include "cyclik/urdf/urdf_loader.hpp"

namespace cyclik {

namespace fs = std::filesystem;

namespace {

/// The package directories: the given ones, or the URDF's directory and its parent.
std::vector<std::string> packageDirs(const RobotDescription& d) {
  if (!d.package_dirs.empty()) return d.package_dirs;
  std::error_code ec;
  const fs::path dir = fs::absolute(d.urdf, ec).parent_path();
  return {dir.string(), dir.parent_path().string()};
}

/// The pose in its frame F of a link that does not move with q (branch joints at their values).
Isometry3d inFrame(const LinkGeometry& g) {
  Isometry3d X = Isometry3d::Identity();
  for (const BranchJoint& b : g.branch) X = X * b.X_PJ * motionTransform(b.motion, b.value);
  return X * g.X_ML;
}

/// True if the link stands still in W: rigidly attached to B (no actuator, no driven branch
/// joint) in a model whose base does not move, or to the common ancestor A of an anchored one.
bool standsStill(const KinematicModel& kinematics, const RobotGeometry& geometry,
                 const LinkGeometry& g) {
  const bool driven = std::any_of(g.branch.begin(), g.branch.end(),
                                  [](const BranchJoint& b) { return b.actuator >= 0; });
  if (driven) return false;
  if (geometry.anchor_frame >= 0) return g.frame == geometry.anchor_frame;
  return kinematics.frames().at(static_cast<size_t>(g.frame)).actuator < 0;
}

/// X_WL of a link that stands still.
Isometry3d standingPlacement(const KinematicModel& kinematics, const RobotGeometry& geometry,
                             const LinkGeometry& g) {
  if (geometry.anchor_frame >= 0) return geometry.X_WN * inFrame(g);
  return geometry.X_WB * kinematics.frames().at(static_cast<size_t>(g.frame)).X_MF * inFrame(g);
}

AllowedCollisionMatrix allowedCollisions(const RobotDescription& d, const CollisionModel& model,
                                         std::vector<std::string>& warnings) {
  AllowedCollisionMatrix acm = model.allowedCollisions();  // the adjacent pairs
  bool given = false;
  if (!d.srdf.empty()) {
    SrdfCollisionOptions options;
    options.strict = d.strict_srdf;
    acm = loadSrdfAllowedCollisions(model, d.srdf, nullptr, &warnings, options);
    given = true;
  }
  if (!d.acm_file.empty()) {
    acm = mergeAllowedCollisions(acm, loadAllowedCollisionMatrix(d.acm_file, model));
    given = true;
  }
  if (!given && d.acm_samples > 0) {
    Rng rng(d.acm_rng_seed);
    AcmGenerationOptions generation;
    generation.samples = d.acm_samples;
    acm = generateAllowedCollisionMatrix(model, rng, generation);
    warnings.push_back("no SRDF: the allowed-collision matrix is sampled from " +
                       std::to_string(d.acm_samples) + " configurations (seed " +
                       std::to_string(d.acm_rng_seed) + "); pairs never seen in contact there " +
                       "are not checked");
  }
  return acm;
}

/// The chain from the group's base to its tip moves the group's variables and no others.
void checkGroupChain(const RobotDescription& d, const KinematicModel& kinematics,
                     const std::vector<std::string>& variables) {
  std::vector<std::string> chain;
  for (int i = 0; i < kinematics.nq(); ++i) chain.push_back(kinematics.variable(i).name);
  std::vector<std::string> sorted_chain = chain, sorted_group = variables;
  std::sort(sorted_chain.begin(), sorted_chain.end());
  std::sort(sorted_group.begin(), sorted_group.end());
  if (sorted_chain == sorted_group) return;  // in the chain's order
  std::string extra, missing;
  for (const std::string& v : chain) {
    if (std::find(variables.begin(), variables.end(), v) == variables.end()) {
      extra += (extra.empty() ? "" : ", ") + v;
    }
  }
  for (const std::string& v : variables) {
    if (std::find(chain.begin(), chain.end(), v) == chain.end()) {
      missing += (missing.empty() ? "" : ", ") + v;
    }
  }
  throw Error(d.srdf, "group " + inQuotes(d.group),
              "the chain " + inQuotes(kinematics.baseFrame()) + " -> " +
                  inQuotes(kinematics.tipFrame()) + " does not move the group's variables" +
                  (extra.empty() ? "" : "; it also moves " + extra) +
                  (missing.empty() ? "" : "; it lacks " + missing),
              "plan a group whose joints are the whole chain from its base to its tip");
}

}  // namespace

MoveItSceneOptions LoadedRobot::sceneOptions(const std::string& mesh_dir) const {
  MoveItSceneOptions options;
  options.mesh_dir = mesh_dir;
  options.world_frames = {"world"};
  if (world_frame != "world") options.world_frames.push_back(world_frame);
  const std::string& root = model->worldLink();
  if (root != world_frame && root != "world") options.world_frames.push_back(root);
  for (const auto& link : fixed_links) {
    if (link.first != root) options.fixed_frames.insert(link);
  }
  options.moving_frames = moving_links;
  return options;
}

LoadedRobot loadRobot(const RobotDescription& d) {
  if (d.urdf.empty()) throw std::invalid_argument("loadRobot: RobotDescription::urdf is empty");
  LoadedRobot robot;
  UrdfChain chain;
  chain.base_link = d.base_link;
  chain.tip_link = d.tip_link;
  std::string world_frame;
  std::vector<std::string> group_variables;
  if (!d.srdf.empty()) {
    const SrdfModel srdf = loadSrdf(d.srdf);
    robot.warnings.insert(robot.warnings.end(), srdf.warnings.begin(), srdf.warnings.end());
    world_frame = srdfWorldFrame(srdf, d.urdf).frame;
    if (!d.group.empty()) {
      if (!d.base_link.empty() || !d.tip_link.empty()) {
        throw std::invalid_argument("loadRobot: give a group or a chain (base, tip), not both");
      }
      const PlanningGroup group = resolvePlanningGroup(srdf, d.urdf, d.group);
      if (group.is_chain) {
        chain.base_link = group.base_link;
        chain.tip_link = group.tip_link;
      } else {
        // Two chains (two arms): one chain from the first one's tip up to their common ancestor
        // and down to the second one's tip, which moves the same variables (each joint on the
        // way up traversed backwards: the same variable, the same motion).
        std::vector<PlanningGroup> chains;
        for (const std::string& g : group.subgroups) {
          chains.push_back(resolvePlanningGroup(srdf, d.urdf, g));
        }
        const bool two_chains = chains.size() == 2 && chains[0].is_chain && chains[1].is_chain;
        if (!two_chains) {
          std::string subgroups;
          for (const std::string& g : group.subgroups) {
            subgroups += (subgroups.empty() ? "" : ", ") + g;
          }
          throw Error(d.srdf, "group " + inQuotes(d.group),
                      "the group's " + std::to_string(group.variables.size()) +
                          " variables are neither one chain nor two",
                      subgroups.empty() ? "plan a group that is one chain"
                                        : "plan one of its subgroups (" + subgroups + ")");
        }
        chain.base_link = chains[0].tip_link;
        chain.tip_link = chains[1].tip_link;
        robot.warnings.push_back("group " + inQuotes(d.group) + " (" + chains[0].name + " and " +
                                 chains[1].name + ") is planned as one chain from " +
                                 chain.base_link + " to " + chain.tip_link +
                                 " through their common ancestor (joint goals; a Cartesian goal "
                                 "is of " + chain.tip_link + " relative to " + chain.base_link +
                                 ")");
      }
      robot.group = d.group;
      group_variables = group.variables;
    }
  } else if (!d.group.empty()) {
    throw std::invalid_argument("loadRobot: the group " + inQuotes(d.group) +
                                " needs an SRDF (RobotDescription::srdf)");
  }
  const KinematicModel kinematics = loadUrdfModel(d.urdf, chain);
  if (!robot.group.empty()) checkGroupChain(d, kinematics, group_variables);
  UrdfGeometryOptions geometry_options;
  geometry_options.package_dirs = packageDirs(d);
  geometry_options.joint_values = d.joint_values;
  geometry_options.excluded_links = d.excluded_links;
  const RobotGeometry geometry = loadUrdfGeometry(d.urdf, kinematics, geometry_options);
  const CollisionModel loaded = buildCollisionModel(kinematics, geometry);
  robot.world_frame = world_frame.empty() ? loaded.worldLink() : world_frame;
  robot.held_values = geometry.held_joints;
  for (const LinkGeometry& g : geometry.links) {
    if (standsStill(kinematics, geometry, g)) {
      robot.fixed_links[g.link] = standingPlacement(kinematics, geometry, g);
    } else {
      robot.moving_links.push_back(g.link);
    }
  }
  robot.warnings.insert(robot.warnings.end(), geometry.warnings.begin(), geometry.warnings.end());
  if (!geometry.excluded_links.empty()) {
    std::string names;
    for (const std::string& l : geometry.excluded_links) names += (names.empty() ? "" : ", ") + l;
    robot.warnings.push_back(std::to_string(geometry.excluded_links.size()) +
                             " links left out of collision checking on request: " + names);
  }
  const AllowedCollisionMatrix acm = allowedCollisions(d, loaded, robot.warnings);
  robot.model = std::make_shared<const CollisionModel>(loaded.withAllowedCollisions(acm));
  return robot;
}

std::map<std::string, double> heldValuesOf(const LoadedRobot& robot,
                                           const std::vector<std::string>& names,
                                           const std::vector<double>& positions,
                                           std::vector<std::string>* ignored) {
  if (names.size() != positions.size()) {
    throw std::invalid_argument("heldValuesOf: " + std::to_string(names.size()) + " names but " +
                                std::to_string(positions.size()) + " positions");
  }
  const KinematicModel& km = robot.model->kinematics();
  std::map<std::string, double> held;
  for (size_t i = 0; i < names.size(); ++i) {
    bool planned = false;
    for (int v = 0; v < km.nq(); ++v) planned = planned || km.variable(v).name == names[i];
    if (planned) continue;
    if (robot.held_values.count(names[i]) > 0) {
      held[names[i]] = positions[i];
    } else if (ignored != nullptr) {
      ignored->push_back(names[i]);
    }
  }
  return held;
}

}  // namespace cyclik
