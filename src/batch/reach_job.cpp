// The reachability-map job: its spec checked and its inputs loaded once, the workers that solve
// one x-row of voxels each, and the assembly of the map from the rows.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "byte_codec.hpp"
#include "cyclik/batch/reach_job.hpp"
#include "cyclik/collision/allowed_collision_matrix.hpp"
#include "cyclik/collision/collision.hpp"
#include "cyclik/collision/collision_data.hpp"
#include "cyclik/collision/collision_free_ik.hpp"
#include "cyclik/collision/collision_model.hpp"
#include "cyclik/collision/collision_world.hpp"
#include "cyclik/kinematics/error.hpp"
#include "cyclik/kinematics/format.hpp"
#include "cyclik/kinematics/ik.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/kinematics/random.hpp"
#include "cyclik/urdf/urdf_collision.hpp"

#ifndef CYCLIK_VERSION
#error "CYCLIK_VERSION (the project's version) must be defined by the build"
#endif

namespace cyclik::batch {
namespace {

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument("reach map: " + message);
}

ReachMapSpec validated(ReachMapSpec spec) {
  require(std::isfinite(spec.resolution) && spec.resolution > 0,
          "resolution = " + formatNumber(spec.resolution) + " m: it must be positive and finite");
  require(spec.directions >= 1,
          "directions = " + std::to_string(spec.directions) + ": at least 1 is needed");
  require(spec.rolls >= 1, "rolls = " + std::to_string(spec.rolls) + ": at least 1 is needed");
  require(static_cast<std::int64_t>(spec.directions) * spec.rolls <= 65535,
          "directions * rolls = " +
              std::to_string(static_cast<std::int64_t>(spec.directions) * spec.rolls) +
              ": at most 65535 orientations per voxel");
  require(spec.attempts >= 1,
          "attempts = " + std::to_string(spec.attempts) + ": at least 1 IK attempt per pose");
  require(std::isfinite(spec.position_tolerance) && spec.position_tolerance > 0,
          "position tolerance = " + formatNumber(spec.position_tolerance) +
              " m: it must be positive and finite");
  require(std::isfinite(spec.orientation_tolerance) && spec.orientation_tolerance > 0,
          "orientation tolerance = " + formatNumber(spec.orientation_tolerance) +
              " rad: it must be positive and finite");
  require(spec.rows_per_chunk >= 1,
          "rows per chunk = " + std::to_string(spec.rows_per_chunk) + ": at least 1 is needed");
  require(spec.acm_samples >= 1,
          "acm samples = " + std::to_string(spec.acm_samples) + ": at least 1 is needed");
  if (spec.bounds_given) {
    const char* axes = "xyz";
    for (int a = 0; a < 3; ++a) {
      require(std::isfinite(spec.lower[a]) && std::isfinite(spec.upper[a]),
              std::string("bounds on ") + axes[a] + " are not finite");
      require(spec.lower[a] <= spec.upper[a],
              std::string("bounds on ") + axes[a] + " are inverted: lower " +
                  formatNumber(spec.lower[a]) + " > upper " + formatNumber(spec.upper[a]));
    }
  }
  require(!spec.urdf.empty(), "no URDF file given");
  return spec;
}

const char* collisionName(ReachCollision c) {
  switch (c) {
    case ReachCollision::kOn:
      return "on";
    case ReachCollision::kOff:
      return "off";
    case ReachCollision::kAuto:
      break;
  }
  return "auto";
}

class ReachWorker final : public ChunkWorker {
 public:
  explicit ReachWorker(const ReachJob& job)
      : job_(job),
        model_(job.model()),
        kinematics_(model_),
        workspace_(model_),
        warm_(static_cast<size_t>(job.posesPerVoxel()), VectorXd::Zero(model_.nq())),
        warm_valid_(static_cast<size_t>(job.posesPerVoxel()), 0),
        q_start_(model_.nq()) {
    if (job.collisionModel() != nullptr) {
      collision_ = std::make_unique<CollisionData>(*job.collisionModel(), job.world());
    }
    options_.position_tolerance = job.spec().position_tolerance;
    options_.orientation_tolerance = job.spec().orientation_tolerance;
    options_.timeout = std::numeric_limits<double>::infinity();
    options_.max_attempts = job.spec().attempts;
    scope_.self = job.selfCollision();
    scope_.world = job.worldCollision();
  }

