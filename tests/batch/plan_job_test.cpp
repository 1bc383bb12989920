// The plan job on three MotionBenchMaker table_pick problems (1 s limit, both goal kinds, FCL):
// the CSV's rows, every solved path re-read from its file and checked independently, the
// assembly byte for byte, a chunk from a fresh worker against the same chunk after another, and
// corrupt chunk results refused.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cyclik/batch/plan_batch.hpp"
#include "collision/reference_check.hpp"
#include "cyclik/collision/moveit_scene.hpp"
#include "cyclik/collision/robot_loader.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/planners/motion_plan_request.hpp"
#include "cyclik/planners/path_check.hpp"
#include "cyclik/planners/planning_setup.hpp"
#include "plan_test_support.hpp"
#include "support/error_of.hpp"
#include "support/mbm_problems.hpp"
#include "support/scratch_dir.hpp"
#include "viewer_page.hpp"

namespace cyclik {
namespace {

const std::string kMbmDir = CYCLIK_MBM_DIR;
constexpr int kProblems = 3;

const std::vector<std::string> kColumns = {
    "problem",     "id",          "group",          "pipeline",  "goal",
    "status",      "solved",      "valid",          "reproducible", "planning_time",
    "simplification_time",        "path_length",    "path_states", "states_checked",
    "seed",        "path_file",   "note"};

batch::PlanRobot panda() {
  batch::PlanRobot robot;
  robot.urdf = kMbmDir + "/panda.urdf";
  robot.srdf = kMbmDir + "/panda.srdf";
  robot.chain.base_link = "panda_link0";
  robot.chain.tip_link = "panda_hand";
  return robot;
}

/// The problems unpacked, the job and its chunks computed once for the suite.
class PlanJobMbm : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    files_ = new test::MbmProblems(kMbmDir);
    folder_ = std::filesystem::path(files_->request("table_pick", 1)).parent_path().string();
    batch::PlanJobOptions options;
    options.time_limit = 1.0;
    options.simplify_time = 0.0;  // the budgets end the simplification: reproducible when solved
    options.problems_per_chunk = 2;
    job_ = batch::makePlanJob(batch::loadMbmProblems({folder_}, panda(), kProblems), options)
               .release();
    chunks_ = new std::vector<batch::ChunkBytes>(test::runChunks(*job_));
  }
  static void TearDownTestSuite() {
    delete chunks_;
    delete job_;
    delete files_;
  }

  static test::MbmProblems* files_;
  static std::string folder_;
  static batch::Job* job_;
  static std::vector<batch::ChunkBytes>* chunks_;
};
test::MbmProblems* PlanJobMbm::files_ = nullptr;
std::string PlanJobMbm::folder_;
batch::Job* PlanJobMbm::job_ = nullptr;
std::vector<batch::ChunkBytes>* PlanJobMbm::chunks_ = nullptr;

TEST_F(PlanJobMbm, ChunksHoldAFixedNumberOfProblems) {
  EXPECT_EQ(job_->kind(), "plan");
  EXPECT_EQ(job_->workUnit(), "problems");
  ASSERT_EQ(job_->chunkCount(), 2);
  EXPECT_EQ(job_->chunkWork(0), 2);
  EXPECT_EQ(job_->chunkWork(1), 1);
}

