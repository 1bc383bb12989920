#pragma once

/// A reachability map: a voxel grid over a robot's workspace and, per voxel, how many of a fixed
/// set of tool orientations the chain's tip reaches there, with a manipulability summary of the
/// solutions. Computed by ReachJob (reach_job.hpp) as a batch Job; kept in an HDF5 file
/// (writeReachMap() / readReachMap(), format below) and drawn as PNG (writeReachSlicesPng()).
///
/// File format "cyclik-reach-map", version 1 (HDF5; no time stamps, so the same map gives the
/// same bytes). Every 3-D dataset has the grid's shape [nx][ny][nz] in C order: element
/// [i][j][k] is the voxel whose centre is grid.origin + resolution * (i, j, k) in the chain's
/// base frame (x slowest, z fastest; NumPy's map.fraction[i, j, k]).
///   /count                uint16  [nx][ny][nz]  orientations reached
///   /fraction             float64 [nx][ny][nz]  count / orientations
///   /manipulability_mean  float64 [nx][ny][nz]  Yoshikawa's sqrt(det(J J^T)) of the 6 x n
///                                               geometric Jacobian (rows [omega; v]) at the
///                                               solutions, mean over the reached ones (0: none)
///   /manipulability_max   float64 [nx][ny][nz]  its maximum (0: none)
///   /orientations         float64 [P][4]        the tool orientations, quaternions [w x y z]
///                                               (P = directions * rolls; pose p = direction
///                                               p / rolls, roll p % rolls)
///   /reached (optional)   uint8   [nx][ny][nz][ceil(P / 8)]  bit p % 8 of byte p / 8 set when
///                                               orientation p is reached
/// Attributes of the root group: `format` ("cyclik-reach-map"), `format_version` (1),
/// `library_version`, `robot`, `urdf`, `urdf_digest`, `base_link`, `tip_link`, `scene`,
/// `scene_digest`, `grid_origin` [3], `resolution`, `size` [3], `directions`, `rolls`,
/// `position_tolerance`, `orientation_tolerance`, `attempts`, `seed`, `self_collision`,
/// `world_collision`, `reach_centre` [3], `reach_radius`, and the statistics `poses`,
/// `rejected_by_voxel`, `rejected_by_pose`, `solves`, `reached_poses`, `ik_attempts`.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cyclik/kinematics/types.hpp"

namespace cyclik::batch {

/// The format name and version a map file records (attributes `format`, `format_version`).
inline constexpr const char* kReachMapFormat = "cyclik-reach-map";
inline constexpr int kReachMapFormatVersion = 1;

/// A regular grid of voxel centres.
struct ReachGrid {
  Vector3d origin = Vector3d::Zero();  ///< centre of voxel (0, 0, 0) in the base frame (m)
  double resolution = 0.0;             ///< voxel side (m)
  std::array<std::int64_t, 3> size{{0, 0, 0}};  ///< nx, ny, nz

  std::int64_t voxelCount() const { return size[0] * size[1] * size[2]; }
  /// Index of voxel (i, j, k) in the arrays: (i * ny + j) * nz + k.
  std::int64_t index(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return (i * size[1] + j) * size[2] + k;
  }
  Vector3d centre(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return origin + resolution * Vector3d(static_cast<double>(i), static_cast<double>(j),
                                          static_cast<double>(k));
  }
};

/// What a map records beside its arrays (the file's attributes).
struct ReachMapInfo {
  std::string library_version;
  std::string robot, urdf, urdf_digest, base_link, tip_link;
  std::string scene, scene_digest;  ///< empty without a scene
  int directions = 0;
  int rolls = 0;
  double position_tolerance = 0.0;
  double orientation_tolerance = 0.0;
  int attempts = 0;
  std::uint64_t seed = 0;
  bool self_collision = false;
  bool world_collision = false;
  /// The reach bound: no pose farther than reach_radius from reach_centre (the first moving
  /// joint's origin) is reachable.
  Vector3d reach_centre = Vector3d::Zero();
  double reach_radius = 0.0;
  // What the computation did (over all chunks).
  std::int64_t poses = 0;              ///< voxels * orientations
  std::int64_t rejected_by_voxel = 0;  ///< poses of voxels beyond the reach bound
  std::int64_t rejected_by_pose = 0;   ///< poses whose wrist point is out of reach
  std::int64_t solves = 0;             ///< IK queries made (the rest)
  std::int64_t reached_poses = 0;
  std::int64_t ik_attempts = 0;
};

/// A reachability map in memory: the grid, one value per voxel in each array (index
/// ReachGrid::index()), the orientations.
struct ReachMap {
  ReachGrid grid;
  ReachMapInfo info;
  std::vector<std::uint16_t> count;
  std::vector<double> fraction;
  std::vector<double> manipulability_mean;
  std::vector<double> manipulability_max;
  std::vector<Eigen::Quaterniond> orientations;  ///< P = directions * rolls
  /// Empty, or ceil(P / 8) bytes per voxel: bit p % 8 of byte p / 8 set when orientation p is
  /// reached.
  std::vector<std::uint8_t> reached;

  int posesPerVoxel() const { return static_cast<int>(orientations.size()); }
  int reachedBytesPerVoxel() const { return (posesPerVoxel() + 7) / 8; }
  bool hasReachedBits() const { return !reached.empty(); }
  bool reachedBit(std::int64_t voxel, int pose) const {
    return (reached[static_cast<size_t>(voxel * reachedBytesPerVoxel() + pose / 8)] >>
            (pose % 8)) & 1;
  }
};

/// Writes the map in the format above, replacing `path`. The bytes depend on the map alone.
/// @throws cyclik::Error naming the file when it cannot be written, or when the arrays do not
/// have the grid's size.
void writeReachMap(const ReachMap& map, const std::string& path);

/// Reads a map file.
/// @throws cyclik::Error naming the file and what is wrong: not an HDF5 file (or truncated), no
/// `format` attribute or another format (a foreign HDF5 file), a version this library does not
/// read, a missing attribute or dataset, a dataset of the wrong type or shape.
ReachMap readReachMap(const std::string& path);

/// The colour of a fraction reached in the pictures: viridis (dark blue few, green half,
/// yellow all), RGB 0 .. 255; f is clamped to [0, 1].
std::array<std::uint8_t, 3> reachColour(double f);

/// What writeReachSlicesPng() draws.
struct ReachPictureOptions {
  /// Pixels per voxel side.
  int scale = 4;
  /// false: the three mid-planes through the reach centre (the first joint), side by side
  /// (XY at its height, XZ, YZ); true: a montage of every `z_step`-th z-slice, bottom to top,
  /// row by row.
  bool z_montage = false;
  int z_step = 5;
};

/// A PNG picture of the map: voxels coloured by the fraction of orientations reached (a
/// colour scale from dark blue, few, through green to yellow, all), voxels reaching none light
/// grey, the reach centre marked by a red cross, panels separated by white.
/// @throws cyclik::Error naming the file when it cannot be written; std::invalid_argument for a
/// scale or step below 1.
void writeReachSlicesPng(const ReachMap& map, const std::string& path,
                         const ReachPictureOptions& options = {});

}  // namespace cyclik::batch