  ChunkBytes run(std::int64_t index) override { return encodeReachChunk(compute(index, nullptr)); }

  ReachChunk compute(std::int64_t index, std::vector<ReachSolution>* solutions) {
    const ReachGrid& grid = job_.grid();
    if (index < 0 || index >= job_.chunkCount()) {
      throw std::out_of_range("reach map: chunk " + std::to_string(index) + " of " +
                              std::to_string(job_.chunkCount()));
    }
    const int poses = job_.posesPerVoxel();
    const ReachMapSpec& spec = job_.spec();
    const ReachBound& bound = job_.bound();
    ReachChunk chunk;
    chunk.index = index;
    chunk.voxels = job_.chunkVoxels(index);
    chunk.poses_per_voxel = poses;
    chunk.has_reached = spec.store_reached;
    const auto voxels = static_cast<size_t>(chunk.voxels);
    chunk.count.assign(voxels, 0);
    chunk.manipulability_mean.assign(voxels, 0.0);
    chunk.manipulability_max.assign(voxels, 0.0);
    const int bytes_per_voxel = (poses + 7) / 8;
    if (chunk.has_reached) chunk.reached.assign(voxels * static_cast<size_t>(bytes_per_voxel), 0);
    const std::int64_t first = job_.firstRow(index);
    for (std::int64_t row = first; row < first + job_.chunkRows(index); ++row) {
      const std::int64_t j = row % grid.size[1];
      const std::int64_t k = row / grid.size[1];
      // Warm starts run along the row only: the map does not depend on the rows per chunk.
      std::fill(warm_valid_.begin(), warm_valid_.end(), 0);
      for (std::int64_t i = 0; i < grid.size[0]; ++i) {
        const auto v = static_cast<size_t>((row - first) * grid.size[0] + i);
        if ((grid.centre(i, j, k) - bound.centre).norm() >
            bound.tip_radius + spec.position_tolerance) {
          chunk.rejected_by_voxel += poses;
          continue;
        }
        const std::int64_t voxel = grid.index(i, j, k);
        double sum = 0.0, max = 0.0;
        int reached = 0;
        for (int p = 0; p < poses; ++p) {
          const Isometry3d X_BG = job_.goal(i, j, k, p);
          if (!poseMayBeReachable(bound, X_BG, spec.position_tolerance,
                                  spec.orientation_tolerance)) {
            ++chunk.rejected_by_pose;
            continue;
          }
          ++chunk.solves;
          const std::uint64_t seed = job_.poseSeed(voxel, p);
          options_.rng_seed = seed;
          const auto pi = static_cast<size_t>(p);
          if (warm_valid_[pi]) {
            q_start_ = warm_[pi];
          } else {
            Rng rng(mixSeed(seed));
            randomConfiguration(model_, rng, q_start_);
          }
          const IkTarget target = IkTarget::pose(X_BG);
          if (collision_) {
            solveCollisionFree(*job_.collisionModel(), *collision_, workspace_, target, q_start_,
                               options_, result_, scope_);
          } else {
            solveIk(model_, kinematics_, workspace_, target, q_start_, options_, result_);
          }
          chunk.ik_attempts += result_.attempts;
          if (!result_.success()) continue;
          ++reached;
          warm_[pi] = result_.q;
          warm_valid_[pi] = 1;
          const double m = manipulability();
          sum += m;
          max = std::max(max, m);
          if (solutions != nullptr) solutions->push_back({voxel, p, result_.q, m});
          if (chunk.has_reached) {
            chunk.reached[v * static_cast<size_t>(bytes_per_voxel) + pi / 8] |=
                static_cast<std::uint8_t>(1u << (p % 8));
          }
        }
        chunk.reached_poses += reached;
        chunk.count[v] = static_cast<std::uint16_t>(reached);
        chunk.manipulability_mean[v] = reached > 0 ? sum / reached : 0.0;
        chunk.manipulability_max[v] = max;
      }
    }
    return chunk;
  }

