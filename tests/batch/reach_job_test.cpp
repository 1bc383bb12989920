// The reachability map job: its reach bound is conservative, its orientations evenly spread,
// every pose it calls reached is reached (within tolerance, in the limits, collision-free), the
// manipulability is the Jacobian's, a chunk's result does not depend on what the worker did
// before, and bad arguments are named.

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cyclik/batch/reach_job.hpp"
#include "cyclik/collision/collision.hpp"
#include "cyclik/collision/collision_data.hpp"
#include "cyclik/collision/collision_world.hpp"
#include "cyclik/kinematics/error.hpp"
#include "cyclik/kinematics/ik_target.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/kinematics/random.hpp"
#include "cyclik/urdf/urdf_loader.hpp"
#include "reach_support.hpp"

namespace cyclik::batch {
namespace {

using test::kRobotsDir;
using test::ur5Spec;

struct Chain {
  std::string robot, base, tip;
};

// The reach bound over 10^5 random configurations of each robot: the tip never beyond it, and
// the per-pose rejection never rejects a pose the chain reaches. Fanuc's J2/J3 coupling (a
// mimic joint) and the Panda's offset tool frame are among them.
TEST(ReachBound, NoRandomConfigurationIsBeyondIt) {
  const std::vector<Chain> chains = {{"ur5", "", "tool0"},
                                     {"franka_panda", "panda_link0", "panda_hand_tcp"},
                                     {"kuka_lbr_iiwa_14_r820", "base_link", "tool0"},
                                     {"fanuc_lrmate200i", "base_link", "tool0"}};
  for (const Chain& c : chains) {
    SCOPED_TRACE(c.robot);
    UrdfChain chain;
    chain.base_link = c.base;
    chain.tip_link = c.tip;
    const KinematicModel model =
        loadUrdfModel(kRobotsDir + "/" + c.robot + "/" + c.robot + ".urdf", chain);
    const ReachBound bound = computeReachBound(model);
    KinematicData data(model);
    Rng rng(7);
    VectorXd q(model.nq());
    double farthest = 0.0;
    int rejected = 0;
    for (int n = 0; n < 100000; ++n) {
      randomConfiguration(model, rng, q);
      forwardKinematics(model, data, q);
      const double d = (data.X_BE.translation() - bound.centre).norm();
      farthest = std::max(farthest, d);
      ASSERT_LE(d, bound.tip_radius + 1e-12);
      if (!poseMayBeReachable(bound, data.X_BE, 1e-12, 1e-12)) ++rejected;
    }
    EXPECT_EQ(rejected, 0);
    // Not vacuous: random configurations come near the bound.
    EXPECT_GT(farthest, 0.7 * bound.tip_radius);
  }
}

TEST(ReachBound, RejectsAToolPointingBackAtTheEdge) {
  const KinematicModel model = loadUrdfModel(ur5Spec(0.1, 1).urdf, ur5Spec(0.1, 1).chain);
  const ReachBound bound = computeReachBound(model);
  EXPECT_NEAR(bound.centre.z(), 0.089159, 1e-9);
  EXPECT_NEAR(bound.tip_radius, 1.0, 0.05);
  Isometry3d X = Isometry3d::Identity();
  X.translation() = bound.centre + Vector3d(0.97 * bound.tip_radius, 0, 0);
  // Tool z towards the base: the wrist is then farther out than the tip.
  X.linear() = Eigen::AngleAxisd(-M_PI / 2, Vector3d::UnitY()).toRotationMatrix();
  EXPECT_FALSE(poseMayBeReachable(bound, X, 1e-4, 1e-3));
  // Pointing outwards, the wrist is inside.
  X.linear() = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY()).toRotationMatrix();
  EXPECT_TRUE(poseMayBeReachable(bound, X, 1e-4, 1e-3));
}

TEST(ReachOrientations, DirectionsAreEvenlySpread) {
  for (int n : {8, 32, 200}) {
    SCOPED_TRACE(n);
    const std::vector<Eigen::Quaterniond> q = reachOrientations(n, 1);
    ASSERT_EQ(q.size(), static_cast<size_t>(n));
    const double spacing = std::sqrt(4 * M_PI / n);  // the side of a patch of the sphere
    double closest = M_PI, widest_gap = 0.0;
    for (int a = 0; a < n; ++a) {
      EXPECT_NEAR(q[a].norm(), 1.0, 1e-12);
      const Vector3d za = q[a].toRotationMatrix().col(2);
      double nearest = M_PI;
      for (int b = 0; b < n; ++b) {
        if (a == b) continue;
        const Vector3d zb = q[b].toRotationMatrix().col(2);
        nearest = std::min(nearest, std::acos(std::clamp(za.dot(zb), -1.0, 1.0)));
      }
      closest = std::min(closest, nearest);
      widest_gap = std::max(widest_gap, nearest);
    }
    EXPECT_GT(closest, 0.6 * spacing);
    EXPECT_LT(widest_gap, 1.5 * spacing);
  }
}

TEST(ReachOrientations, RollsTurnAboutTheDirection) {
  const std::vector<Eigen::Quaterniond> q = reachOrientations(5, 4);
  ASSERT_EQ(q.size(), 20u);
  for (int d = 0; d < 5; ++d) {
    const Matrix3d R0 = q[static_cast<size_t>(4 * d)].toRotationMatrix();
    for (int r = 1; r < 4; ++r) {
      const Matrix3d R = q[static_cast<size_t>(4 * d + r)].toRotationMatrix();
      EXPECT_NEAR((R.col(2) - R0.col(2)).norm(), 0.0, 1e-12);
      EXPECT_NEAR(std::acos(std::clamp(R.col(0).dot(R0.col(0)), -1.0, 1.0)), M_PI / 2 * r > M_PI
                      ? 2 * M_PI - M_PI / 2 * r
                      : M_PI / 2 * r,
                  1e-9);
    }
  }
  EXPECT_THROW(reachOrientations(0, 1), std::invalid_argument);
  EXPECT_THROW(reachOrientations(3, 0), std::invalid_argument);
}

std::string writeScene(const std::string& name) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << R"({"cyclik_scene": 1, "obstacles": [
    {"name": "block", "box": {"size": [0.3, 0.6, 0.3]}, "xyz": [0.45, 0.0, 0.2]}]})";
  return path;
}

