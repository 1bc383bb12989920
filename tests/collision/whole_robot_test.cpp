// The whole robot in the collision model, whatever the chain: links above the chain's base
// (the Fetch's mobile base under its torso), beside it (Baxter's other arm, its head) and below
// it, in the world frame of the URDF's root, with the joints off the chain at their values.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <tinyxml.h>

#include <algorithm>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "cyclik/collision/collision.hpp"
#include "cyclik/collision/collision_data.hpp"
#include "cyclik/collision/collision_model.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/kinematics/random.hpp"
#include "cyclik/urdf/urdf_collision.hpp"
#include "cyclik/urdf/urdf_loader.hpp"
#include "support.hpp"

namespace cyclik {
namespace {

using test::errorOf;
using test::kRobotsDir;
using ::testing::HasSubstr;

struct StockRobot {
  std::string urdf;
  std::string package_dir;  // the folder that holds the package "meshes" (Fetch) or ""
};

StockRobot fetch() {
  return {kRobotsDir + "/mbm_fetch/fetch.urdf", kRobotsDir + "/mbm_fetch"};
}
StockRobot baxter() { return {kRobotsDir + "/mbm_baxter/baxter.urdf", ""}; }
StockRobot mbmPanda() { return {kRobotsDir + "/mbm_panda/panda.urdf", ""}; }

CollisionModel load(const StockRobot& robot, const std::string& base, const std::string& tip,
                    const std::map<std::string, double>& held = {},
                    const std::vector<std::string>& excluded = {}) {
  UrdfChain chain;
  chain.base_link = base;
  chain.tip_link = tip;
  const KinematicModel kinematics = loadUrdfModel(robot.urdf, chain);
  UrdfGeometryOptions options;
  if (!robot.package_dir.empty()) options.package_dirs = {robot.package_dir};
  options.joint_values = held;
  options.excluded_links = excluded;
  return loadCollisionModel(robot.urdf, kinematics, options);
}

/// The links with a <collision> element, read from the URDF's XML directly (not through the
/// loader under test).
std::set<std::string> linksWithCollisionGeometry(const std::string& urdf) {
  TiXmlDocument doc;
  EXPECT_TRUE(doc.LoadFile(urdf.c_str())) << urdf;
  std::set<std::string> links;
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  for (const TiXmlElement* l = robot ? robot->FirstChildElement("link") : nullptr; l != nullptr;
       l = l->NextSiblingElement("link")) {
    if (l->FirstChildElement("collision") != nullptr) links.insert(l->Attribute("name"));
  }
  return links;
}

/// The message of the cyclik::Error `f` throws ("" if none).
std::string messageOf(const std::function<void()>& f) {
  const auto e = errorOf(f);
  return e ? std::string(e->what()) : std::string();
}

std::set<std::string> modelLinks(const CollisionModel& model) {
  std::set<std::string> names;
  for (const CollisionLink& l : model.links()) names.insert(l.name);
  return names;
}

struct ChainCase {
  const char* robot;
  StockRobot (*files)();
  const char* base;
  const char* tip;
};

class EveryLinkWithGeometry : public ::testing::TestWithParam<ChainCase> {};

// The planning groups of the MBM robots' SRDFs, as chains, and chains from other links.
TEST_P(EveryLinkWithGeometry, IsInTheCollisionModel) {
  const ChainCase& c = GetParam();
  const StockRobot robot = c.files();
  const CollisionModel model = load(robot, c.base, c.tip);
  EXPECT_EQ(modelLinks(model), linksWithCollisionGeometry(robot.urdf));
  EXPECT_TRUE(model.excludedLinks().empty());
}

INSTANTIATE_TEST_SUITE_P(
    StockRobots, EveryLinkWithGeometry,
    ::testing::Values(ChainCase{"panda_arm", mbmPanda, "panda_link0", "panda_link8"},
                      ChainCase{"panda_from_link3", mbmPanda, "panda_link3", "panda_hand"},
                      ChainCase{"fetch_arm", fetch, "torso_lift_link", "gripper_link"},
                      ChainCase{"fetch_arm_with_torso", fetch, "base_link", "wrist_roll_link"},
                      ChainCase{"baxter_left_arm", baxter, "left_arm_mount", "left_gripper"},
                      ChainCase{"baxter_right_arm", baxter, "right_arm_mount", "right_gripper"}),
    [](const ::testing::TestParamInfo<ChainCase>& p) { return std::string(p.param.robot); });

// The state of the Fetch's arm group (torso_lift_link -> gripper_link) that reaches through the
// mobile base: in collision with base_link, which lies above the chain's base.
TEST(WholeRobot, FetchArmThroughTheMobileBaseIsInCollision) {
  const CollisionModel model = load(fetch(), "torso_lift_link", "gripper_link");
  ASSERT_GE(model.findLink("base_link"), 0);
  CollisionData data(model);
  VectorXd q(7);
  q << -0.959, 1.486, 1.623, -0.631, 0.889, -0.514, -0.745;
  const std::vector<CollisionPair> pairs = collidingPairs(model, data, q);
  const int base_link = model.linkIndex("base_link");
  const bool hits_base = std::any_of(pairs.begin(), pairs.end(), [&](const CollisionPair& p) {
    return !p.world && (p.link == base_link || p.other == base_link);
  });
  EXPECT_TRUE(hits_base);
  // The same arm state with the torso as a variable (base_link the chain's base): the same
  // pairs, the links at the same places.
  const CollisionModel with_torso = load(fetch(), "base_link", "gripper_link");
  VectorXd q8(8);
  q8 << 0.0, q;
  CollisionData data8(with_torso);
  const std::vector<CollisionPair> pairs8 = collidingPairs(with_torso, data8, q8);
  std::set<std::string> names, names8;
  for (const CollisionPair& p : pairs) names.insert(pairName(model, data, p));
  for (const CollisionPair& p : pairs8) names8.insert(pairName(with_torso, data8, p));
  EXPECT_EQ(names, names8);
}

// A link's place in the world frame does not depend on which chain plans: the Fetch's arm from
// torso_lift_link with the torso held at 0.25 m, against the chain from base_link with the torso
// a variable at 0.25 m, over random arm states.
TEST(WholeRobot, HeldJointsPlaceTheLinksAsTheChainWould) {
  const std::map<std::string, double> held = {{"torso_lift_joint", 0.25}};
  const CollisionModel arm = load(fetch(), "torso_lift_link", "gripper_link", held);
  const CollisionModel whole = load(fetch(), "base_link", "gripper_link");
  EXPECT_EQ(arm.worldLink(), "base_link");
  EXPECT_FALSE(arm.baseIsWorld());
  KinematicData kd_arm(arm.kinematics()), kd_whole(whole.kinematics());
  Rng rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const VectorXd q = randomConfiguration(arm.kinematics(), rng);
    VectorXd q8(8);
    q8 << 0.25, q;
    forwardKinematics(arm.kinematics(), kd_arm, q);
    forwardKinematics(whole.kinematics(), kd_whole, q8);
    for (size_t l = 0; l < arm.links().size(); ++l) {
      const int w = whole.linkIndex(arm.links()[l].name);
      const Isometry3d X_a = linkPlacement(arm, kd_arm, static_cast<int>(l));
      const Isometry3d X_w = linkPlacement(whole, kd_whole, w);
      EXPECT_TRUE(X_a.isApprox(X_w, 1e-12)) << arm.links()[l].name << "\n"
                                            << X_a.matrix() << "\n" << X_w.matrix();
    }
  }
}

// Baxter's left arm plans; the right arm stands at its held values, where its own chain would
// put it.
TEST(WholeRobot, TheOtherArmStandsAtItsHeldValues) {
  const std::map<std::string, double> right = {{"right_s0", 0.3},  {"right_s1", -0.5},
                                               {"right_e0", 0.2},  {"right_e1", 1.1},
                                               {"right_w0", -0.4}, {"right_w1", 0.6},
                                               {"right_w2", 0.1}};
  const CollisionModel left = load(baxter(), "left_arm_mount", "left_gripper", right);
  const CollisionModel right_chain = load(baxter(), "right_arm_mount", "right_gripper");
  EXPECT_EQ(left.worldLink(), "base");
  VectorXd q_right(7);
  q_right << 0.3, -0.5, 0.2, 1.1, -0.4, 0.6, 0.1;
  KinematicData kd_left(left.kinematics()), kd_right(right_chain.kinematics());
  forwardKinematics(left.kinematics(), kd_left, VectorXd::Zero(7));
  forwardKinematics(right_chain.kinematics(), kd_right, q_right);
  int compared = 0;
  for (const CollisionLink& link : right_chain.links()) {
    if (link.name.rfind("right_", 0) != 0) continue;
    const Isometry3d X_l = linkPlacement(left, kd_left, left.linkIndex(link.name));
    const Isometry3d X_r = linkPlacement(right_chain, kd_right, right_chain.linkIndex(link.name));
    EXPECT_TRUE(X_l.isApprox(X_r, 1e-12)) << link.name;
    ++compared;
  }
  EXPECT_GE(compared, 7);
}

// The chain from the root: W is B, nothing is placed (the common case keeps its fast path).
TEST(WholeRobot, AChainFromTheRootHasItsBaseAsTheWorld) {
  const CollisionModel panda = load(mbmPanda(), "panda_link0", "panda_link8");
  EXPECT_TRUE(panda.baseIsWorld());
  EXPECT_EQ(panda.worldLink(), "panda_link0");
}

TEST(WholeRobot, ALinkLeavesTheModelOnlyWhenNamed) {
  const CollisionModel model =
      load(fetch(), "torso_lift_link", "gripper_link", {}, {"base_link", "bellows_link"});
  EXPECT_EQ(model.findLink("base_link"), -1);
  // bellows_link has no geometry: only the links that had some are reported.
  EXPECT_EQ(model.excludedLinks(), std::vector<std::string>{"base_link"});
  EXPECT_GE(model.findLink("torso_fixed_link"), 0);
  const std::string message =
      messageOf([] { load(fetch(), "torso_lift_link", "gripper_link", {}, {"no_such_link"}); });
  EXPECT_THAT(message, HasSubstr("no_such_link"));
  EXPECT_THAT(message, HasSubstr("excluded_links"));
}

TEST(WholeRobot, HeldValuesAreCheckedAgainstTheLimits) {
  const std::string beyond = messageOf(
      [] { load(fetch(), "torso_lift_link", "gripper_link", {{"torso_lift_joint", 2.0}}); });
  EXPECT_THAT(beyond, HasSubstr("torso_lift_joint"));
  EXPECT_THAT(beyond, HasSubstr("outside the joint's limits"));
  const std::string on_chain = messageOf(
      [] { load(fetch(), "torso_lift_link", "gripper_link", {{"shoulder_pan_joint", 0.1}}); });
  EXPECT_THAT(on_chain, HasSubstr("on the chain"));
}

}  // namespace
}  // namespace cyclik