 private:
  /// Yoshikawa's measure at the solution just found: the solver left its forward kinematics
  /// in the data it solved with.
  double manipulability() {
    KinematicData& at_solution = collision_ ? collision_->kinematics() : kinematics_;
    computeTipJacobian(model_, at_solution);
    const Matrix6d JJt = at_solution.J * at_solution.J.transpose();
    return std::sqrt(std::max(0.0, JJt.determinant()));
  }

  const ReachJob& job_;
  const KinematicModel& model_;
  KinematicData kinematics_;
  IkWorkspace workspace_;
  std::unique_ptr<CollisionData> collision_;
  IkOptions options_;
  CollisionScope scope_;
  IkResult result_;
  std::vector<VectorXd> warm_;
  std::vector<char> warm_valid_;
  VectorXd q_start_;
};

}  // namespace

ReachJob::ReachJob(ReachMapSpec spec)
    : spec_(validated(std::move(spec))), model_(loadUrdfModel(spec_.urdf, spec_.chain)) {
  urdf_digest_ = fileDigest(spec_.urdf);
  std::string inputs = "urdf=" + urdf_digest_;
  world_ = std::make_shared<const CollisionWorld>();
  if (!spec_.scene.empty()) {
    SceneOptions scene_options;
    scene_options.package_dirs = spec_.package_dirs;
    world_ = std::make_shared<const CollisionWorld>(loadScene(spec_.scene, scene_options));
    scene_digest_ = fileDigest(spec_.scene);
    inputs += ";scene=" + scene_digest_;
    for (const Obstacle& o : world_->obstacles()) {
      if (o.shape.type == ShapeType::kMesh) inputs += ";scene_mesh=" + fileDigest(o.shape.mesh_path);
    }
  }
  robot_name_ = model_.name();
  if (spec_.self_collision != ReachCollision::kOff || !spec_.scene.empty()) {
    UrdfGeometryOptions geometry;
    geometry.package_dirs = spec_.package_dirs;
    const CollisionModel loaded = loadCollisionModel(spec_.urdf, model_, geometry);
    robot_name_ = loaded.robotName();
    self_collision_ = spec_.self_collision == ReachCollision::kOn ||
                      (spec_.self_collision == ReachCollision::kAuto && !loaded.shapes().empty());
    if (self_collision_ || !spec_.scene.empty()) {
      AllowedCollisionMatrix acm;
      if (!spec_.acm.empty()) {
        acm = loadAllowedCollisionMatrix(spec_.acm, loaded);
        inputs += ";acm=" + fileDigest(spec_.acm);
      } else {
        Rng rng(spec_.acm_seed);
        AcmGenerationOptions generation;
        generation.samples = spec_.acm_samples;
        acm = generateAllowedCollisionMatrix(loaded, rng, generation);
        inputs += ";acm_samples=" + std::to_string(spec_.acm_samples) +
                  ";acm_seed=" + std::to_string(spec_.acm_seed);
      }
      collision_ = std::make_shared<const CollisionModel>(loaded.withAllowedCollisions(acm));
      for (const RobotShape& s : collision_->shapes()) {
        if (s.description.type == ShapeType::kMesh) {
          inputs += ";mesh=" + fileDigest(s.description.mesh_path);
        }
      }
    }
  }
  bound_ = computeReachBound(model_);
  grid_ = reachGrid(spec_, bound_);
  orientations_ = reachOrientations(spec_.directions, spec_.rolls);
  rotations_.reserve(orientations_.size());
  for (const Eigen::Quaterniond& q : orientations_) rotations_.push_back(q.toRotationMatrix());

  const auto n = [](double x) { return formatNumber(x); };
  fingerprint_ = "reach;format=" + std::to_string(kReachMapFormatVersion) +
                 ";library=" CYCLIK_VERSION ";" + inputs + ";base=" + spec_.chain.base_link +
                 ";tip=" + spec_.chain.tip_link + ";length=" + n(spec_.chain.length) +
                 ";self=" + collisionName(spec_.self_collision) +
                 ";resolution=" + n(spec_.resolution) +
                 ";bounds=" + (spec_.bounds_given
                                   ? n(spec_.lower.x()) + "," + n(spec_.lower.y()) + "," +
                                         n(spec_.lower.z()) + "," + n(spec_.upper.x()) + "," +
                                         n(spec_.upper.y()) + "," + n(spec_.upper.z())
                                   : std::string("default")) +
                 ";directions=" + std::to_string(spec_.directions) +
                 ";rolls=" + std::to_string(spec_.rolls) +
                 ";position_tolerance=" + n(spec_.position_tolerance) +
                 ";orientation_tolerance=" + n(spec_.orientation_tolerance) +
                 ";attempts=" + std::to_string(spec_.attempts) +
                 ";seed=" + std::to_string(spec_.seed) +
                 ";reached_bits=" + (spec_.store_reached ? "1" : "0") +
                 ";rows_per_chunk=" + std::to_string(spec_.rows_per_chunk);
}