/// Every reached pose of the chunks: its solution puts the tip on the goal within the
/// tolerances, inside the limits, free of collisions (a fresh CollisionData's query), with the
/// manipulability of its Jacobian; the chunk's counts and summaries are those of the solutions.
void checkClosure(const ReachJob& job, const std::vector<std::int64_t>& chunks, int* checked) {
  const KinematicModel& model = job.model();
  ASSERT_NE(job.collisionModel(), nullptr);
  CollisionData collision(*job.collisionModel(), job.world());
  CollisionScope scope;
  scope.self = job.selfCollision();
  scope.world = job.worldCollision();
  KinematicData data(model);
  const ReachGrid& g = job.grid();
  for (std::int64_t c : chunks) {
    std::vector<ReachSolution> solutions;
    const ReachChunk chunk = job.solveChunk(c, &solutions);
    std::map<std::int64_t, std::vector<const ReachSolution*>> by_voxel;
    for (const ReachSolution& s : solutions) by_voxel[s.voxel].push_back(&s);
    ASSERT_EQ(chunk.voxels, job.chunkRows(c) * g.size[0]);
    for (int n = 0; n < chunk.voxels; ++n) {
      const std::int64_t row = job.firstRow(c) + n / g.size[0];
      const std::int64_t i = n % g.size[0], j = row % g.size[1], k = row / g.size[1];
      const std::int64_t voxel = g.index(i, j, k);
      const auto& found = by_voxel[voxel];
      ASSERT_EQ(chunk.count[static_cast<size_t>(n)], found.size());
      double sum = 0, max = 0;
      for (const ReachSolution* s : found) {
        const Isometry3d X_BG = job.goal(i, j, k, s->pose);
        forwardKinematics(model, data, s->q);
        ASSERT_TRUE(withinTolerance(data.X_BE, IkTarget::pose(X_BG),
                                    job.spec().position_tolerance,
                                    job.spec().orientation_tolerance));
        ASSERT_TRUE(withinLimits(model, s->q, 1e-12));
        ASSERT_FALSE(isInCollision(*job.collisionModel(), collision, data, scope));
        computeTipJacobian(model, data);
        const Eigen::JacobiSVD<Matrix6Xd> svd(data.J);
        double product = 1;
        for (int m = 0; m < svd.singularValues().size(); ++m) product *= svd.singularValues()[m];
        EXPECT_NEAR(s->manipulability, product, 1e-9 * (1 + product));
        sum += s->manipulability;
        max = std::max(max, s->manipulability);
        ++*checked;
      }
      if (!found.empty()) {
        EXPECT_NEAR(chunk.manipulability_mean[static_cast<size_t>(n)], sum / found.size(), 1e-12);
        EXPECT_EQ(chunk.manipulability_max[static_cast<size_t>(n)], max);
      }
    }
  }
}

