// planners::PathChecker, the independent check of the plan job and mbm_bench, on paths it must
// refuse: a motion through an obstacle between two free states, a state in collision, outside
// the limits, a wrong start, a wrong joint goal, a wrong pose goal.

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "cyclik/collision/collision_model.hpp"
#include "cyclik/collision/moveit_scene.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/planners/path_check.hpp"
#include "cyclik/planners/planning_setup.hpp"

namespace cyclik {
namespace {

const std::string kMbmDir = CYCLIK_MBM_DIR;

class PathCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    UrdfChain chain;
    chain.base_link = "panda_link0";
    chain.tip_link = "panda_hand";
    const KinematicModel kinematics = loadUrdfModel(kMbmDir + "/panda.urdf", chain);
    const CollisionModel loaded = loadCollisionModel(kMbmDir + "/panda.urdf", kinematics);
    model_ = std::make_shared<const CollisionModel>(
        loaded.withAllowedCollisions(loadSrdfAllowedCollisions(loaded, kMbmDir + "/panda.srdf")));
    q1_.resize(7);
    q1_ << -0.8, -0.3, 0, -2.0, 0, 1.8, 0.8;
    q2_ = q1_;
    q2_[0] = 0.8;  // joint 1 swings the hand about 0.8 m across
    // A small box where the hand is halfway: free at both ends, hit in between.
    KinematicData data(kinematics);
    forwardKinematics(kinematics, data, (q1_ + q2_) / 2);
    Isometry3d X_BO = Isometry3d::Identity();
    X_BO.translation() = data.X_BE.translation();
    world_.addBox("block", Vector3d::Constant(0.04), X_BO);
    forwardKinematics(kinematics, data, q2_);
    X_BG_ = data.X_BE;
  }

  /// The planner's space for the motion resolution (a setup without the obstacle).
  std::shared_ptr<planners::JointStateSpace> space() {
    if (!setup_) {
      setup_ = std::make_unique<planners::PlanningSetup>(
          model_, CollisionWorld(), planners::JointGoal{q2_, 1e-6}, q1_);
    }
    return setup_->space();
  }

  std::shared_ptr<const CollisionModel> model_;
  CollisionWorld world_;
  VectorXd q1_, q2_;
  Isometry3d X_BG_;
  std::unique_ptr<planners::PlanningSetup> setup_;
};

TEST_F(PathCheck, AMotionThroughAnObstacleBetweenFreeStatesIsRefused) {
  planners::PathChecker free(*model_, CollisionWorld());
  EXPECT_EQ(free.checkToJoints({q1_, q2_}, q1_, q2_, space()), "");
  EXPECT_EQ(free.checkToPose({q1_, q2_}, q1_, X_BG_, space()), "");
  planners::PathChecker checker(*model_, world_);
  const std::string why = checker.checkToJoints({q1_, q2_}, q1_, q2_, space());
  EXPECT_EQ(why.rfind("motion 0-1 in collision at ", 0), 0u) << why;
  EXPECT_NE(why.find("block"), std::string::npos) << why;
  // The same motion cut at its middle: that state is in collision.
  const std::string at_state = checker.checkToJoints({q1_, (q1_ + q2_) / 2, q2_}, q1_, q2_, space());
  EXPECT_EQ(at_state.rfind("state 1 in collision (", 0), 0u) << at_state;
}

TEST_F(PathCheck, LimitsStartAndGoalsAreChecked) {
  planners::PathChecker checker(*model_, CollisionWorld());
  EXPECT_EQ(checker.checkToJoints({}, q1_, q2_, space()), "empty path");
  VectorXd beyond = q2_;
  beyond[3] = model_->kinematics().upperLimits()[3] + 0.1;
  EXPECT_EQ(checker.checkToJoints({q1_, beyond}, q1_, beyond, space()), "state 1 outside the limits");
  EXPECT_EQ(checker.checkToJoints({q2_, q1_}, q1_, q1_, space()), "does not start at the start");
  EXPECT_EQ(checker.checkToJoints({q1_, q2_}, q1_, q1_, space()), "does not end at the goal");
  const std::string pose = checker.checkToPose({q1_, q1_}, q1_, X_BG_, space());
  EXPECT_NE(pose.find("from the goal pose"), std::string::npos) << pose;
}

}  // namespace
}  // namespace cyclik
