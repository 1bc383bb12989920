// loadRobot(): the one way in from a robot's files. Stock files load unchanged (the Fetch's
// package:// URIs without package directories), the links that stand still are frames a scene
// may use, the links that move are refused as attached objects, a joint state holds the joints
// that are not planned.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "cyclik/collision/allowed_collision_matrix.hpp"
#include "cyclik/collision/collision.hpp"
#include "cyclik/collision/collision_data.hpp"
#include "cyclik/collision/moveit_scene.hpp"
#include "cyclik/collision/robot_loader.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/kinematics/random.hpp"
#include "support.hpp"
#include "support/scratch_dir.hpp"

namespace cyclik {
namespace {

using test::errorOf;
using test::kRobotsDir;
using ::testing::HasSubstr;

RobotDescription fetchArm() {
  RobotDescription d;
  d.urdf = kRobotsDir + "/mbm_fetch/fetch.urdf";
  d.base_link = "torso_lift_link";
  d.tip_link = "gripper_link";
  d.acm_samples = 0;  // the adjacent pairs only
  return d;
}

std::string messageOf(const std::function<void()>& f) {
  const auto e = errorOf(f);
  return e ? std::string(e->what()) : std::string();
}

TEST(RobotLoader, StockFetchLoadsWithItsPackageUrisAndStandingLinks) {
  RobotDescription d = fetchArm();
  d.joint_values = {{"torso_lift_joint", 0.3}};
  const LoadedRobot robot = loadRobot(d);
  EXPECT_EQ(robot.world_frame, "base_link");
  EXPECT_EQ(robot.model->kinematics().nq(), 7);
  EXPECT_EQ(robot.held_values.at("torso_lift_joint"), 0.3);
  ASSERT_EQ(robot.fixed_links.count("base_link"), 1u);
  EXPECT_TRUE(robot.fixed_links.at("base_link").isApprox(Isometry3d::Identity(), 1e-15));
  ASSERT_EQ(robot.fixed_links.count("torso_lift_link"), 1u);
  // The chain's base, where the held torso put it: X_WB of the collision model.
  EXPECT_TRUE(robot.fixed_links.at("torso_lift_link").isApprox(robot.model->X_WB(), 1e-15));
  const std::vector<std::string>& moving = robot.moving_links;
  EXPECT_NE(std::find(moving.begin(), moving.end(), "gripper_link"), moving.end());
  EXPECT_EQ(std::find(moving.begin(), moving.end(), "base_link"), moving.end());
  // The torso moved the base 0.3 m up against the torso at 0.
  RobotDescription low = fetchArm();
  const LoadedRobot at_zero = loadRobot(low);
  EXPECT_NEAR(robot.model->X_WB().translation().z() - at_zero.model->X_WB().translation().z(), 0.3,
              1e-12);
}

TEST(RobotLoader, SceneFramesAreTheWorldAndTheLinksStandingInIt) {
  const LoadedRobot robot = loadRobot(fetchArm());
  const MoveItSceneOptions options = robot.sceneOptions();
  const auto scene = [&](const std::string& frame) {
    return "world:\n  collision_objects:\n    - id: box\n      header: {frame_id: " + frame +
           "}\n      primitives: [{type: box, dimensions: [0.1, 0.1, 0.1]}]\n"
           "      primitive_poses: [{position: [0.5, 0, 0], orientation: [0, 0, 0, 1]}]\n";
  };
  // In the world frame (by its names) and in a link that stands still.
  for (const std::string frame : {"world", "base_link", "\"\""}) {
    const CollisionWorld w = parseMoveItScene(scene(frame), options, "s.yaml").world;
    EXPECT_TRUE(w.obstacle(0).X_BO.translation().isApprox(Vector3d(0.5, 0, 0), 1e-12)) << frame;
  }
  const CollisionWorld in_torso = parseMoveItScene(scene("torso_lift_link"), options, "s.yaml").world;
  const Vector3d expected = robot.model->X_WB() * Vector3d(0.5, 0, 0);
  EXPECT_TRUE(in_torso.obstacle(0).X_BO.translation().isApprox(expected, 1e-12));
  // A link the arm moves: an attached object, refused by name.
  const std::string attached =
      messageOf([&] { parseMoveItScene(scene("gripper_link"), options, "s.yaml"); });
  EXPECT_THAT(attached, HasSubstr("s.yaml"));
  EXPECT_THAT(attached, HasSubstr("gripper_link"));
  EXPECT_THAT(attached, HasSubstr("attached"));
  const std::string unknown =
      messageOf([&] { parseMoveItScene(scene("map"), options, "s.yaml"); });
  EXPECT_THAT(unknown, HasSubstr("'map' is not a frame of the world"));
  EXPECT_THAT(unknown, HasSubstr("torso_fixed_link"));
}

// A MoveIt start state names every joint: the arm's are the start, the torso is held, the
// joints this URDF does not move (wheels, head, fingers) are listed as ignored.
TEST(RobotLoader, AJointStateHoldsTheJointsThatAreNotPlanned) {
  const LoadedRobot robot = loadRobot(fetchArm());
  const std::vector<std::string> names = {"l_wheel_joint", "torso_lift_joint",
                                          "shoulder_pan_joint", "head_pan_joint"};
  std::vector<std::string> ignored;
  const std::map<std::string, double> held =
      heldValuesOf(robot, names, {0.0, 0.1, 1.32, 0.0}, &ignored);
  EXPECT_EQ(held, (std::map<std::string, double>{{"torso_lift_joint", 0.1}}));
  EXPECT_EQ(ignored, (std::vector<std::string>{"l_wheel_joint", "head_pan_joint"}));
  EXPECT_THROW(heldValuesOf(robot, names, {0.0}), std::invalid_argument);
}

TEST(RobotLoader, ExcludedLinksAreSaidAndAMatrixFileAddsToTheAdjacentPairs) {
  RobotDescription d = fetchArm();
  d.excluded_links = {"base_link"};
  const LoadedRobot robot = loadRobot(d);
  ASSERT_EQ(robot.warnings.size(), 1u);
  EXPECT_THAT(robot.warnings[0], HasSubstr("base_link"));
  EXPECT_EQ(robot.model->findLink("base_link"), -1);

  const LoadedRobot plain = loadRobot(fetchArm());
  const AllowedCollisionMatrix& adjacent = plain.model->allowedCollisions();
  const int adjacent_pairs = adjacent.count(AllowedReason::kAdjacent);
  ASSERT_GT(adjacent_pairs, 0);
  AllowedCollisionMatrix user(adjacent.links());
  user.set("base_link", "gripper_link", AllowedReason::kUser);
  const test::ScratchDir dir("robot_loader_acm");
  const std::string file = (dir.path() / "acm.txt").string();
  saveAllowedCollisionMatrix(user, plain.model->robotName(), file);
  RobotDescription with_file = fetchArm();
  with_file.acm_file = file;
  const LoadedRobot added = loadRobot(with_file);
  const AllowedCollisionMatrix& acm = added.model->allowedCollisions();
  EXPECT_EQ(acm.count(AllowedReason::kAdjacent), adjacent_pairs);
  EXPECT_TRUE(acm.allowed(acm.find("base_link"), acm.find("gripper_link")));
}

RobotDescription group(const std::string& robot, const std::string& name) {
  RobotDescription d;
  d.urdf = kRobotsDir + "/mbm_" + robot + "/" + robot + ".urdf";
  d.srdf = kRobotsDir + "/mbm_" + robot + "/" + robot + ".srdf";
  d.group = name;
  return d;
}

// The planning groups of the stock SRDFs, unchanged: the chain, the world frame, the SRDF's
// matrix with the pairs of links this URDF lacks skipped and said.
TEST(RobotLoader, StockSrdfGroupsPlanTheirChainInTheirWorld) {
  const LoadedRobot fetch = loadRobot(group("fetch", "arm_with_torso"));
  EXPECT_EQ(fetch.group, "arm_with_torso");
  EXPECT_EQ(fetch.world_frame, "base_link");
  const KinematicModel& km = fetch.model->kinematics();
  ASSERT_EQ(km.nq(), 8);
  EXPECT_EQ(km.variable(0).name, "torso_lift_joint");
  EXPECT_EQ(km.baseFrame(), "base_link");
  EXPECT_EQ(km.tipFrame(), "wrist_roll_link");
  const auto skipped =
      std::find_if(fetch.warnings.begin(), fetch.warnings.end(),
                   [](const std::string& w) { return w.find("87 of 162") != std::string::npos; });
  EXPECT_NE(skipped, fetch.warnings.end());
  EXPECT_GT(fetch.model->allowedCollisions().count(AllowedReason::kNever), 0);

  const LoadedRobot arm = loadRobot(group("fetch", "arm"));
  EXPECT_EQ(arm.model->kinematics().baseFrame(), "torso_lift_link");
  EXPECT_GE(arm.model->findLink("base_link"), 0);  // above the group's base, still checked

  const LoadedRobot left = loadRobot(group("baxter", "left_arm"));
  EXPECT_EQ(left.world_frame, "world");
  EXPECT_EQ(left.model->kinematics().nq(), 7);
  EXPECT_EQ(left.model->kinematics().tipFrame(), "left_gripper");
  EXPECT_GE(left.model->findLink("right_upper_shoulder"), 0);  // the other arm, held
  const MoveItSceneOptions scene = left.sceneOptions();
  EXPECT_NE(std::find(scene.world_frames.begin(), scene.world_frames.end(), "base"),
            scene.world_frames.end());

  const LoadedRobot panda = loadRobot(group("panda", "panda_arm"));
  EXPECT_EQ(panda.world_frame, "world");
  EXPECT_EQ(panda.model->kinematics().tipFrame(), "panda_link8");
}

// Baxter's both_arms (two chain subgroups) plans as the chain from one arm's tip through the
// torso to the other's: its 14 variables, each arm's links where that arm's own chain puts them
// at the same joint values, in the world frame.
TEST(RobotLoader, AGroupOfTwoChainsPlansAsOneChainThroughTheirCommonAncestor) {
  const LoadedRobot both = loadRobot(group("baxter", "both_arms"));
  const LoadedRobot left = loadRobot(group("baxter", "left_arm"));
  const LoadedRobot right = loadRobot(group("baxter", "right_arm"));
  const KinematicModel& km = both.model->kinematics();
  ASSERT_EQ(km.nq(), 14);
  EXPECT_TRUE(both.model->anchored());
  EXPECT_THAT(both.warnings[0], HasSubstr("planned as one chain"));
  EXPECT_GT(both.fixed_links.count("torso"), 0u);
  Rng rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd q = randomConfiguration(km, rng);
    for (const LoadedRobot* arm : {&left, &right}) {
      const KinematicModel& ka = arm->model->kinematics();
      VectorXd qa(ka.nq());
      for (int i = 0; i < ka.nq(); ++i) qa[i] = q[km.variableIndex(ka.variable(i).name)];
      KinematicData d_both(km), d_arm(ka);
      forwardKinematics(km, d_both, q);
      forwardKinematics(ka, d_arm, qa);
      for (const CollisionLink& link : arm->model->links()) {
        if (arm->fixed_links.count(link.name) > 0) continue;  // the arm's own moving links
        const Isometry3d X_b = linkPlacement(*both.model, d_both, both.model->linkIndex(link.name));
        const Isometry3d X_a = linkPlacement(*arm->model, d_arm, arm->model->linkIndex(link.name));
        ASSERT_TRUE(X_b.isApprox(X_a, 1e-9)) << link.name;
      }
    }
  }
}

TEST(RobotLoader, AGroupThatIsNotOneChainIsRefusedNamingItsSubgroups) {
  const std::string message = messageOf([] { loadRobot(group("fetch", "gripper")); });
  EXPECT_THAT(message, HasSubstr("fetch.srdf"));
  EXPECT_THAT(message, HasSubstr("gripper"));
  EXPECT_THAT(messageOf([] { loadRobot(group("fetch", "no_group")); }), HasSubstr("no_group"));
  RobotDescription both = group("fetch", "arm");
  both.base_link = "base_link";
  EXPECT_THROW(loadRobot(both), std::invalid_argument);
  RobotDescription strict = group("fetch", "arm");
  strict.strict_srdf = true;
  EXPECT_THAT(messageOf([&] { loadRobot(strict); }), HasSubstr("fetch.srdf"));
}

TEST(RobotLoader, BadDescriptionsAreNamed) {
  RobotDescription d = fetchArm();
  d.joint_values = {{"no_such_joint", 0.0}};
  EXPECT_THAT(messageOf([&] { loadRobot(d); }), HasSubstr("no_such_joint"));
  RobotDescription e = fetchArm();
  e.excluded_links = {"no_such_link"};
  EXPECT_THAT(messageOf([&] { loadRobot(e); }), HasSubstr("no_such_link"));
  EXPECT_THROW(loadRobot(RobotDescription()), std::invalid_argument);
}

}  // namespace
}  // namespace cyclik