TEST(ReachJob, EveryReachedPoseIsReachedCollisionFree) {
  const ReachJob job(ur5Spec(0.12, 8));
  EXPECT_TRUE(job.selfCollision());
  EXPECT_FALSE(job.worldCollision());
  std::vector<std::int64_t> chunks;
  for (std::int64_t c = 0; c < job.chunkCount(); c += 7) chunks.push_back(c);
  int checked = 0;
  checkClosure(job, chunks, &checked);
  EXPECT_GT(checked, 500);
}

TEST(ReachJob, InASceneSolutionsAreFreeOfTheObstacles) {
  ReachMapSpec spec = ur5Spec(0.1, 8);
  spec.rows_per_chunk = 3;  // chunks of several rows, the last one shorter
  spec.scene = writeScene("reach_scene.json");
  spec.bounds_given = true;
  spec.lower = Vector3d(0.2, -0.4, 0.0);
  spec.upper = Vector3d(0.8, 0.4, 0.6);
  const ReachJob with_scene(spec);
  EXPECT_TRUE(with_scene.worldCollision());
  std::vector<std::int64_t> chunks;
  for (std::int64_t c = 0; c < with_scene.chunkCount(); ++c) chunks.push_back(c);
  int checked = 0;
  checkClosure(with_scene, chunks, &checked);
  EXPECT_GT(checked, 100);
  // The block takes poses away: voxels inside it reach nothing.
  spec.scene.clear();
  const ReachMap free_map = test::computeMap(ReachJob(spec));
  const ReachMap scene_map = test::computeMap(with_scene);
  EXPECT_LT(scene_map.info.reached_poses, free_map.info.reached_poses);
  const ReachGrid& g = scene_map.grid;
  for (std::int64_t i = 0; i < g.size[0]; ++i) {
    for (std::int64_t j = 0; j < g.size[1]; ++j) {
      for (std::int64_t k = 0; k < g.size[2]; ++k) {
        const Vector3d p = g.centre(i, j, k) - Vector3d(0.45, 0.0, 0.2);
        if (std::abs(p.x()) < 0.15 && std::abs(p.y()) < 0.3 && std::abs(p.z()) < 0.15) {
          EXPECT_EQ(scene_map.count[static_cast<size_t>(g.index(i, j, k))], 0);
        }
      }
    }
  }
}

TEST(ReachJob, AChunkDoesNotDependOnWhatTheWorkerDidBefore) {
  const ReachJob job(ur5Spec(0.1, 6));
  const std::int64_t ny = job.grid().size[1], nz = job.grid().size[2];
  const std::int64_t middle = (nz / 2) * ny + ny / 2;
  const std::int64_t other = (nz / 2 + 2) * ny + ny / 2 - 3;
  const auto fresh = job.makeWorker();
  const ChunkBytes alone = fresh->run(middle);
  const auto busy = job.makeWorker();
  busy->run(other);
  busy->run(middle + 1);
  EXPECT_EQ(busy->run(middle), alone);
  EXPECT_EQ(busy->run(middle), alone);
  const ReachChunk decoded = decodeReachChunk(alone, middle, static_cast<int>(job.grid().size[0]),
                                              job.posesPerVoxel());
  EXPECT_GT(decoded.reached_poses, 0);
  EXPECT_GT(decoded.rejected_by_voxel, 0);
  EXPECT_EQ(decoded.solves, job.chunkWork(middle));
  // The same job built again: the same bytes.
  EXPECT_EQ(ReachJob(ur5Spec(0.1, 6)).makeWorker()->run(middle), alone);
}

TEST(ReachJob, RowsPerChunkDoNotChangeTheMap) {
  ReachMapSpec spec = ur5Spec(0.15, 5);
  spec.store_reached = true;
  const ReachJob rows(spec);
  spec.rows_per_chunk = 4;
  const ReachJob blocks(spec);
  EXPECT_EQ(blocks.chunkCount(), (rows.chunkCount() + 3) / 4);
  EXPECT_EQ(blocks.chunkRows(blocks.chunkCount() - 1), rows.chunkCount() % 4 == 0 ? 4 : rows.chunkCount() % 4);
  EXPECT_NE(blocks.fingerprint(), rows.fingerprint());
  std::int64_t work = 0;
  for (std::int64_t c = 0; c < blocks.chunkCount(); ++c) work += blocks.chunkWork(c);
  const ReachMap a = test::computeMap(rows), b = test::computeMap(blocks);
  EXPECT_EQ(work, a.info.solves);
  EXPECT_EQ(a.count, b.count);
  EXPECT_EQ(a.manipulability_mean, b.manipulability_mean);
  EXPECT_EQ(a.manipulability_max, b.manipulability_max);
  EXPECT_EQ(a.reached, b.reached);
  EXPECT_EQ(a.info.solves, b.info.solves);
  EXPECT_EQ(a.info.ik_attempts, b.info.ik_attempts);
}

