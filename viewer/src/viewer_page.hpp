#pragma once

/// The path viewer: one self-contained HTML page (three.js inlined, no network) showing the
/// robot with its collision geometry (meshes converted from the FCL models cyclik loaded with
/// assimp), the world's obstacles, the goal frames, and a path as an animation with play/pause,
/// a time slider and the tool's trace. `cyclik view` and cyclik.view() in Python write it.
/// Not an installed library: a user of cyclik::collision, never used by it.

#include <string>
#include <vector>

#include "cyclik/collision/collision_model.hpp"
#include "cyclik/collision/collision_world.hpp"
#include "cyclik/kinematics/types.hpp"

namespace cyclik::viewer {

/// Coloured points drawn as squares of `size` (m) in the base frame: a reachability map's
/// voxels (`cyclik view --reach`).
struct ViewerPoints {
  std::vector<Vector3d> positions;
  std::vector<Vector3d> colours;  ///< RGB in [0, 1], one per position
  double size = 0.01;
};

struct ViewerOptions {
  std::string title = "cyclik";
  /// At most this many animation frames: a longer path is shown at evenly spaced states (the
  /// first and last always); the trace keeps every state.
  int max_frames = 400;
  /// Seconds the animation of the whole path takes.
  double duration = 6.0;
  /// Points to draw (none by default).
  ViewerPoints points;
};

/// True if the build had three.js (viewer/node_modules, `npm ci --prefix viewer`).
bool viewerAvailable();

/// The page of `robot` moving along `path` (one state or more, each of robot.kinematics().nq()
/// values) among `world`, with the goal frames `goals` (poses in the base frame).
/// @throws std::invalid_argument for an empty path or states of the wrong size or not finite.
/// @throws std::runtime_error if the build had no three.js (viewerAvailable()).
std::string formatViewerPage(const CollisionModel& robot, const CollisionWorld& world,
                             const std::vector<VectorXd>& path,
                             const std::vector<Isometry3d>& goals,
                             const ViewerOptions& options = {});

/// Writes formatViewerPage() to `file`. @throws cyclik::Error(file, ...) if it cannot be written.
void saveViewerPage(const std::string& file, const CollisionModel& robot,
                    const CollisionWorld& world, const std::vector<VectorXd>& path,
                    const std::vector<Isometry3d>& goals, const ViewerOptions& options = {});

/// The joint values of a path file cyclik plan writes (planners::savePath(), CSV: a header
/// naming the columns, q_<variable> for each variable of `model`).
/// @throws cyclik::Error(file, "line N", ...) for a missing file, a header without the model's
/// variables, or a row with a missing or non-numeric value.
std::vector<VectorXd> loadPathCsv(const std::string& file, const KinematicModel& model);

}  // namespace cyclik::viewer
