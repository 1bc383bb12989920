// The plan job's JSON problem list: a list with a MoveIt request, inline joint values (array and
// object) and a pose goal planned through the workers and assemble; bad lists refused with an
// error that names the list file, the problem and what is wrong.

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "cyclik/batch/plan_batch.hpp"
#include "cyclik/kinematics/format.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/planners/motion_plan_request.hpp"
#include "plan_test_support.hpp"
#include "support/error_of.hpp"
#include "support/mbm_problems.hpp"
#include "support/scratch_dir.hpp"

namespace cyclik {
namespace {

const std::string kMbmDir = CYCLIK_MBM_DIR;

std::string array(const VectorXd& q) {
  std::string text = "[";
  for (Eigen::Index i = 0; i < q.size(); ++i) text += (i ? ", " : "") + formatNumber(q[i]);
  return text + "]";
}

/// The robot object of the lists: the MBM Panda.
std::string robotJson() {
  return R"({"urdf": ")" + kMbmDir + R"(/panda.urdf", "srdf": ")" + kMbmDir +
         R"(/panda.srdf", "base": "panda_link0", "tip": "panda_hand"})";
}

/// A list of `problems` (the JSON text of each) with the Panda as the shared robot.
std::string list(const std::vector<std::string>& problems) {
  std::string text = R"({"robot": )" + robotJson() + R"(, "group": "set", "problems": [)";
  for (size_t i = 0; i < problems.size(); ++i) text += (i ? ", " : "") + problems[i];
  return text + "]}";
}

const char* const kStart7 = "[0, -0.785, 0, -2.356, 0, 1.571, 0.785]";

TEST(PlanList, RequestsJointValuesAndPosesArePlanned) {
  const test::MbmProblems files(kMbmDir);
  const test::ScratchDir dir("plan_list");
  UrdfChain chain;
  chain.base_link = "panda_link0";
  chain.tip_link = "panda_hand";
  const KinematicModel model = loadUrdfModel(kMbmDir + "/panda.urdf", chain);
  const planners::MotionPlanRequest request =
      planners::loadMotionPlanRequest(files.request("table_pick", 1), model);
  KinematicData data(model);
  forwardKinematics(model, data, request.goal);
  const Eigen::Quaterniond quat(data.X_BE.linear());
  const Vector3d& p = data.X_BE.translation();
  std::string goal_object = "{";
  for (int i = 0; i < model.nq(); ++i) {
    goal_object += (i ? ", \"" : "\"") + model.variables()[static_cast<size_t>(i)].name +
                   "\": " + formatNumber(request.goal[i]);
  }
  goal_object += "}";
  const std::string scene = files.scene("table_pick", 1);
  const std::string path = dir.write(
      "list.json",
      list({R"({"id": "from_request", "scene": ")" + scene + R"(", "request": ")" +
                files.request("table_pick", 1) + R"("})",
            R"({"id": "inline", "scene": ")" + scene + R"(", "start": )" + array(request.start) +
                R"(, "goal": {"q": )" + goal_object + "}}",
            R"({"id": "pose", "group": "poses", "scene": ")" + scene + R"(", "start": )" +
                array(request.start) + R"(, "goal": {"xyz": [)" + formatNumber(p.x()) + ", " +
                formatNumber(p.y()) + ", " + formatNumber(p.z()) + R"(], "quaternion": [)" +
                formatNumber(quat.w()) + ", " + formatNumber(quat.x()) + ", " +
                formatNumber(quat.y()) + ", " + formatNumber(quat.z()) + "]}}"}));
  const batch::PlanProblemSet set = batch::loadPlanProblemList(path);
  ASSERT_EQ(set.robots.size(), 1u);
  ASSERT_EQ(set.problems.size(), 3u);
  EXPECT_TRUE(set.problems[1].goal_q.has_value());
  EXPECT_FALSE(set.problems[2].goal_q.has_value());
  EXPECT_EQ(set.problems[2].group, "poses");

  batch::PlanJobOptions options;
  options.problems_per_chunk = 1;
  const auto job = batch::makePlanJob(set, options);
  ASSERT_EQ(job->chunkCount(), 3);
  test::assembleFrom(*job, test::runChunks(*job), dir.file("runs.csv"));
  const auto rows = test::readCsv(dir.file("runs.csv"));
  // Cartesian and joint for the first two, the pose goal alone for the third.
  ASSERT_EQ(rows.size(), 1u + 2 + 2 + 1);
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"from_request", "cartesian"}, {"from_request", "joint"}, {"inline", "cartesian"},
      {"inline", "joint"},           {"pose", "cartesian"}};
  for (size_t i = 0; i < expected.size(); ++i) {
    const auto& row = rows[i + 1];
    EXPECT_EQ(row[1], expected[i].first);
    EXPECT_EQ(row[4], expected[i].second);
    EXPECT_EQ(row[6], "1") << row[1] << " " << row[4] << ": " << row[16];  // table_pick 1: easy
    EXPECT_EQ(row[7], "1") << row[16];
  }
  // The request and the same values inline are the same problem, planned with the seeds of
  // their own indices: both end at the goal.
  const std::string summary = readTextFile(dir.file("runs.csv.summary.md"));
  EXPECT_NE(summary.find("| set | meshes | joint | 2 | 100.0 % |"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| poses | meshes | cartesian | 1 | 100.0 % |"), std::string::npos);
  EXPECT_NE(summary.find("| all | meshes | cartesian | 3 |"), std::string::npos);
}

TEST(PlanList, MoveItScenesWithInlineMeshesArePlannedIn) {
  const test::ScratchDir dir("plan_list");
  // A tetrahedron out of the arm's reach, as MoveIt writes meshes: inline in the YAML.
  dir.write("scene.yaml", R"(world:
  collision_objects:
    - id: tetra
      header: {frame_id: world}
      meshes:
        - vertices: [[2, 2, 0], [2.1, 2, 0], [2, 2.1, 0], [2, 2, 0.1]]
          triangles: [{vertex_indices: [0, 1, 2]}, {vertex_indices: [0, 1, 3]},
                      {vertex_indices: [0, 2, 3]}, {vertex_indices: [1, 2, 3]}]
      mesh_poses: [{position: [0, 0, 0], orientation: [0, 0, 0, 1]}]
)");
  const std::string path = dir.write(
      "list.json", list({R"({"id": "mesh", "scene": "scene.yaml", "start": )" +
                         std::string(kStart7) +
                         R"(, "goal": {"q": [0.3, -0.5, 0, -2.0, 0, 1.6, 0.8]}})"}));
  batch::PlanJobOptions options;
  options.goals = {batch::PlanGoalKind::kJoint};
  const auto job = batch::makePlanJob(batch::loadPlanProblemList(path), options);
  test::assembleFrom(*job, test::runChunks(*job), dir.file("runs.csv"));
  const auto rows = test::readCsv(dir.file("runs.csv"));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1][6], "1") << rows[1][16];
  EXPECT_EQ(rows[1][7], "1") << rows[1][16];
}