TEST(ReachJob, TheFingerprintNamesEveryParameter) {
  const ReachJob a(ur5Spec(0.2, 4));
  EXPECT_EQ(a.fingerprint(), ReachJob(ur5Spec(0.2, 4)).fingerprint());
  EXPECT_NE(a.fingerprint().find("crc32:"), std::string::npos);
  EXPECT_NE(a.fingerprint().find("library="), std::string::npos);
  ReachMapSpec spec = ur5Spec(0.2, 4);
  spec.seed = 2;
  EXPECT_NE(ReachJob(spec).fingerprint(), a.fingerprint());
  spec = ur5Spec(0.2, 4);
  spec.attempts = 5;
  EXPECT_NE(ReachJob(spec).fingerprint(), a.fingerprint());
  spec = ur5Spec(0.2, 4);
  spec.png = "picture.png";  // not a result
  EXPECT_EQ(ReachJob(spec).fingerprint(), a.fingerprint());
}

void expectInvalid(const ReachMapSpec& spec, const std::string& what) {
  try {
    ReachJob job(spec);
    ADD_FAILURE() << "no error for " << what;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(ReachJob, BadArgumentsAreNamed) {
  ReachMapSpec spec = ur5Spec(0.0, 4);
  expectInvalid(spec, "resolution = 0 m");
  spec.resolution = -0.1;
  expectInvalid(spec, "resolution = -0.1 m");
  spec.resolution = std::nan("");
  expectInvalid(spec, "resolution");
  spec = ur5Spec(0.1, 0);
  expectInvalid(spec, "directions = 0");
  spec = ur5Spec(0.1, 4);
  spec.rolls = 0;
  expectInvalid(spec, "rolls = 0");
  spec = ur5Spec(0.1, 4);
  spec.attempts = 0;
  expectInvalid(spec, "attempts = 0");
  spec = ur5Spec(0.1, 4);
  spec.rows_per_chunk = 0;
  expectInvalid(spec, "rows per chunk = 0");
  spec = ur5Spec(0.1, 4);
  spec.position_tolerance = 0;
  expectInvalid(spec, "position tolerance");
  spec = ur5Spec(0.1, 4);
  spec.bounds_given = true;
  spec.lower = Vector3d(0, 0.5, 0);
  spec.upper = Vector3d(1, 0.2, 1);
  expectInvalid(spec, "bounds on y are inverted");
  spec = ur5Spec(1e-5, 4);
  expectInvalid(spec, "beyond 2^31");
  spec = ur5Spec(1e-12, 4);
  expectInvalid(spec, "more than 2^31 voxels");
  spec = ur5Spec(0.1, 4);
  spec.urdf = kRobotsDir + "/no_such_robot.urdf";
  EXPECT_THROW(ReachJob{spec}, Error);
}

TEST(ReachChunk, BadBytesAreRefusedNamingTheChunk) {
  const ReachJob job(ur5Spec(0.25, 3));
  const int nx = static_cast<int>(job.grid().size[0]);
  const ChunkBytes good = job.makeWorker()->run(4);
  EXPECT_NO_THROW(decodeReachChunk(good, 4, nx, 3));
  const auto refused = [&](const ChunkBytes& bytes, std::int64_t index, const std::string& what) {
    try {
      decodeReachChunk(bytes, index, nx, 3);
      ADD_FAILURE() << "no error for " << what;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("reach chunk " + std::to_string(index)),
                std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused(ChunkBytes(good.begin(), good.begin() + 30), 4, "truncated");
  refused(good, 5, "is the result of chunk 4");
  ChunkBytes longer = good;
  longer.push_back(0);
  refused(longer, 4, "too many");
  ChunkBytes foreign = good;
  foreign[0] = 'X';
  refused(foreign, 4, "no magic");
  try {
    decodeReachChunk(good, 4, nx + 1, 3);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("voxels"), std::string::npos);
  }
}

}  // namespace
}  // namespace cyclik::batch
