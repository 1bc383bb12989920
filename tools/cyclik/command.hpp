#pragma once

/// What the `cyclik` tool's subcommands share: the signature of a subcommand (one file each,
/// listed in the table of main.cpp) and the reading of poses and configurations from numbers.

#include <cstdint>
#include <string>
#include <vector>

#include "args.hpp"
#include "cyclik/collision/collision_world.hpp"
#include "cyclik/collision/robot_loader.hpp"
#include "cyclik/kinematics/kinematic_model.hpp"
#include "cyclik/urdf/urdf_loader.hpp"

namespace cyclik::tool {

/// A subcommand runs on its arguments (those after its name) and returns the exit status: 0 when
/// it did what was asked, 1 when that failed (no IK solution, no path, a file that does not
/// load: the library's error is printed). @throws UsageError for a mistake on the command line
/// (the tool prints it with the usage and exits with 2).
using CommandFunction = int (*)(const std::vector<std::string>& args);

struct Command {
  const char* name;
  const char* summary;  ///< one line of `cyclik --help`
  CommandFunction run;
};

/// Declares --base and --tip (the chain of the URDF) and, unless `package_dirs` is null,
/// --package-dir.
void robotOptions(ArgParser& parser, UrdfChain* chain, std::vector<std::string>* package_dirs);

/// What the commands that check collisions take of a robot beside its URDF.
struct RobotArguments {
  std::string urdf;
  std::string srdf, group;
  UrdfChain chain;
  std::vector<std::string> package_dirs, hold, exclude;
  bool strict_srdf = false;
};

/// Declares --srdf, --group, --hold JOINT=VALUE, --exclude-link, --strict-srdf and
/// robotOptions().
void wholeRobotOptions(ArgParser& parser, RobotArguments* robot);

/// The robot of the arguments (loadRobot()), the matrix from `acm_file` or sampled with
/// `samples` configurations from `seed` when there is no SRDF. Prints what it loaded: the
/// group or chain, the world frame, the held joints at their values, the links, the warnings.
/// @throws UsageError (of `parser`) for a --hold that is not JOINT=VALUE, --group without
/// --srdf, or --group with --base or --tip.
LoadedRobot loadRobotOf(const ArgParser& parser, const RobotArguments& robot,
                        const std::string& acm_file, int samples, std::uint64_t seed);

/// The obstacles of `path`: a MoveIt PlanningScene (.yaml, .yml) in the robot's frames, or a
/// JSON scene file (mesh URIs relative to it or in `package_dirs`).
CollisionWorld loadWorldOf(const std::string& path, const LoadedRobot& robot,
                           const std::vector<std::string>& package_dirs,
                           const std::string& mesh_dir);

/// The pose of X Y Z [ROLL PITCH YAW] (m, degrees; URDF convention R = Rz(yaw) Ry(pitch)
/// Rx(roll)); from 3 numbers, the identity rotation.
Isometry3d poseFromXyzRpy(const std::vector<double>& xyz_rpy_degrees);

/// The configuration of `values`, which option `name` gave. @throws UsageError (of `parser`)
/// unless there is one value per variable of `model`.
VectorXd configuration(const ArgParser& parser, const std::string& name,
                       const std::vector<double>& values, const KinematicModel& model);

}  // namespace cyclik::tool