ReachJob::~ReachJob() = default;

Isometry3d ReachJob::goal(std::int64_t i, std::int64_t j, std::int64_t k, int pose) const {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = rotations_[static_cast<size_t>(pose)];
  X.translation() = grid_.centre(i, j, k);
  return X;
}

std::uint64_t ReachJob::poseSeed(std::int64_t voxel, int pose) const {
  const auto global = static_cast<std::uint64_t>(voxel) * static_cast<std::uint64_t>(posesPerVoxel()) +
                      static_cast<std::uint64_t>(pose);
  return mixSeed(spec_.seed ^ mixSeed(global));
}

std::int64_t ReachJob::chunkCount() const {
  const std::int64_t rows = grid_.size[1] * grid_.size[2];
  return (rows + spec_.rows_per_chunk - 1) / spec_.rows_per_chunk;
}

std::int64_t ReachJob::firstRow(std::int64_t index) const { return index * spec_.rows_per_chunk; }

int ReachJob::chunkRows(std::int64_t index) const {
  const std::int64_t rows = grid_.size[1] * grid_.size[2];
  return static_cast<int>(std::min<std::int64_t>(spec_.rows_per_chunk, rows - firstRow(index)));
}

int ReachJob::chunkVoxels(std::int64_t index) const {
  return chunkRows(index) * static_cast<int>(grid_.size[0]);
}

std::int64_t ReachJob::chunkWork(std::int64_t index) const {
  std::int64_t work = 0;
  const std::int64_t first = firstRow(index);
  for (std::int64_t row = first; row < first + chunkRows(index); ++row) {
  const std::int64_t j = row % grid_.size[1];
  const std::int64_t k = row / grid_.size[1];
  for (std::int64_t i = 0; i < grid_.size[0]; ++i) {
    if ((grid_.centre(i, j, k) - bound_.centre).norm() >
        bound_.tip_radius + spec_.position_tolerance) {
      continue;
    }
    for (int p = 0; p < posesPerVoxel(); ++p) {
      if (poseMayBeReachable(bound_, goal(i, j, k, p), spec_.position_tolerance,
                             spec_.orientation_tolerance)) {
        ++work;
      }
    }
  }
  }
  return work;
}

