#pragma once

/// The reachability-map job (`cyclik batch reach`): a voxel grid over the workspace of a URDF
/// chain, P = directions * rolls tool orientations per voxel, one IK query per pose that the
/// reach bound does not reject, collision-free when self or scene collision is on. Its output
/// is a map file (reach_map.hpp).
///
/// Chunks: rows_per_chunk x-rows of voxels (row k * ny + j: fixed j, k) per chunk, in row order:
/// a cut of the grid that depends on the spec alone. Inside a row the voxels are solved in order
/// of i, each orientation warm-started from the last solution of the same orientation in the row
/// (never across rows, hence never across chunks, and the map does not depend on the rows per
/// chunk); the IK's random restarts are seeded from the spec's seed and the pose's
/// global index, and its budget is the attempt cap alone (no clock), so a chunk's result
/// depends on the job and its index only.
///
/// Rejection before IK, exact and conservative for any serial chain of revolute and prismatic
/// joints (ReachBound): a voxel farther from the first moving joint's origin than the chain's
/// reach bound (the sum of the distances between successive joint origins, the tip offset and
/// the prismatic strokes) is out of reach for every orientation; for a pose, the tip frame is
/// rigid after the last joint, so the goal fixes that joint's origin and axis and hence the
/// circle on which the previous joint's origin must lie: if that circle is farther from the
/// first joint than the reach of the chain up to that joint, the pose is out of reach.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cyclik/batch/job.hpp"
#include "cyclik/batch/reach_map.hpp"
#include "cyclik/kinematics/kinematic_model.hpp"
#include "cyclik/urdf/urdf_loader.hpp"

namespace cyclik {
class CollisionModel;
class CollisionWorld;
}  // namespace cyclik

namespace cyclik::batch {

/// Self-collision checking of a map.
enum class ReachCollision {
  kAuto,  ///< on when the URDF has collision geometry on the chain
  kOn,
  kOff,
};

/// What a map is computed from.
struct ReachMapSpec {
  std::string urdf;  ///< the robot
  UrdfChain chain;
  std::vector<std::string> package_dirs;  ///< for package:// mesh URIs
  /// Optional JSON scene file (loadScene()): with one, solutions must be free of collisions
  /// with its obstacles.
  std::string scene;
  /// Optional allowed-collision matrix file; otherwise sampled (acm_samples from acm_seed).
  std::string acm;
  int acm_samples = 2000;
  std::uint64_t acm_seed = 1;
  ReachCollision self_collision = ReachCollision::kAuto;

  double resolution = 0.05;  ///< voxel side (m)
  /// The box of voxel centres (base frame, m); when not given, a box of the reach bound around
  /// the first moving joint, with a voxel centred on that joint.
  bool bounds_given = false;
  Vector3d lower = Vector3d::Zero();
  Vector3d upper = Vector3d::Zero();

  int directions = 32;  ///< N directions of the tool's z axis (a Fibonacci sphere)
  int rolls = 1;        ///< K turns of the tool about its z axis per direction
  double position_tolerance = 1e-4;     ///< m
  double orientation_tolerance = 1e-3;  ///< rad
  int attempts = 16;                    ///< IK attempts (starts) per pose
  std::uint64_t seed = 1;
  bool store_reached = false;  ///< keep the per-pose reached bits (/reached)
  /// x-rows of voxels per chunk: more for many ranks (fewer, bigger chunks); the map is the same.
  int rows_per_chunk = 1;