/// The error of loading a list of `problems`.
std::optional<Error> listError(const test::ScratchDir& dir, const std::vector<std::string>& problems) {
  const std::string path = dir.write("bad.json", list(problems));
  return test::errorOf([&] { batch::loadPlanProblemList(path); });
}

TEST(PlanList, BadListsNameTheFileTheProblemAndTheFault) {
  const test::ScratchDir dir("plan_list");
  const std::string good_goal = std::string(R"("goal": {"q": )") + kStart7 + "}";
  struct Case {
    std::vector<std::string> problems;
    std::string element, message;
  };
  const std::vector<Case> cases = {
      {{R"({"id": "a", "scene": "missing.json", "start": )" + std::string(kStart7) + ", " +
        good_goal + "}"},
       "problems[0] 'a'.scene", "no file '" + dir.file("missing.json") + "'"},
      {{R"({"id": "a", "start": )" + std::string(kStart7) + ", " + good_goal + "}",
        R"({"id": "b", "start": [0, 0, 0], )" + good_goal + "}"},
       "problems[1] 'b'.start", "3 joint values, the chain has 7 variables"},
      {{R"({"id": "c", "start": {"panda_joint1": 0, "panda_finger_joint9": 0}, )" + good_goal +
        "}"},
       "problems[0] 'c'.start", "unknown joint 'panda_finger_joint9'"},
      {{R"({"id": "d", "start": {"panda_joint1": 0}, )" + good_goal + "}"},
       "problems[0] 'd'.start", "no value for joint 'panda_joint2'"},
      {{R"({"id": "e", "start": )" + std::string(kStart7) + R"(, "goal": {"xyz": [0.5, 0, 0.5]}})"},
       "problems[0] 'e'.goal", "a pose goal needs its orientation"},
      {{R"({"id": "f", "start": )" + std::string(kStart7) + "}"}, "problems[0] 'f'", "no \"goal\""},
      {{R"({"id": "g", "start": )" + std::string(kStart7) + ", " + good_goal + "}",
        R"({"id": "g", "start": )" + std::string(kStart7) + ", " + good_goal + "}"},
       "problems[1] 'g'", "the id is given twice"},
      {{R"({"id": "h", "start": )" + std::string(kStart7) + ", " + good_goal + R"(, "speed": 1})"},
       "problems[0].speed", "unknown key"},
  };
  for (const Case& c : cases) {
    const auto e = listError(dir, c.problems);
    ASSERT_TRUE(e.has_value()) << c.element;
    EXPECT_EQ(e->file(), dir.file("bad.json"));
    EXPECT_EQ(e->element(), c.element) << e->what();
    EXPECT_NE(e->message().find(c.message), std::string::npos) << e->what();
  }
  // Not JSON; no robot anywhere; a missing list file.
  const std::string broken = dir.write("broken.json", "{\"problems\": [");
  auto e = test::errorOf([&] { batch::loadPlanProblemList(broken); });
  ASSERT_TRUE(e.has_value());
  EXPECT_NE(e->message().find("not valid JSON"), std::string::npos) << e->what();
  const std::string no_robot = dir.write(
      "no_robot.json", R"({"problems": [{"id": "x", "start": [0], "goal": {"q": [0]}}]})");
  e = test::errorOf([&] { batch::loadPlanProblemList(no_robot); });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->element(), "problems[0] 'x'");
  e = test::errorOf([&] { batch::loadPlanProblemList(dir.file("nothing.json")); });
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file(), dir.file("nothing.json"));
}

}  // namespace
}  // namespace cyclik