std::unique_ptr<ChunkWorker> ReachJob::makeWorker() const {
  return std::make_unique<ReachWorker>(*this);
}

ReachChunk ReachJob::solveChunk(std::int64_t index, std::vector<ReachSolution>* solutions) const {
  ReachWorker worker(*this);
  return worker.compute(index, solutions);
}

ReachMap ReachJob::assembleMap(const ChunkReader& chunks) const {
  ReachMap map;
  map.grid = grid_;
  ReachMapInfo& info = map.info;
  info.library_version = CYCLIK_VERSION;
  info.robot = robot_name_;
  info.urdf = spec_.urdf;
  info.urdf_digest = urdf_digest_;
  info.base_link = model_.baseFrame();
  info.tip_link = model_.tipFrame();
  info.scene = spec_.scene;
  info.scene_digest = scene_digest_;
  info.directions = spec_.directions;
  info.rolls = spec_.rolls;
  info.position_tolerance = spec_.position_tolerance;
  info.orientation_tolerance = spec_.orientation_tolerance;
  info.attempts = spec_.attempts;
  info.seed = spec_.seed;
  info.self_collision = self_collision_;
  info.world_collision = worldCollision();
  info.reach_centre = bound_.centre;
  info.reach_radius = bound_.tip_radius;
  map.orientations = orientations_;
  const auto voxels = static_cast<size_t>(grid_.voxelCount());
  map.count.assign(voxels, 0);
  map.fraction.assign(voxels, 0.0);
  map.manipulability_mean.assign(voxels, 0.0);
  map.manipulability_max.assign(voxels, 0.0);
  const int poses = posesPerVoxel();
  const auto bytes_per_voxel = static_cast<size_t>(map.reachedBytesPerVoxel());
  if (spec_.store_reached) map.reached.assign(voxels * bytes_per_voxel, 0);
  const auto nx = static_cast<int>(grid_.size[0]);
  for (std::int64_t c = 0; c < chunkCount(); ++c) {
    const ReachChunk chunk = decodeReachChunk(chunks(c), c, chunkVoxels(c), poses);
    if (chunk.has_reached != spec_.store_reached) {
      throw Error("", "reach chunk " + std::to_string(c),
                  "the chunk result has the reached bits " +
                      std::string(chunk.has_reached ? "though the job keeps none"
                                                    : "missing"));
    }
    for (int s_int = 0; s_int < chunk.voxels; ++s_int) {
      const std::int64_t row = firstRow(c) + s_int / nx;
      const auto v = static_cast<size_t>(grid_.index(s_int % nx, row % grid_.size[1],
                                                     row / grid_.size[1]));
      const auto s = static_cast<size_t>(s_int);
      map.count[v] = chunk.count[s];
      map.fraction[v] = static_cast<double>(chunk.count[s]) / poses;
      map.manipulability_mean[v] = chunk.manipulability_mean[s];
      map.manipulability_max[v] = chunk.manipulability_max[s];
      if (spec_.store_reached) {
        std::copy_n(chunk.reached.begin() + static_cast<std::ptrdiff_t>(s * bytes_per_voxel),
                    bytes_per_voxel,
                    map.reached.begin() + static_cast<std::ptrdiff_t>(v * bytes_per_voxel));
      }
    }
    info.rejected_by_voxel += chunk.rejected_by_voxel;
    info.rejected_by_pose += chunk.rejected_by_pose;
    info.solves += chunk.solves;
    info.reached_poses += chunk.reached_poses;
    info.ik_attempts += chunk.ik_attempts;
  }
  info.poses = grid_.voxelCount() * poses;
  return map;
}

void ReachJob::assemble(const ChunkReader& chunks, const std::string& path) const {
  const ReachMap map = assembleMap(chunks);
  writeReachMap(map, path);
  if (!spec_.png.empty()) writeReachSlicesPng(map, spec_.png);
}

}  // namespace cyclik::batch