  /// Written by assemble() beside the map when not empty: writeReachSlicesPng(). Not part of
  /// the result (nor of the fingerprint).
  std::string png;
};

/// The tool orientations: `directions` tool z axes spread evenly on the sphere (a Fibonacci
/// lattice), each with `rolls` turns about it (2 pi r / rolls), direction-major. The x axis of
/// roll 0 is the world x (or y, for axes near x) made orthogonal to the direction.
/// @throws std::invalid_argument if directions or rolls < 1.
std::vector<Eigen::Quaterniond> reachOrientations(int directions, int rolls);

/// The conservative reach bound of a chain (see the file comment).
struct ReachBound {
  Vector3d centre = Vector3d::Zero();  ///< the first actuator's joint origin (base frame)
  double tip_radius = 0.0;             ///< bound on |tip - centre|
  /// The tip in the last actuator's moving frame M (X_ME^-1, the inverse of the tip offset).
  Isometry3d X_EM = Isometry3d::Identity();
  bool last_revolute = false;  ///< the last actuator turns about an axis through its origin
  Vector3d last_axis = Vector3d::UnitZ();  ///< that axis in M
  /// The previous actuator's origin in M at the last joint's zero (the circle's generator);
  /// with last_revolute.
  Vector3d previous_in_last = Vector3d::Zero();
  /// Bound on the distance from the centre to the last actuator's origin (M's origin), and to
  /// the previous actuator's.
  double last_radius = 0.0;
  double previous_radius = 0.0;
};

/// @throws cyclik::Error naming the joint for a custom joint, whose reach is not bounded here.
ReachBound computeReachBound(const KinematicModel& model);

/// False when no configuration puts the tip within `position_tolerance` (m) and
/// `orientation_tolerance` (rad) of `X_BG`, as the bound proves; true when it may.
bool poseMayBeReachable(const ReachBound& bound, const Isometry3d& X_BG,
                        double position_tolerance, double orientation_tolerance);

/// The default grid of a spec (see ReachMapSpec::lower), or the one its bounds give: on each
/// axis the voxel centres lower, lower + resolution, ... up to upper (n = floor((upper -
/// lower) / resolution + 1e-9) + 1).
ReachGrid reachGrid(const ReachMapSpec& spec, const ReachBound& bound);

/// A chunk's result, decoded.
struct ReachChunk {
  std::int64_t index = 0;
  int voxels = 0;  ///< nx
  int poses_per_voxel = 0;
  bool has_reached = false;
  std::int64_t rejected_by_voxel = 0, rejected_by_pose = 0, solves = 0, reached_poses = 0,
               ik_attempts = 0;
  std::vector<std::uint16_t> count;  ///< per voxel of the row
  std::vector<double> manipulability_mean, manipulability_max;
  std::vector<std::uint8_t> reached;  ///< ceil(P / 8) bytes per voxel, when has_reached
};

/// The chunk's bytes: little-endian, a header (magic "CKRC", version, index, sizes, counts)
/// then per voxel count (u16), manipulability mean and max (IEEE double), then the reached bits.
ChunkBytes encodeReachChunk(const ReachChunk& chunk);
/// @throws cyclik::Error naming the chunk when the bytes are not a chunk of this shape.
ReachChunk decodeReachChunk(const ChunkBytes& bytes, std::int64_t index, int voxels,
                            int poses_per_voxel);

/// A reached pose and the configuration the map found for it (ReachJob::solveChunk()).
struct ReachSolution {
  std::int64_t voxel = 0;  ///< ReachGrid::index()
  int pose = 0;            ///< index into the orientations
  VectorXd q;
  double manipulability = 0.0;
};

/// The job. Loads the robot (and its collision geometry when needed), the scene and the matrix
/// once; workers share them read-only.
class ReachJob : public Job {
 public:
  /// @throws std::invalid_argument naming the parameter for a resolution that is not positive
  /// and finite, directions or rolls < 1, attempts < 1, rows per chunk < 1, tolerances not positive, bounds with
  /// lower > upper on some axis or not finite, a grid of more than 2^31 voxels or more than
  /// 65535 orientations; cyclik::Error for input files that do not load.
  explicit ReachJob(ReachMapSpec spec);
  ~ReachJob() override;

  std::string kind() const override { return "reach"; }
  std::string fingerprint() const override { return fingerprint_; }
  std::int64_t chunkCount() const override;
  /// The IK queries of the chunk: its poses that the reach bound does not reject.
  std::int64_t chunkWork(std::int64_t index) const override;
  std::string workUnit() const override { return "solves"; }
  std::unique_ptr<ChunkWorker> makeWorker() const override;
  /// Writes the map (writeReachMap()) and, with spec().png, its picture.
  void assemble(const ChunkReader& chunks, const std::string& path) const override;

  /// The map of the chunk results (assemble() without the file).
  ReachMap assembleMap(const ChunkReader& chunks) const;

  /// Chunk `index` as a fresh worker computes it, with the solution of every reached pose (for
  /// checks; run() keeps only the summary).
  ReachChunk solveChunk(std::int64_t index, std::vector<ReachSolution>* solutions) const;

  /// The first row (k * ny + j) of chunk `index`, its rows, its voxels (rows * nx, the row's
  /// voxels in order of i, row after row).
  std::int64_t firstRow(std::int64_t index) const;
  int chunkRows(std::int64_t index) const;
  int chunkVoxels(std::int64_t index) const;

  const ReachMapSpec& spec() const { return spec_; }
  const ReachGrid& grid() const { return grid_; }
  const ReachBound& bound() const { return bound_; }
  const KinematicModel& model() const { return model_; }
  /// Null without collision checking.
  const CollisionModel* collisionModel() const { return collision_.get(); }
  const CollisionWorld& world() const { return *world_; }
  bool selfCollision() const { return self_collision_; }
  bool worldCollision() const { return !spec_.scene.empty(); }
  const std::vector<Eigen::Quaterniond>& orientations() const { return orientations_; }
  int posesPerVoxel() const { return static_cast<int>(orientations_.size()); }
  /// The goal of orientation `pose` at voxel (i, j, k).
  Isometry3d goal(std::int64_t i, std::int64_t j, std::int64_t k, int pose) const;
  /// The seed of the IK of pose `pose` of voxel `voxel` (ReachGrid::index()).
  std::uint64_t poseSeed(std::int64_t voxel, int pose) const;

 private:
  ReachMapSpec spec_;
  KinematicModel model_;
  std::shared_ptr<const CollisionModel> collision_;
  std::shared_ptr<const CollisionWorld> world_;
  bool self_collision_ = false;
  ReachBound bound_;
  ReachGrid grid_;
  std::vector<Eigen::Quaterniond> orientations_;
  std::vector<Matrix3d> rotations_;  ///< of orientations_
  std::string robot_name_, urdf_digest_, scene_digest_, fingerprint_;
};

}  // namespace cyclik::batch