TEST_F(PlanJobMbm, RowsParseAndEverySolvedPathPassesTheIndependentCheck) {
  const test::ScratchDir out("plan_job");
  const std::string csv = out.file("runs.csv");
  test::assembleFrom(*job_, *chunks_, csv);
  const auto rows = test::readCsv(csv);
  ASSERT_EQ(rows.size(), 1u + 2 * kProblems);  // the header, then cartesian and joint per problem
  EXPECT_EQ(rows[0], kColumns);
  EXPECT_TRUE(std::filesystem::exists(csv + ".summary.md"));

  const batch::PlanRobot robot = panda();
  const KinematicModel kinematics = loadUrdfModel(robot.urdf, robot.chain);
  const CollisionModel loaded = loadCollisionModel(robot.urdf, kinematics);
  const CollisionModel model =
      loaded.withAllowedCollisions(loadSrdfAllowedCollisions(loaded, robot.srdf));
  int solved = 0;
  for (size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string>& row = rows[i];
    ASSERT_EQ(row.size(), kColumns.size()) << "row " << i;
    const int problem = std::stoi(row[0]);
    EXPECT_EQ(problem, static_cast<int>((i - 1) / 2));
    char number[16];
    std::snprintf(number, sizeof number, "%04d", problem + 1);
    EXPECT_EQ(row[1], "table_pick_panda/" + std::string(number));
    EXPECT_EQ(row[2], "table_pick_panda");
    EXPECT_EQ(row[3], "meshes");
    EXPECT_EQ(row[4], i % 2 == 1 ? "cartesian" : "joint");
    EXPECT_EQ(std::stoul(row[14]), batch::planProblemSeed(1, problem));
    if (row[6] != "1") {
      EXPECT_TRUE(row[15].empty());
      continue;
    }
    ++solved;
    EXPECT_EQ(row[5], "exact_solution");
    EXPECT_EQ(row[7], "1") << row[16];
    EXPECT_EQ(row[8], "1");  // reproducible: solved, the simplification without a time limit
    EXPECT_GT(std::stod(row[11]), 0.0);
    // The path as `cyclik view --path` reads it, checked against the problem's own files.
    ASSERT_FALSE(row[15].empty());
    const std::vector<VectorXd> path =
        viewer::loadPathCsv(out.file(row[15]), kinematics);
    EXPECT_EQ(static_cast<int>(path.size()), std::stoi(row[12]));
    const MoveItScene scene = loadMoveItScene(files_->scene("table_pick", problem + 1));
    const planners::MotionPlanRequest request =
        planners::loadMotionPlanRequest(files_->request("table_pick", problem + 1), kinematics);
    // The space the checker needs for the motion resolution: a setup of the same problem.
    planners::PlanningSetup setup(std::make_shared<const CollisionModel>(model), scene.world,
                                  planners::JointGoal{request.goal, 1e-6}, request.start);
    planners::PathChecker checker(model, scene.world);
    KinematicData data(kinematics);
    forwardKinematics(kinematics, data, request.goal);
    const std::string why =
        row[4] == "joint" ? checker.checkToJoints(path, request.start, request.goal, setup.space())
                          : checker.checkToPose(path, request.start, data.X_BE, setup.space());
    EXPECT_EQ(why, "") << row[1] << " " << row[4];
  }
  EXPECT_GE(solved, 4);  // table_pick is solved nearly always within 1 s
}

TEST_F(PlanJobMbm, TheOutputIsByteIdenticalForTheSameChunkResults) {
  const test::ScratchDir a("plan_job_a"), b("plan_job_b");
  test::assembleFrom(*job_, *chunks_, a.file("runs.csv"));
  test::assembleFrom(*job_, *chunks_, b.file("runs.csv"));
  EXPECT_EQ(readTextFile(a.file("runs.csv")), readTextFile(b.file("runs.csv")));
  EXPECT_EQ(readTextFile(a.file("runs.csv.summary.md")), readTextFile(b.file("runs.csv.summary.md")));
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(a.file("runs.csv.paths"))) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(readTextFile(e.path().string()), readTextFile(b.file("runs.csv.paths/" + name)));
    ++files;
  }
  EXPECT_GT(files, 0);
}

TEST_F(PlanJobMbm, AChunkFromAFreshWorkerEqualsTheSameChunkAfterAnother) {
  // chunks_[1] was computed after chunk 0 on the same worker; here by a new one.
  std::vector<batch::ChunkBytes> fresh = *chunks_;
  fresh[1] = job_->makeWorker()->run(1);
  const test::ScratchDir a("plan_job_a"), b("plan_job_b");
  test::assembleFrom(*job_, *chunks_, a.file("runs.csv"));
  test::assembleFrom(*job_, fresh, b.file("runs.csv"));
  const auto before = test::readCsv(a.file("runs.csv"));
  const auto after = test::readCsv(b.file("runs.csv"));
  ASSERT_EQ(before.size(), after.size());
  int compared = 0;
  for (size_t i = 1; i < before.size(); ++i) {
    if (before[i][0] != "2") continue;  // the problem of chunk 1
    // Deterministic when reproducible: every column but the two times.
    if (before[i][8] != "1" || after[i][8] != "1") continue;
    for (size_t c = 0; c < kColumns.size(); ++c) {
      if (kColumns[c] == "planning_time" || kColumns[c] == "simplification_time") continue;
      EXPECT_EQ(before[i][c], after[i][c]) << kColumns[c] << " of row " << i;
    }
    EXPECT_EQ(readTextFile(a.file(before[i][15])), readTextFile(b.file(after[i][15])));
    ++compared;
  }
  EXPECT_GE(compared, 1);
}

