// PlanningSetup from a robot's stock MoveIt files: the MBM Fetch's URDF and SRDF unchanged, the
// request's group, its scene in base_link (the URDF root), the whole robot checked; the path's
// states re-checked against the mobile base and the fixed torso, which lie above the group's
// base for the `arm` group.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cyclik/collision/collision.hpp"
#include "cyclik/collision/collision_data.hpp"
#include "cyclik/planners/motion_plan_request.hpp"
#include "cyclik/planners/planning_setup.hpp"
#include "support/mbm_problems.hpp"

namespace cyclik::planners {
namespace {

const std::string kFetch = std::string(CYCLIK_ROBOTS_DIR) + "/mbm_fetch";

TEST(WholeRobotPlanning, TheStockFetchPlansTheRequestsGroupFromItsFiles) {
  const test::MbmProblems files(kFetch, "fetch");
  const std::string request_file = files.request("table_pick", 2);
  const MotionPlanRequest header = loadMotionPlanRequest(request_file);
  ASSERT_EQ(header.group_name, "arm_with_torso");
  PlanningOptions options;
  options.srdf = kFetch + "/fetch.srdf";
  options.group = header.group_name;
  options.planner_rng_seed = 3;
  // The request in the group's order, read with the model the setup loads.
  PlanningSetup probe(kFetch + "/fetch.urdf", "", JointGoal{VectorXd::Zero(8), 1e-6},
                      VectorXd::Zero(8), options);
  const MotionPlanRequest request = loadMotionPlanRequest(request_file, probe.model());
  PlanningSetup setup(kFetch + "/fetch.urdf", files.scene("table_pick", 2),
                      JointGoal{request.goal, 1e-6}, request.start, options);
  ASSERT_FALSE(setup.warnings().empty());
  EXPECT_NE(setup.warnings()[0].find("87 of 162"), std::string::npos);
  EXPECT_GT(setup.world().size(), 0);
  EXPECT_GE(setup.collisionModel().findLink("base_link"), 0);
  const PlanResult r = setup.plan(10.0);
  ASSERT_TRUE(r.exact) << r.message;
  // Every state free with the whole robot in the scene, by the plain FCL query.
  CollisionData data(setup.collisionModel(), setup.world());
  for (size_t i = 0; i < r.path.size(); ++i) {
    ASSERT_FALSE(isInCollision(setup.collisionModel(), data, r.path[i])) << "state " << i;
  }
}

}  // namespace
}  // namespace cyclik::planners
