// cyclik view: writes the path viewer page (viewer/src/viewer_page.hpp), one self-contained HTML
// file that opens offline: the robot's collision (or visual) geometry moving along a path file
// written by `cyclik plan` (or standing at one configuration), the scene's obstacles, the goal
// frame, the tool's trace, play/pause and a time slider; with --reach, a reachability map's
// voxels as points coloured by the fraction of orientations reached.

#include <cstdio>
#include <string>
#include <vector>

#include "command.hpp"
#include "cyclik/batch/reach_map.hpp"
#include "cyclik/collision/collision_model.hpp"
#include "cyclik/collision/collision_world.hpp"
#include "cyclik/urdf/urdf_collision.hpp"
#include "viewer_page.hpp"

namespace cyclik::tool {

int runView(const std::vector<std::string>& args) {
  std::string urdf, scene, path_file, out = "path.html", title;
  UrdfChain chain;
  std::vector<std::string> package_dirs;
  std::vector<double> q, goal;
  bool visual = false;
  int max_frames = 400;
  std::string reach;
  double reach_min = 0.0;
  int reach_step = 1;
  ArgParser p("cyclik view",
              "Writes one self-contained HTML page (three.js inlined: it opens from the file,\n"
              "offline) showing the robot along a path written by cyclik plan (--path) or at\n"
              "one configuration (--q), the scene's obstacles, the goal frame and the tool's\n"
              "trace, with play/pause and a time slider (FILE.html?t=0.5: that moment).");
  p.positional("ROBOT.urdf", "the robot", &urdf)
      .option("--path", "FILE.csv", "path to show (cyclik plan --out)", &path_file)
      .numbers("--q", "Q1 ... Qn", "configuration to show without --path", &q)
      .option("--scene", "FILE", "obstacles (JSON scene file)", &scene)
      .numbers("--goal", "X Y Z [ROLL PITCH YAW]", "goal frame to draw (m, degrees)", &goal, {3, 6})
      .flag("--visual", "show the <visual> geometry instead of the <collision> one", &visual)
      .option("--max-frames", "N", "animation frames at most (evenly spaced states)", &max_frames)
      .option("--reach", "MAP.h5", "a reachability map (cyclik batch reach) to draw", &reach)
      .option("--reach-min", "F", "draw the voxels reaching more than this fraction", &reach_min)
      .option("--reach-step", "N", "draw every N-th voxel along each axis", &reach_step)
      .option("--title", "TEXT", "title of the page (default: the robot's name)", &title)
      .option("--out", "FILE", "the page to write", &out);
  robotOptions(p, &chain, &package_dirs);
  if (!p.parse(args)) return 0;
  if (!path_file.empty() && !q.empty()) throw p.error("give --path or --q, not both");
  if (max_frames < 2) throw p.error("--max-frames must be at least 2");
  if (reach_step < 1) throw p.error("--reach-step must be at least 1");

  const KinematicModel model = loadUrdfModel(urdf, chain);
  UrdfGeometryOptions geometry;
  geometry.package_dirs = package_dirs;
  geometry.visual = visual;
  const CollisionModel robot = loadCollisionModel(urdf, model, geometry);
  const CollisionWorld world =
      scene.empty() ? CollisionWorld() : loadScene(scene, SceneOptions{package_dirs});
  std::vector<VectorXd> path;
  if (!path_file.empty()) {
    path = viewer::loadPathCsv(path_file, model);
  } else if (!q.empty()) {
    path.push_back(configuration(p, "--q", q, model));
  } else {
    path.push_back(VectorXd::Zero(model.nq()).cwiseMax(model.lowerLimits()).cwiseMin(model.upperLimits()));
  }
  std::vector<Isometry3d> goals;
  if (!goal.empty()) goals.push_back(poseFromXyzRpy(goal));

  viewer::ViewerOptions options;
  options.title = title.empty() ? robot.robotName() : title;
  options.max_frames = max_frames;
  if (!reach.empty()) {
    const batch::ReachMap map = batch::readReachMap(reach);
    const batch::ReachGrid& g = map.grid;
    for (std::int64_t i = 0; i < g.size[0]; i += reach_step) {
      for (std::int64_t j = 0; j < g.size[1]; j += reach_step) {
        for (std::int64_t k = 0; k < g.size[2]; k += reach_step) {
          const double f = map.fraction[static_cast<size_t>(g.index(i, j, k))];
          if (!(f > reach_min)) continue;
          const auto c = batch::reachColour(f);
          options.points.positions.push_back(g.centre(i, j, k));
          options.points.colours.emplace_back(c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
        }
      }
    }
    options.points.size = 0.8 * g.resolution * reach_step;
    std::printf("reachability map %s: %zu voxels drawn\n", reach.c_str(),
                options.points.positions.size());
  }
  viewer::saveViewerPage(out, robot, world, path, goals, options);
  std::printf("viewer page of %s (%zu shapes, %d obstacles, %zu states) written to %s\n",
              robot.robotName().c_str(), robot.shapes().size(), world.size(), path.size(),
              out.c_str());
  return 0;
}

}  // namespace cyclik::tool
