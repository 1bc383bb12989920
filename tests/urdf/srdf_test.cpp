#include "cyclik/urdf/srdf.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cyclik/kinematics/error.hpp"
#include "support/error_of.hpp"

namespace cyclik {
namespace {

using test::errorOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

const std::string kRobotsDir = CYCLIK_ROBOTS_DIR;
const std::string kPanda = kRobotsDir + "/mbm_panda/panda";
const std::string kFetch = kRobotsDir + "/mbm_fetch/fetch";
const std::string kBaxter = kRobotsDir + "/mbm_baxter/baxter";

const std::vector<std::string> kPandaArm = {"panda_joint1", "panda_joint2", "panda_joint3",
                                            "panda_joint4", "panda_joint5", "panda_joint6",
                                            "panda_joint7"};
const std::vector<std::string> kFetchArm = {
    "shoulder_pan_joint", "shoulder_lift_joint", "upperarm_roll_joint", "elbow_flex_joint",
    "forearm_roll_joint", "wrist_flex_joint",    "wrist_roll_joint"};

// ----------------------------------------------------------------------------------------------
// The stock files (MotionBenchMaker's Panda, Fetch and Baxter, unchanged)

TEST(Srdf, StockFilesParse) {
  const SrdfModel panda = loadSrdf(kPanda + ".srdf");
  EXPECT_EQ(panda.source, kPanda + ".srdf");
  EXPECT_EQ(panda.robot_name, "panda");
  ASSERT_EQ(panda.groups.size(), 3u);
  EXPECT_EQ(panda.groups[0].name, "panda_arm");
  ASSERT_EQ(panda.groups[0].chains.size(), 1u);
  EXPECT_EQ(panda.groups[0].chains[0].base_link, "panda_link0");
  EXPECT_EQ(panda.groups[0].chains[0].tip_link, "panda_link8");
  EXPECT_THAT(panda.groups[1].links,
              ElementsAre("panda_hand", "panda_leftfinger", "panda_rightfinger"));
  EXPECT_THAT(panda.groups[1].joints, ElementsAre("panda_finger_joint1"));
  EXPECT_THAT(panda.groups[2].subgroups, ElementsAre("panda_arm", "hand"));
  EXPECT_EQ(panda.group_states.size(), 5u);
  EXPECT_EQ(panda.group_states[0].name, "ready");
  ASSERT_EQ(panda.group_states[0].values.size(), 7u);
  EXPECT_EQ(panda.group_states[0].values[1].joint, "panda_joint2");
  EXPECT_THAT(panda.group_states[0].values[1].value, ElementsAre(-0.785));
  ASSERT_EQ(panda.end_effectors.size(), 1u);
  EXPECT_EQ(panda.end_effectors[0].parent_group, "panda_arm");
  EXPECT_EQ(panda.passive_joints.size(), 0u);  // the Panda's is inside a group: ignored
  ASSERT_EQ(panda.warnings.size(), 1u);
  EXPECT_THAT(panda.warnings[0], HasSubstr("<passive_joint> on line 80"));
  EXPECT_EQ(panda.disable_collisions.size(), 34u);
  EXPECT_EQ(panda.disable_collisions[1].link1, "panda_link0");
  EXPECT_EQ(panda.disable_collisions[1].link2, "panda_link2");
  EXPECT_EQ(panda.disable_collisions[1].reason, "Never");
  EXPECT_EQ(panda.disable_collisions[1].line, 52);

  const SrdfModel fetch = loadSrdf(kFetch + ".srdf");
  EXPECT_EQ(fetch.groups.size(), 5u);
  EXPECT_EQ(fetch.disable_collisions.size(), 162u);
  EXPECT_TRUE(fetch.virtual_joints.empty());
  EXPECT_TRUE(fetch.warnings.empty());
  ASSERT_EQ(fetch.end_effectors.size(), 1u);
  EXPECT_EQ(fetch.end_effectors[0].parent_group, "");

  const SrdfModel baxter = loadSrdf(kBaxter + ".srdf");
  EXPECT_EQ(baxter.groups.size(), 5u);
  EXPECT_EQ(baxter.group_states.size(), 6u);
  EXPECT_EQ(baxter.end_effectors.size(), 2u);
  EXPECT_THAT(baxter.passive_joints, ElementsAre("virtual_joint"));
  EXPECT_EQ(baxter.disable_collisions.size(), 450u);
  EXPECT_TRUE(baxter.warnings.empty());
}

TEST(Srdf, PandaArmIsTheChainFromLink0ToLink8) {
  const SrdfModel srdf = loadSrdf(kPanda + ".srdf");
  const PlanningGroup arm = resolvePlanningGroup(srdf, kPanda + ".urdf", "panda_arm");
  EXPECT_EQ(arm.name, "panda_arm");
  EXPECT_EQ(arm.variables, kPandaArm);
  std::vector<std::string> joints = kPandaArm;
  joints.push_back("panda_joint8");  // fixed, link7 -> link8
  EXPECT_EQ(arm.joints, joints);
  EXPECT_THAT(arm.links, ElementsAre("panda_link1", "panda_link2", "panda_link3", "panda_link4",
                                     "panda_link5", "panda_link6", "panda_link7", "panda_link8"));
  EXPECT_TRUE(arm.is_chain);
  EXPECT_EQ(arm.base_link, "panda_link0");
  EXPECT_EQ(arm.tip_link, "panda_link8");
  ASSERT_TRUE(arm.end_effector);
  EXPECT_EQ(arm.end_effector->name, "hand");
  EXPECT_TRUE(arm.subgroups.empty());

  // The hand: MotionBenchMaker's URDF fixes both fingers, so it has no variables.
  const std::optional<Error> hand =
      errorOf([&] { resolvePlanningGroup(srdf, kPanda + ".urdf", "hand"); });
  ASSERT_TRUE(hand);
  EXPECT_THAT(hand->message(), HasSubstr("no variables"));

  const PlanningGroup both = resolvePlanningGroup(srdf, kPanda + ".urdf", "panda_arm_hand");
  EXPECT_EQ(both.variables, kPandaArm);
  EXPECT_EQ(both.joints.size(), 11u);
  EXPECT_TRUE(both.is_chain);
  EXPECT_EQ(both.base_link, "panda_link0");
  EXPECT_EQ(both.tip_link, "panda_hand");  // above the two fingers
  EXPECT_THAT(both.subgroups, ElementsAre("panda_arm", "hand"));
}

TEST(Srdf, FetchArmFromTheTorsoAndArmWithTorsoFromTheBase) {
  const SrdfModel srdf = loadSrdf(kFetch + ".srdf");
  const PlanningGroup arm = resolvePlanningGroup(srdf, kFetch + ".urdf", "arm");
  EXPECT_EQ(arm.variables, kFetchArm);
  EXPECT_TRUE(arm.is_chain);
  EXPECT_EQ(arm.base_link, "torso_lift_link");
  EXPECT_EQ(arm.tip_link, "wrist_roll_link");
  ASSERT_TRUE(arm.end_effector);  // by its parent_link, the SRDF names no parent_group
  EXPECT_EQ(arm.end_effector->name, "gripper");

  const PlanningGroup torso = resolvePlanningGroup(srdf, kFetch + ".urdf", "arm_with_torso");
  ASSERT_EQ(torso.variables.size(), 8u);
  EXPECT_EQ(torso.variables.front(), "torso_lift_joint");
  EXPECT_EQ(std::vector<std::string>(torso.variables.begin() + 1, torso.variables.end()),
            kFetchArm);
  EXPECT_TRUE(torso.is_chain);
  EXPECT_EQ(torso.base_link, "base_link");
  EXPECT_EQ(torso.tip_link, "wrist_roll_link");

  const PlanningGroup head = resolvePlanningGroup(srdf, kFetch + ".urdf", "head_with_torso");
  // MotionBenchMaker's URDF fixes the head: the torso is the one variable.
  EXPECT_THAT(head.joints, ElementsAre("torso_lift_joint", "head_pan_joint", "head_tilt_joint"));
  EXPECT_THAT(head.variables, ElementsAre("torso_lift_joint"));
  EXPECT_TRUE(head.is_chain);
  EXPECT_EQ(head.tip_link, "head_tilt_link");
  EXPECT_FALSE(head.end_effector);
}

TEST(Srdf, BaxterArmsAreChainsBothArmsIsNot) {
  const SrdfModel srdf = loadSrdf(kBaxter + ".srdf");
  const PlanningGroup left = resolvePlanningGroup(srdf, kBaxter + ".urdf", "left_arm");
  EXPECT_THAT(left.variables, ElementsAre("left_s0", "left_s1", "left_e0", "left_e1", "left_w0",
                                          "left_w1", "left_w2"));
  EXPECT_TRUE(left.is_chain);
  EXPECT_EQ(left.base_link, "left_arm_mount");
  // Below left_w2: left_wrist, left_hand, then (through left_gripper_base, not in the group)
  // left_gripper.
  EXPECT_EQ(left.tip_link, "left_gripper");
  ASSERT_TRUE(left.end_effector);
  EXPECT_EQ(left.end_effector->name, "left_hand_eef");

  const PlanningGroup both = resolvePlanningGroup(srdf, kBaxter + ".urdf", "both_arms");
  EXPECT_EQ(both.variables.size(), 14u);
  EXPECT_FALSE(both.is_chain);
  EXPECT_TRUE(both.base_link.empty());
  EXPECT_TRUE(both.tip_link.empty());
  EXPECT_THAT(both.subgroups, ElementsAre("right_arm", "left_arm"));
  for (const std::string& name : both.subgroups) {
    const PlanningGroup arm = resolvePlanningGroup(srdf, kBaxter + ".urdf", name);
    EXPECT_TRUE(arm.is_chain) << name;
    EXPECT_EQ(arm.variables.size(), 7u) << name;
    EXPECT_EQ(arm.tip_link, name.substr(0, name.find('_')) + "_gripper");
  }
}

TEST(Srdf, WorldFrameIsTheVirtualJointsParent) {
  const SrdfWorldFrame panda = srdfWorldFrame(loadSrdf(kPanda + ".srdf"), kPanda + ".urdf");
  EXPECT_EQ(panda.frame, "world");
  EXPECT_EQ(panda.root_link, "panda_link0");
  EXPECT_EQ(panda.virtual_joint, "virtual_joint");
  EXPECT_EQ(panda.type, "floating");
  const SrdfWorldFrame baxter = srdfWorldFrame(loadSrdf(kBaxter + ".srdf"), kBaxter + ".urdf");
  EXPECT_EQ(baxter.frame, "world");
  EXPECT_EQ(baxter.root_link, "base");
  const SrdfWorldFrame fetch = srdfWorldFrame(loadSrdf(kFetch + ".srdf"), kFetch + ".urdf");
  EXPECT_EQ(fetch.frame, "base_link");  // no virtual joint: the root
  EXPECT_TRUE(fetch.virtual_joint.empty());
}

// ----------------------------------------------------------------------------------------------
// A small tree: base -j1- l1 -j2- l2 -j3(fixed)- tool, l2 -jm(mimic j2)- lm, l1 -jb- lb,
// base -jc- lc

std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& extra = "") {
  return "  <joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
         "\"/><child link=\"" + child + "\"/><axis xyz=\"0 0 1\"/>" +
         (type == "fixed" ? "" : "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>") +
         extra + "</joint>\n";
}

const std::string kTree = [] {
  std::string xml = "<robot name=\"tree\">\n";
  for (const char* link : {"base", "l1", "l2", "tool", "lm", "lb", "lc"}) {
    xml += "  <link name=\"" + std::string(link) + "\"/>\n";
  }
  xml += joint("j1", "revolute", "base", "l1") + joint("j2", "revolute", "l1", "l2") +
         joint("j3", "fixed", "l2", "tool") +
         joint("jm", "revolute", "l2", "lm", "<mimic joint=\"j2\"/>") +
         joint("jb", "revolute", "l1", "lb") + joint("jc", "revolute", "base", "lc");
  return xml + "</robot>\n";
}();

SrdfModel srdf(const std::string& body) {
  return parseSrdf("<?xml version=\"1.0\"?>\n<robot name=\"tree\">\n" + body + "</robot>\n",
                   "tree.srdf");
}

PlanningGroup resolve(const std::string& body, const std::string& group = "g") {
  return resolvePlanningGroupFromString(srdf(body), kTree, group, "tree.urdf");
}

TEST(Srdf, GroupMembersAsMoveItReadsThem) {
  // A joint, a link (its parent joint), in tree order whatever the file's order.
  const PlanningGroup g =
      resolve("<group name=\"g\"><link name=\"l2\"/><joint name=\"j1\"/></group>\n");
  EXPECT_THAT(g.joints, ElementsAre("j1", "j2"));
  EXPECT_THAT(g.links, ElementsAre("l1", "l2"));
  EXPECT_TRUE(g.is_chain);
  EXPECT_EQ(g.base_link, "base");
  EXPECT_EQ(g.tip_link, "l2");

  // Fixed and mimic joints are members, not variables; the tip follows the group's links.
  const PlanningGroup with_tool = resolve(
      "<group name=\"g\"><joint name=\"j2\"/><link name=\"tool\"/><link name=\"lm\"/></group>\n");
  EXPECT_THAT(with_tool.variables, ElementsAre("j2"));
  EXPECT_EQ(with_tool.joints.size(), 3u);
  EXPECT_EQ(with_tool.tip_link, "l2");  // tool and lm both below l2: their common ancestor
  const PlanningGroup to_tool =
      resolve("<group name=\"g\"><joint name=\"j2\"/><link name=\"tool\"/></group>\n");
  EXPECT_EQ(to_tool.tip_link, "tool");

  // Two branches: not a chain.
  const PlanningGroup branches =
      resolve("<group name=\"g\"><joint name=\"j2\"/><joint name=\"jb\"/></group>\n");
  EXPECT_FALSE(branches.is_chain);
  EXPECT_TRUE(branches.tip_link.empty());
}

TEST(Srdf, ChainThroughTheCommonAncestorAsMoveItBuildsIt) {
  // lb up to l1, tool up to l1: j3, j2 and jb, and the parent joint of l1 (j1), which MoveIt's
  // RobotModel::addJointModelGroup takes too.
  const PlanningGroup across =
      resolve("<group name=\"g\"><chain base_link=\"lb\" tip_link=\"tool\"/></group>\n");
  EXPECT_THAT(across.joints, ElementsAre("j1", "j2", "j3", "jb"));
  EXPECT_TRUE(across.is_chain);
  EXPECT_EQ(across.base_link, "lb");
  EXPECT_EQ(across.tip_link, "tool");
  // Through the root: no joint above it.
  const PlanningGroup root =
      resolve("<group name=\"g\"><chain base_link=\"lc\" tip_link=\"l2\"/></group>\n");
  EXPECT_THAT(root.joints, ElementsAre("j1", "j2", "jc"));
  // Down a simple chain: the base's own parent joint is not in it.
  const PlanningGroup down =
      resolve("<group name=\"g\"><chain base_link=\"l1\" tip_link=\"tool\"/></group>\n");
  EXPECT_THAT(down.joints, ElementsAre("j2", "j3"));
}

TEST(Srdf, EndEffectorByParentGroupBeforeParentLink) {
  const std::string groups =
      "<group name=\"g\"><joint name=\"j1\"/><joint name=\"j2\"/></group>\n"
      "<group name=\"h\"><link name=\"tool\"/></group>\n";
  const PlanningGroup by_link =
      resolve(groups + "<end_effector name=\"e1\" parent_link=\"l2\" group=\"h\"/>\n");
  ASSERT_TRUE(by_link.end_effector);
  EXPECT_EQ(by_link.end_effector->name, "e1");
  const PlanningGroup by_group =
      resolve(groups +
              "<end_effector name=\"e1\" parent_link=\"l2\" group=\"h\"/>\n"
              "<end_effector name=\"e2\" parent_link=\"l1\" group=\"h\" parent_group=\"g\"/>\n");
  ASSERT_TRUE(by_group.end_effector);
  EXPECT_EQ(by_group.end_effector->name, "e2");
  EXPECT_FALSE(
      resolve(groups + "<end_effector name=\"e\" parent_link=\"lc\" group=\"h\"/>\n").end_effector);
}

// ----------------------------------------------------------------------------------------------
// Bad SRDFs: each refused naming the file, the element and its line

/// The cyclik::Error `f` throws, checked to name `file`; fails the test if there is none.
Error errorNaming(const std::string& file, const std::function<void()>& f,
                  const std::string& input) {
  const std::optional<Error> error = errorOf(f);
  if (!error) {
    ADD_FAILURE() << "no error for:\n" << input;
    return Error("", "", "");
  }
  EXPECT_EQ(error->file(), file);
  return *error;
}

/// The error parsing `text` (as bad.srdf) throws.
Error parseError(const std::string& text) {
  return errorNaming(
      "bad.srdf", [&] { parseSrdf(text, "bad.srdf"); }, text);
}

TEST(SrdfErrors, XmlSyntax) {
  const Error e = parseError("<robot name=\"r\">\n<group name=\"g\">\n</robot>\n");
  EXPECT_THAT(e.element(), HasSubstr("line "));
  EXPECT_THAT(e.message(), HasSubstr("XML syntax error"));
}

TEST(SrdfErrors, MissingAttribute) {
  const Error e = parseError(
      "<robot name=\"r\">\n<group name=\"g\">\n  <chain base_link=\"a\"/>\n</group>\n</robot>\n");
  EXPECT_EQ(e.element(), "<chain> on line 3");
  EXPECT_THAT(e.message(), HasSubstr("tip_link is missing"));
  const Error robot = parseError("<robot>\n</robot>\n");
  EXPECT_EQ(robot.element(), "<robot> on line 1");
  EXPECT_THAT(robot.message(), HasSubstr("name is missing"));
  const Error value = parseError(
      "<robot name=\"r\">\n<group_state name=\"s\" group=\"g\">\n<joint name=\"j\" value=\"x1\"/>"
      "\n</group_state>\n</robot>\n");
  EXPECT_EQ(value.element(), "<joint> on line 3");
  EXPECT_THAT(value.message(), HasSubstr("'x1' is not a list of finite numbers"));
}

TEST(SrdfErrors, UnknownElementInsideAGroup) {
  const Error e = parseError(
      "<robot name=\"r\">\n<group name=\"arm\">\n  <chian base_link=\"a\" tip_link=\"b\"/>\n"
      "</group>\n</robot>\n");
  EXPECT_EQ(e.element(), "<chian> on line 3");
  EXPECT_THAT(e.message(), HasSubstr("<group name=\"arm\"> on line 2"));
  // Unknown top-level elements are ignored, as srdfdom ignores them.
  EXPECT_EQ(srdf("<link_sphere_approximation link=\"l1\"/>\n").groups.size(), 0u);
}

TEST(SrdfErrors, SecondRootElement) {
  const Error e = parseError("<robot name=\"a\">\n</robot>\n<robot name=\"b\">\n</robot>\n");
  EXPECT_EQ(e.element(), "<robot> on line 3");
  EXPECT_THAT(e.message(), HasSubstr("second root element"));
  const Error other = parseError("<sdf name=\"a\"/>\n");
  EXPECT_THAT(other.message(), HasSubstr("root element is <robot>"));
}

TEST(SrdfErrors, DuplicateGroupName) {
  const Error e = parseError(
      "<robot name=\"r\">\n<group name=\"g\"><joint name=\"j1\"/></group>\n"
      "<group name=\"g\"><joint name=\"j2\"/></group>\n</robot>\n");
  EXPECT_EQ(e.element(), "<group name=\"g\"> on line 3");
  EXPECT_THAT(e.message(), HasSubstr("first is on line 2"));
}

TEST(SrdfErrors, GroupContainingItself) {
  const Error e = parseError(
      "<robot name=\"r\">\n<group name=\"a\"><group name=\"b\"/></group>\n"
      "<group name=\"b\"><joint name=\"j\"/><group name=\"a\"/></group>\n</robot>\n");
  EXPECT_THAT(e.element(), HasSubstr("on line 2"));
  EXPECT_THAT(e.message(), HasSubstr("contains itself"));
  EXPECT_THAT(e.message(), HasSubstr("a -> b -> a"));
  const Error self =
      parseError("<robot name=\"r\">\n<group name=\"a\">\n<group name=\"a\"/></group>\n</robot>\n");
  EXPECT_THAT(self.message(), HasSubstr("(a -> a)"));
}

TEST(SrdfErrors, UndefinedSubgroup) {
  const Error e = parseError(
      "<robot name=\"r\">\n<group name=\"a\">\n  <group name=\"arm\"/>\n</group>\n</robot>\n");
  EXPECT_EQ(e.element(), "<group name=\"arm\"> on line 3");
  EXPECT_THAT(e.message(), HasSubstr("subgroup 'arm' of <group name=\"a\"> on line 2"));
}

TEST(SrdfErrors, TooDeep) {
  std::string text = "<robot name=\"r\">\n";
  for (int i = 0; i < 1100; ++i) text += "<a>";
  const Error e = parseError(text);
  EXPECT_THAT(e.element(), HasSubstr("<a> on line 2"));
  EXPECT_THAT(e.message(), HasSubstr("nested more than 1000 levels"));
}

TEST(SrdfErrors, VirtualJointType) {
  const Error e = parseError(
      "<robot name=\"r\">\n<virtual_joint name=\"v\" type=\"rolling\" parent_frame=\"world\" "
      "child_link=\"base\"/>\n</robot>\n");
  EXPECT_EQ(e.element(), "<virtual_joint> on line 2");
}

/// The error resolving group `group` of `body` against the small tree throws.
Error resolveError(const std::string& body, const std::string& group = "g") {
  return errorNaming(
      "tree.srdf", [&] { resolve(body, group); }, body);
}

TEST(SrdfErrors, UnknownGroupListsTheGroups) {
  const Error e = resolveError(
      "<group name=\"arm\"><joint name=\"j1\"/></group>\n"
      "<group name=\"hand\"><joint name=\"j2\"/></group>\n",
      "amr");
  EXPECT_THAT(e.message(), HasSubstr("no group 'amr'"));
  EXPECT_THAT(e.hint(), HasSubstr("'arm', 'hand'"));
  // Stock files: the name of the file.
  const std::optional<Error> stock = errorOf(
      [] { resolvePlanningGroup(loadSrdf(kFetch + ".srdf"), kFetch + ".urdf", "panda_arm"); });
  ASSERT_TRUE(stock);
  EXPECT_EQ(stock->file(), kFetch + ".srdf");
  EXPECT_THAT(stock->hint(), HasSubstr("'arm_with_torso'"));
}

TEST(SrdfErrors, MembersTheUrdfLacks) {
  const Error chain = resolveError(
      "<group name=\"g\">\n<chain base_link=\"base\" tip_link=\"tool0\"/>\n</group>\n");
  EXPECT_EQ(chain.element(), "<group name=\"g\"> on line 3");
  EXPECT_THAT(chain.message(), HasSubstr("<chain> on line 4: its tip_link 'tool0'"));
  const Error link = resolveError("<group name=\"g\"><link name=\"l9\"/></group>\n");
  EXPECT_THAT(link.message(), HasSubstr("'l9' is not a link of the URDF"));
  const Error joint = resolveError("<group name=\"g\"><joint name=\"j9\"/></group>\n");
  EXPECT_THAT(joint.message(), HasSubstr("'j9' is not a joint of the URDF"));
  // Through a subgroup: the subgroup is named.
  const Error sub = resolveError(
      "<group name=\"s\"><joint name=\"j9\"/></group>\n"
      "<group name=\"g\"><group name=\"s\"/></group>\n");
  EXPECT_EQ(sub.element(), "<group name=\"s\"> on line 3");
}

TEST(SrdfErrors, GroupWithoutVariables) {
  const Error e =
      resolveError("<group name=\"g\"><joint name=\"j3\"/><link name=\"lm\"/></group>\n");
  EXPECT_EQ(e.element(), "<group name=\"g\"> on line 3");
  EXPECT_THAT(e.message(), HasSubstr("no variables"));
  EXPECT_THAT(e.message(), HasSubstr("'j3', 'jm'"));
  const Error root = resolveError("<group name=\"g\"><link name=\"base\"/></group>\n");
  EXPECT_THAT(root.message(), HasSubstr("holds no joint"));
}

TEST(SrdfErrors, VirtualJointNotAtTheRoot) {
  const SrdfModel model =
      srdf("<virtual_joint name=\"v\" type=\"fixed\" parent_frame=\"world\" child_link=\"l1\"/>\n");
  const std::optional<Error> e =
      errorOf([&] { srdfWorldFrameFromString(model, kTree, "tree.urdf"); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), "tree.srdf");
  EXPECT_EQ(e->element(), "<virtual_joint name=\"v\"> on line 3");
  EXPECT_THAT(e->message(), HasSubstr("'l1' is not the URDF's root link 'base'"));
  const SrdfWorldFrame fixed = srdfWorldFrameFromString(
      srdf("<virtual_joint name=\"v\" type=\"fixed\" parent_frame=\"map\" child_link=\"base\"/>\n"),
      kTree);
  EXPECT_EQ(fixed.frame, "map");
}

TEST(Srdf, WarningsForWhatMoveItIgnores) {
  const SrdfModel model = srdf(
      "<group name=\"g\"><joint name=\"j1\"/><passive_joint name=\"j2\"/></group>\n"
      "<group_state name=\"s\" group=\"arm\"><joint name=\"j1\" value=\"0\"/></group_state>\n");
  ASSERT_EQ(model.warnings.size(), 2u);
  EXPECT_THAT(model.warnings[0], HasSubstr("tree.srdf: <passive_joint> on line 3"));
  EXPECT_THAT(model.warnings[1], HasSubstr("its group 'arm' is not a group"));
  EXPECT_TRUE(model.passive_joints.empty());
}

}  // namespace
}  // namespace cyclik
