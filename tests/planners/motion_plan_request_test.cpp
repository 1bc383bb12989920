// MoveIt's MotionPlanRequest YAML into start and goal configurations, and the vendored
// MotionBenchMaker problems (models/third_party/mbm_panda): every scene and request of the five
// scenarios loads, and every start and goal is within the limits and free by the exact mesh
// check with the SRDF's allowed-collision matrix.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "cyclik/collision/collision.hpp"
#include "cyclik/collision/collision_data.hpp"
#include "cyclik/collision/collision_model.hpp"
#include "cyclik/collision/moveit_scene.hpp"
#include "cyclik/planners/motion_plan_request.hpp"
#include "cyclik/urdf/urdf_loader.hpp"
#include "support/error_of.hpp"
#include "support/mbm_problems.hpp"

namespace cyclik::planners {
namespace {

using test::errorOf;
using ::testing::HasSubstr;

const std::string kMbmDir = std::string(CYCLIK_ROBOTS_DIR) + "/mbm_panda";

KinematicModel mbmArm() {
  UrdfChain chain;
  chain.base_link = "panda_link0";
  chain.tip_link = "panda_hand";
  return loadUrdfModel(kMbmDir + "/panda.urdf", chain);
}

const std::string kRequest = R"(group_name: panda_arm
allowed_planning_time: 60
goal_constraints:
  - joint_constraints:
      - {joint_name: panda_joint7, position: 0.7}
      - {position: 0.1, joint_name: panda_joint1}
      - {joint_name: panda_joint2, position: 0.2}
      - {joint_name: panda_joint3, position: 0.3}
      - {joint_name: panda_joint4, position: -0.4}
      - {joint_name: panda_joint5, position: 0.5}
      - {joint_name: panda_joint6, position: 0.6}
start_state:
  joint_state:
    position: [0.065, 1, 2, 3, -4, 5, 6, 7, 0.065]
    name: [panda_finger_joint1, panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7, panda_finger_joint2]
)";

TEST(MotionPlanRequest, MapsStartAndGoalToTheModelsVariableOrder) {
  const KinematicModel model = mbmArm();
  ASSERT_EQ(model.nq(), 7);
  const MotionPlanRequest request = parseMotionPlanRequest(kRequest, model, "r.yaml");
  EXPECT_EQ(request.group_name, "panda_arm");
  EXPECT_EQ(request.allowed_planning_time, 60);
  VectorXd start(7), goal(7);
  start << 1, 2, 3, -4, 5, 6, 7;  // the fingers are not variables of the arm: ignored
  goal << 0.1, 0.2, 0.3, -0.4, 0.5, 0.6, 0.7;
  EXPECT_EQ(request.start, start);
  EXPECT_EQ(request.goal, goal);
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

/// A request that must be refused: part of the error's element and of its message.
struct BadRequest {
  std::string text;
  const char* element;
  const char* message;
};

void expectRefused(const KinematicModel& model, const std::vector<BadRequest>& cases) {
  for (const BadRequest& c : cases) {
    const auto error = errorOf([&] { parseMotionPlanRequest(c.text, model, "r.yaml"); });
    ASSERT_TRUE(error) << c.message;
    EXPECT_EQ(error->file(), "r.yaml");
    EXPECT_THAT(error->element(), HasSubstr(c.element)) << c.message;
    EXPECT_THAT(error->message(), HasSubstr(c.message));
  }
}

TEST(MotionPlanRequest, BadInputIsRefusedNamingFileEntryAndLine) {
  const KinematicModel model = mbmArm();
  const std::vector<BadRequest> cases = {
      {replaced(kRequest, "      - {joint_name: panda_joint2, position: 0.2}\n", ""),
       "goal_constraints[0].joint_constraints (line 5", "'panda_joint2' of the model"},
      {replaced(kRequest, "panda_joint5, panda_joint6", "panda_joint6, panda_joint6"),
       "start_state.joint_state (line 14", "'panda_joint6' is given twice"},
      {replaced(kRequest, "position: 0.5}", "position: half}"),
       "goal_constraints[0].joint_constraints[5] (line 10", "is not a number: 'half'"},
      {replaced(kRequest, "{joint_name: panda_joint3, position: 0.3}", "{position: 0.3}"),
       "goal_constraints[0].joint_constraints[3] (line 8", "'joint_name' is missing"},
      {replaced(kRequest, "0.065, 1, 2", "1, 2"), "start_state.joint_state (line 14",
       "8 positions"},
      {replaced(kRequest, "start_state:", "start:"), "line 1", "'start_state' is missing"},
      {"goal_constraints: []\nstart_state: {joint_state: {name: [], position: []}}\n", "line ",
       "'panda_joint1' of the model"},
  };
  expectRefused(model, cases);
  const auto missing = errorOf([&] { loadMotionPlanRequest("/nonexistent/r.yaml", model); });
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->file(), "/nonexistent/r.yaml");
}

// What yaml-cpp's tree hides (a second key, a second document, aliases, deep nesting) and
// values that were taken without a word.
TEST(MotionPlanRequest, HalfReadOrSilentlyTakenInputIsRefused) {
  const KinematicModel model = mbmArm();
  const std::vector<BadRequest> cases = {
      {kRequest + "group_name: other\n", "the top level (line 16",
       "the key 'group_name' is given twice (first at line 1)"},
      {replaced(kRequest, "{joint_name: panda_joint2, position: 0.2}",
                "{joint_name: panda_joint2, position: 0.2, position: 2}"),
       "goal_constraints[0].joint_constraints[2] (line 7", "the key 'position' is given twice"},
      {kRequest + "---\n" + kRequest, "line 16", "the file holds a second YAML document"},
      {replaced(kRequest, "joint_constraints:\n", "joint_constraints: &goal\n") +
           "path_constraints: {joint_constraints: *goal}\n",
       "path_constraints.joint_constraints (line 16", "the alias '*goal' is not read"},
      {"group_name: " + std::string(80, '[') + std::string(80, ']') + "\n", "(line 1",
       "the YAML nests deeper than 64 lists and maps"},
      {replaced(kRequest, "allowed_planning_time: 60", "allowed_planning_time: -5"),
       "line 2", "allowed_planning_time is negative (-5 s)"},
      {replaced(kRequest, "group_name: panda_arm", "group_name: panda\xff_arm"), "line 1",
       "group_name \"panda<FF>_arm\" is not valid UTF-8"},
      {replaced(kRequest, "group_name: panda_arm", "group_name: !!binary cGFuZGFfYXJt"), "line 1",
       "group_name is a !!binary scalar, not text"},
  };
  expectRefused(model, cases);
  // A budget of 0 (MoveIt's default: the planner's own) is read.
  EXPECT_EQ(parseMotionPlanRequest(replaced(kRequest, "allowed_planning_time: 60",
                                            "allowed_planning_time: 0"),
                                   model, "r.yaml")
                .allowed_planning_time,
            0.0);
}

/// The arm's collision model with the SRDF's allowed-collision matrix.
CollisionModel mbmRobot(const KinematicModel& model) {
  const CollisionModel loaded = loadCollisionModel(kMbmDir + "/panda.urdf", model);
  return loaded.withAllowedCollisions(loadSrdfAllowedCollisions(loaded, kMbmDir + "/panda.srdf"));
}

bool withinLimits(const KinematicModel& model, const VectorXd& q) {
  return (q.array() >= model.lowerLimits().array()).all() &&
         (q.array() <= model.upperLimits().array()).all();
}

TEST(MbmProblems, EveryStartAndGoalIsWithinLimitsAndFree) {
  const KinematicModel model = mbmArm();
  const CollisionModel robot = mbmRobot(model);
  const test::MbmProblems problems(kMbmDir);
  int checked = 0;
  for (const char* scenario : test::kMbmScenarios) {
    for (int i = 1; i <= test::kMbmProblemsPerScenario; ++i) {
      const MoveItScene scene = loadMoveItScene(problems.scene(scenario, i));
      const MotionPlanRequest request = loadMotionPlanRequest(problems.request(scenario, i), model);
      EXPECT_EQ(request.group_name, "panda_arm");
      EXPECT_GE(scene.world.size(), 7) << scenario << " " << i;
      // The scene's own matrix allows nothing the SRDF does not.
      const AllowedCollisionMatrix with_scene =
          allowCollisions(robot.allowedCollisions(), scene.allowed_pairs);
      EXPECT_EQ(with_scene.count(), robot.allowedCollisions().count()) << scenario << " " << i;
      CollisionData data(robot, scene.world);
      for (const VectorXd* q : {&request.start, &request.goal}) {
        EXPECT_TRUE(withinLimits(model, *q)) << scenario << " " << i;
        EXPECT_FALSE(isInCollision(robot, data, *q)) << scenario << " " << i;
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 500);
}

TEST(MbmProblems, AGoalPushedDownIsInCollision) {
  // The check above could pass with an empty or misplaced world: a goal pushed down into the
  // table of table_pick must collide.
  const KinematicModel model = mbmArm();
  const CollisionModel robot = mbmRobot(model);
  const test::MbmProblems problems(kMbmDir);
  int colliding = 0;
  for (int i = 1; i <= 10; ++i) {
    const MoveItScene scene = loadMoveItScene(problems.scene("table_pick", i));
    const MotionPlanRequest request = loadMotionPlanRequest(problems.request("table_pick", i), model);
    CollisionData data(robot, scene.world);
    VectorXd q = request.goal;
    q[1] = std::min(q[1] + 0.6, model.upperLimits()[1]);  // shoulder further down
    q[3] = std::min(q[3] + 1.0, model.upperLimits()[3]);  // elbow stretched
    colliding += isInCollision(robot, data, q);
    EXPECT_FALSE(isInCollision(robot, data, request.goal));
  }
  EXPECT_GE(colliding, 5);
}

}  // namespace
}  // namespace cyclik::planners
