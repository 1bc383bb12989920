// cyclik batch reach: the reachability map job (cyclik/batch/reach_job.hpp) from the command
// line, run by the batch runner (batch.cpp) on threads or MPI ranks; the map as HDF5 at --out
// and, with --png, its picture.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "batch.hpp"
#include "command.hpp"
#include "cyclik/batch/reach_job.hpp"

namespace cyclik::tool {

std::unique_ptr<batch::Job> reachJobFromArgs(const std::vector<std::string>& args,
                                             BatchRunOptions* options) {
  batch::ReachMapSpec spec;
  std::string self_collision = "auto";
  std::vector<double> bounds;
  ArgParser p("cyclik batch reach",
              "A reachability map of a URDF chain: a voxel grid over its workspace, per voxel the\n"
              "fraction of the tool orientations (directions of the tool's z axis times rolls\n"
              "about it) the tip reaches with a collision-free IK solution, and a manipulability\n"
              "summary, written as HDF5 (docs/reach.md). Poses the reach bound proves out of reach\n"
              "are rejected before IK.");
  p.positional("ROBOT.urdf", "the robot", &spec.urdf);
  robotOptions(p, &spec.chain, &spec.package_dirs);
  p.option("--resolution", "M", "voxel side (m)", &spec.resolution);
  p.numbers("--bounds", "X0 Y0 Z0 X1 Y1 Z1",
            "box of voxel centres in the base frame (m); default: the reach bound around the "
            "first joint",
            &bounds, {6});
  p.option("--directions", "N", "directions of the tool's z axis per voxel (Fibonacci sphere)",
           &spec.directions);
  p.option("--rolls", "K", "turns of the tool about its z axis per direction", &spec.rolls);
  p.option("--position-tolerance", "M", "IK position tolerance (m)", &spec.position_tolerance);
  p.option("--orientation-tolerance", "RAD", "IK orientation tolerance (rad)",
           &spec.orientation_tolerance);
  p.option("--attempts", "N", "IK attempts (starts) per pose: the whole budget, no clock",
           &spec.attempts);
  p.option("--seed", "N", "seed of the IK restarts", &spec.seed);
  p.option("--scene", "FILE", "JSON scene: solutions free of its obstacles", &spec.scene);
  p.option("--acm", "FILE", "allowed-collision matrix (default: sampled)", &spec.acm);
  p.option("--acm-samples", "N", "configurations the matrix is sampled from", &spec.acm_samples);
  p.choice("--self-collision", {"auto", "on", "off"},
           "self-collision checking (auto: on when the URDF has collision geometry)",
           &self_collision);
  p.flag("--reached-bits", "keep which orientations each voxel reaches (/reached)",
         &spec.store_reached);
  p.option("--rows-per-chunk", "N",
           "x-rows of voxels per chunk (more for many ranks; the map is the same)",
           &spec.rows_per_chunk);
  p.option("--png", "FILE", "also write a picture of the map (mid-planes, PNG)", &spec.png);
  batchRunOptions(p, options);
  if (!p.parse(args)) return nullptr;
  if (!bounds.empty()) {
    spec.bounds_given = true;
    spec.lower = Vector3d(bounds[0], bounds[1], bounds[2]);
    spec.upper = Vector3d(bounds[3], bounds[4], bounds[5]);
  }
  spec.self_collision = self_collision == "on"    ? batch::ReachCollision::kOn
                        : self_collision == "off" ? batch::ReachCollision::kOff
                                                  : batch::ReachCollision::kAuto;
  try {
    return std::make_unique<batch::ReachJob>(spec);
  } catch (const std::invalid_argument& e) {
    throw p.error(e.what());
  }
}

}  // namespace cyclik::tool