TEST_F(PlanJobMbm, CorruptChunkResultsAreRefusedNamingTheChunk) {
  const test::ScratchDir out("plan_job");
  std::vector<batch::ChunkBytes> chunks = *chunks_;
  chunks[1].resize(chunks[1].size() - 3);
  auto e = test::errorOf([&] { test::assembleFrom(*job_, chunks, out.file("runs.csv")); });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->element(), "chunk 1");
  chunks = *chunks_;
  std::swap(chunks[0], chunks[1]);  // results of the other chunk
  e = test::errorOf([&] { test::assembleFrom(*job_, chunks, out.file("runs.csv")); });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->element(), "chunk 0");
  chunks = *chunks_;
  chunks[0][0] = 'X';  // not a plan job's
  e = test::errorOf([&] { test::assembleFrom(*job_, chunks, out.file("runs.csv")); });
  ASSERT_TRUE(e.has_value());
  EXPECT_NE(e->message().find("not a result of a plan job"), std::string::npos) << e->message();
}

TEST_F(PlanJobMbm, TheFingerprintFollowsTheInputsAndOptions) {
  batch::PlanJobOptions options;
  options.time_limit = 1.0;
  options.simplify_time = 0.0;
  options.problems_per_chunk = 2;
  const auto same = batch::makePlanJob(batch::loadMbmProblems({folder_}, panda(), kProblems), options);
  EXPECT_EQ(same->fingerprint(), job_->fingerprint());
  options.seed = 2;
  const auto other_seed =
      batch::makePlanJob(batch::loadMbmProblems({folder_}, panda(), kProblems), options);
  EXPECT_NE(other_seed->fingerprint(), job_->fingerprint());
  options.seed = 1;
  const auto more = batch::makePlanJob(batch::loadMbmProblems({folder_}, panda(), 4), options);
  EXPECT_NE(more->fingerprint(), job_->fingerprint());
}

// The stock MBM Fetch files, unchanged (no chain, no package directory): each request's group
// (arm_with_torso), the scene in base_link, the SRDF's pairs of links the URDF lacks skipped and
// said. Every solved path is re-checked independently with the whole robot (the mobile base and
// the fixed torso included) in the scene's frame: its states, and its motions at 10x finer steps.
TEST(PlanJobStockFetch, PlansTheRequestsGroupWithTheWholeRobot) {
  const std::string dir = std::string(CYCLIK_ROBOTS_DIR) + "/mbm_fetch";
  const test::MbmProblems files(dir, "fetch");
  const std::string folder =
      std::filesystem::path(files.request("table_pick", 1)).parent_path().string();
  batch::PlanRobot robot;
  robot.urdf = dir + "/fetch.urdf";
  robot.srdf = dir + "/fetch.srdf";
  batch::PlanJobOptions options;
  options.time_limit = 5.0;
  options.simplify_time = 0.0;
  options.goals = {batch::PlanGoalKind::kJoint};
  const std::unique_ptr<batch::Job> job =
      batch::makePlanJob(batch::loadMbmProblems({folder}, robot, 2), options);
  const std::vector<std::string> notes = job->notes();
  ASSERT_FALSE(notes.empty());
  EXPECT_NE(notes[0].find("87 of 162"), std::string::npos) << notes[0];
  const test::ScratchDir out("plan_fetch");
  const std::string csv = out.file("runs.csv");
  test::assembleFrom(*job, test::runChunks(*job), csv);
  const auto rows = test::readCsv(csv);
  ASSERT_EQ(rows.size(), 3u);

  RobotDescription description;
  description.urdf = robot.urdf;
  description.srdf = robot.srdf;
  description.group = "arm_with_torso";
  const LoadedRobot loaded = loadRobot(description);
  const CollisionModel& model = *loaded.model;
  const KinematicModel& kinematics = model.kinematics();
  ASSERT_EQ(kinematics.nq(), 8);
  UrdfGeometryOptions geometry_options;
  geometry_options.package_dirs = {dir};
  const RobotGeometry geometry = loadUrdfGeometry(robot.urdf, kinematics, geometry_options);
  ASSERT_GE(model.findLink("base_link"), 0);
  int solved = 0;
  for (size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string>& row = rows[i];
    if (row[6] != "1") continue;
    ++solved;
    EXPECT_EQ(row[7], "1") << row[16];
    const std::vector<VectorXd> path = viewer::loadPathCsv(out.file(row[15]), kinematics);
    const int problem = std::stoi(row[0]);
    const MoveItScene scene =
        loadMoveItScene(files.scene("table_pick", problem + 1), loaded.sceneOptions());
    ASSERT_GT(scene.world.size(), 0);
    test::ReferenceCheck reference(model, geometry, scene.world, [&](int a, int b) {
      return model.allowedCollisions().allowed(a, b);
    });
    for (size_t k = 0; k < path.size(); ++k) {
      ASSERT_TRUE(withinLimits(kinematics, path[k])) << row[1] << " state " << k;
      ASSERT_FALSE(reference.inCollision(model, path[k])) << row[1] << " state " << k;
      if (k == 0) continue;
      // 10x finer than the motion checks' resolution (0.01 m of robot motion per step).
      const double step = (path[k] - path[k - 1]).norm();
      const int n = std::max(1, static_cast<int>(std::ceil(step / 0.002)));
      for (int j = 1; j < n; ++j) {
        const VectorXd q = path[k - 1] + (path[k] - path[k - 1]) * (double(j) / n);
        ASSERT_FALSE(reference.inCollision(model, q)) << row[1] << " motion " << k << " step " << j;
      }
    }
  }
  EXPECT_GE(solved, 1);
}

TEST(PlanJobMbmFolders, BadFoldersAreNamed) {
  const test::ScratchDir scratch("plan_mbm");
  std::filesystem::create_directories(scratch.file("set/problems"));
  const std::string dir = scratch.file("set/problems");
  auto e = test::errorOf([&] { batch::loadMbmProblems({scratch.file("missing")}, panda()); });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file(), scratch.file("missing"));
  e = test::errorOf([&] { batch::loadMbmProblems({dir}, panda()); });
  ASSERT_TRUE(e.has_value());
  EXPECT_NE(e->message().find("no requestNNNN.yaml"), std::string::npos) << e->what();
  scratch.write("set/problems/request0001.yaml", "start_state: {}\n");
  e = test::errorOf([&] { batch::loadMbmProblems({dir}, panda()); });
  ASSERT_TRUE(e.has_value());
  EXPECT_NE(e->message().find("scene0001.yaml"), std::string::npos) << e->what();
  scratch.write("set/problems/scene0001.yaml", "world: {}\n");
  // No robot given and none in the folder or its parent.
  e = test::errorOf([&] { batch::loadMbmProblems({dir}, batch::PlanRobot{}); });
  ASSERT_TRUE(e.has_value());
  EXPECT_NE(e->message().find("no .urdf file"), std::string::npos) << e->what();
  // Found in the parent: the problems load (the request is read when planned).
  std::filesystem::copy_file(kMbmDir + "/panda.urdf", scratch.file("set/panda.urdf"));
  const batch::PlanProblemSet set = batch::loadMbmProblems({dir}, batch::PlanRobot{});
  ASSERT_EQ(set.robots.size(), 1u);
  EXPECT_EQ(set.robots[0].urdf, scratch.file("set/panda.urdf"));
  ASSERT_EQ(set.problems.size(), 1u);
  EXPECT_EQ(set.problems[0].id, "problems/0001");
}

}  // namespace
}  // namespace cyclik
