// The URDF geometry reader (cyclik::urdf): mesh URIs, links off the chain, bad input. The
// collision model built from what it reads: tests/collision/urdf_collision_model_test.cpp.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <system_error>
#include <tuple>
#include <variant>

#include "cyclik/kinematics/geometry.hpp"
#include "cyclik/urdf/urdf_collision.hpp"
#include "cyclik/urdf/urdf_loader.hpp"
#include "support/branched_robot.hpp"
#include "support/error_of.hpp"
#include "support/scratch_dir.hpp"

namespace cyclik {
namespace {

namespace fs = std::filesystem;
using test::branchedModel;
using test::branchedRobot;
using test::errorOf;
using test::kSource;
using test::robot;
using ::testing::AllOf;
using ::testing::HasSubstr;

/// Meshes and a ROS package to resolve, shared with the collision tests (which read them).
const std::string kDataDir = std::string(CYCLIK_TEST_DATA_DIR) + "/collision/data";

std::string resolve(const std::string& uri, const std::string& base_dir,
                    const std::vector<std::string>& package_dirs = {}) {
  return resolveResourceUri(uri, base_dir, package_dirs, kSource, "link 'l'");
}

/// what() of the Error resolving `uri` throws; checks file and element are named.
std::string resolveError(const std::string& uri, const std::string& base_dir,
                         const std::vector<std::string>& package_dirs = {}) {
  const auto e = errorOf([&] { resolve(uri, base_dir, package_dirs); });
  if (!e) {
    ADD_FAILURE() << "no error for " << uri;
    return {};
  }
  EXPECT_EQ(e->file(), kSource);
  EXPECT_EQ(e->element(), "link 'l'");
  return e->what();
}

std::string canonical(const std::string& path) { return fs::canonical(path).string(); }

// ----------------------------------------------------------------------------------------------
// Mesh URIs

TEST(ResourceUri, RelativeToTheBaseDirectory) {
  EXPECT_EQ(resolve("cube.obj", kDataDir), canonical(kDataDir + "/cube.obj"));
  EXPECT_EQ(resolve("./packages/demo_pkg/../../cube.obj", kDataDir),
            canonical(kDataDir + "/cube.obj"));
}

TEST(ResourceUri, FileScheme) {
  EXPECT_EQ(resolve("file://" + canonical(kDataDir + "/cube.obj"), kDataDir),
            canonical(kDataDir + "/cube.obj"));
  EXPECT_EQ(resolve("file://cube.obj", kDataDir), canonical(kDataDir + "/cube.obj"));
}

TEST(ResourceUri, PackageSchemeAgainstThePackageDirectories) {
  const std::string packages = kDataDir + "/packages";
  const std::string expected = canonical(packages + "/demo_pkg/meshes/cube.obj");
  EXPECT_EQ(resolve("package://demo_pkg/meshes/cube.obj", "", {packages}), expected);
  // The first directory that has the package wins; missing directories are skipped.
  EXPECT_EQ(resolve("package://demo_pkg/meshes/cube.obj", "", {kDataDir + "/nowhere", packages}),
            expected);
}

TEST(ResourceUri, PackageErrors) {
  const std::string packages = kDataDir + "/packages";
  EXPECT_THAT(resolveError("package://demo_pkg/meshes/cube.obj", kDataDir),
              HasSubstr("no package directories were given"));
  EXPECT_THAT(resolveError("package://other_pkg/meshes/cube.obj", "", {packages}),
              HasSubstr("in no package directory"));
  EXPECT_THAT(resolveError("package://demo_pkg", "", {packages}),
              HasSubstr("package://<package>/<path>"));
  // '..' out of the package directory is refused even though the file exists.
  EXPECT_THAT(resolveError("package://demo_pkg/../../cube.obj", "", {packages}),
              HasSubstr("outside the package directory"));
}

TEST(ResourceUri, RefusesFilesOutsideTheRoots) {
  const std::string package_dir = kDataDir + "/packages/demo_pkg";
  EXPECT_THAT(resolveError("../../cube.obj", package_dir), HasSubstr("outside the allowed"));
  EXPECT_THAT(resolveError("file://" + canonical(kDataDir + "/cube.obj"), package_dir),
              HasSubstr("outside the allowed"));
  // A package directory is a root too.
  EXPECT_EQ(resolve("../../cube.obj", package_dir, {kDataDir}), canonical(kDataDir + "/cube.obj"));
}

TEST(ResourceUri, RootsCompareWholePathComponents) {
  const test::ScratchDir dir("uri_test");
  const fs::path& scratch = dir.path();
  fs::create_directories(scratch / "robots");
  fs::create_directories(scratch / "robots2");
  fs::copy_file(kDataDir + "/cube.obj", scratch / "robots2" / "cube.obj");
  // robots2/cube.obj is not inside robots/ although the strings share a prefix.
  EXPECT_THAT(resolveError("../robots2/cube.obj", (scratch / "robots").string()),
              HasSubstr("outside the allowed"));
  // A symbolic link inside the root that points out of it is refused.
  std::error_code ec;
  fs::create_symlink(scratch / "robots2" / "cube.obj", scratch / "robots" / "link.obj", ec);
  if (!ec) {
    EXPECT_THAT(resolveError("link.obj", (scratch / "robots").string()),
                HasSubstr("outside the allowed"));
  }
}

TEST(ResourceUri, OtherErrors) {
  EXPECT_THAT(resolveError("http://example.com/cube.obj", kDataDir),
              HasSubstr("unsupported scheme 'http'"));
  EXPECT_THAT(resolveError("missing.stl", kDataDir), HasSubstr("mesh file not found"));
  EXPECT_THAT(resolveError("packages", kDataDir), HasSubstr("not a regular file"));
  EXPECT_THAT(resolveError("cube.obj", ""), HasSubstr("no base directory"));
  EXPECT_THAT(resolveError("", kDataDir), HasSubstr("empty"));
}

// ----------------------------------------------------------------------------------------------
// Links, frames and joints off the chain

const LinkGeometry& linkOf(const RobotGeometry& g, const std::string& name) {
  for (const LinkGeometry& l : g.links) {
    if (l.link == name) return l;
  }
  throw std::runtime_error("no link " + name);
}

TEST(UrdfGeometry, LinksFramesAndBranches) {
  const KinematicModel model = branchedModel();
  const RobotGeometry g = loadUrdfGeometryFromString(branchedRobot(), model, {}, kSource, kDataDir);
  EXPECT_EQ(g.robot, "t");
  ASSERT_EQ(g.links.size(), 7u);
  EXPECT_EQ(g.links.front().link, "base");  // parents before children
  EXPECT_EQ(linkOf(g, "l1").frame, model.frameIndex("l1"));
  EXPECT_TRUE(linkOf(g, "l1").branch.empty());
  EXPECT_EQ(linkOf(g, "l1").parent_link, "base");
  EXPECT_TRUE(linkOf(g, "tool").elements.empty());

  // The unmimicked finger joint stands at 0 (its lower limit), its mimic at -1 * 0 + 0.01.
  const LinkGeometry& a = linkOf(g, "finger_a");
  ASSERT_EQ(a.branch.size(), 1u);
  EXPECT_EQ(a.frame, model.frameIndex("l1"));
  EXPECT_EQ(a.branch[0].actuator, -1);
  EXPECT_DOUBLE_EQ(a.branch[0].value, 0.0);
  const LinkGeometry& b = linkOf(g, "finger_b");
  ASSERT_EQ(b.branch.size(), 1u);
  EXPECT_EQ(b.branch[0].actuator, -1);
  EXPECT_DOUBLE_EQ(b.branch[0].value, 0.01);

  // The follower is driven by j1 through its mimic: theta = 2 q + 0.1; the plate is rigidly
  // attached below it.
  const LinkGeometry& plate = linkOf(g, "plate");
  EXPECT_EQ(plate.frame, 0);  // the base frame
  ASSERT_EQ(plate.branch.size(), 1u);
  EXPECT_EQ(plate.branch[0].actuator, 0);
  EXPECT_DOUBLE_EQ(plate.branch[0].multiplier, 2.0);
  EXPECT_DOUBLE_EQ(plate.branch[0].offset, 0.1);
  ASSERT_EQ(plate.elements.size(), 1u);
  EXPECT_EQ(plate.elements[0].shape.type, ShapeType::kSphere);
  EXPECT_DOUBLE_EQ(plate.elements[0].shape.radius, 0.03);
}

TEST(UrdfGeometry, JointValuesSetTheBranches) {
  const KinematicModel model = branchedModel();
  UrdfGeometryOptions options;
  options.joint_values["f1"] = 0.03;
  const RobotGeometry g =
      loadUrdfGeometryFromString(branchedRobot(), model, options, kSource, kDataDir);
  EXPECT_DOUBLE_EQ(linkOf(g, "finger_a").branch[0].value, 0.03);
  EXPECT_DOUBLE_EQ(linkOf(g, "finger_b").branch[0].value, -0.03 + 0.01);

  for (const auto& [joint, value, message] :
       {std::tuple<std::string, double, std::string>{"nope", 0.0, "no such joint"},
        {"j1", 0.0, "on the chain"},
        {"f2", 0.0, "mimics 'f1'"},
        {"plate_joint", 0.0, "does not move"},
        {"f1", 0.05, "outside the joint's limits"}}) {
    UrdfGeometryOptions bad;
    bad.joint_values[joint] = value;
    const auto e = errorOf(
        [&] { loadUrdfGeometryFromString(branchedRobot(), model, bad, kSource, kDataDir); });
    ASSERT_TRUE(e) << joint;
    EXPECT_EQ(e->file(), kSource);
    EXPECT_THAT(e->element(), HasSubstr(joint));
    EXPECT_THAT(e->what(), HasSubstr(message));
  }
}

// Links above the chain's base are in the geometry too, standing still: attached to the base
// frame at their place, the base at X_WB in the root's frame W.
TEST(UrdfGeometry, LinksAboveTheBaseStandStill) {
  const std::string xml = robot(R"(
  <link name="world"><collision><geometry><box size="1 1 1"/></geometry></collision></link>
  <link name="l0"/><link name="l1"/><link name="tool"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
  <link name="side"><collision><geometry><sphere radius="0.2"/></geometry></collision></link>
  <joint name="a" type="revolute"><parent link="world"/><child link="l0"/><axis xyz="0 0 1"/>
    <origin xyz="0 0 0.5"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="b" type="fixed"><parent link="l0"/><child link="l1"/><origin xyz="0.3 0 0"/></joint>
  <joint name="s" type="fixed"><parent link="l0"/><child link="side"/><origin xyz="0 0.4 0"/></joint>
  <joint name="c" type="revolute"><parent link="l1"/><child link="tool"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
)");
  UrdfChain chain;
  chain.base_link = "l1";
  chain.tip_link = "tool";
  const KinematicModel model = loadUrdfModelFromString(xml, chain, kSource);
  UrdfGeometryOptions options;
  options.joint_values = {{"a", kPi / 2}};
  const RobotGeometry g = loadUrdfGeometryFromString(xml, model, options, kSource, kDataDir);
  ASSERT_EQ(g.links.size(), 5u);
  EXPECT_EQ(g.links[0].link, "world");
  EXPECT_EQ(g.world_link, "world");
  EXPECT_EQ(g.anchor_frame, -1);
  // B = l1 stands at Rz(a) T(0.3, 0, 0) above the root's T(0, 0, 0.5): (0, 0.3, 0.5).
  EXPECT_TRUE(g.X_WB.translation().isApprox(Vector3d(0, 0.3, 0.5), 1e-12));
  EXPECT_EQ(g.held_joints.at("a"), kPi / 2);
  for (const LinkGeometry& link : g.links) {
    if (link.link != "side" && link.link != "world") continue;
    EXPECT_EQ(link.frame, 0) << link.link;  // attached to the base frame
    EXPECT_TRUE(link.branch.empty()) << link.link;
    const Vector3d p_W = (g.X_WB * link.X_ML).translation();
    const Vector3d expected = link.link == "side" ? Vector3d(-0.4, 0, 0.5) : Vector3d::Zero();
    EXPECT_TRUE(p_W.isApprox(expected, 1e-12) || (p_W - expected).norm() < 1e-12)
        << link.link << ": " << p_W.transpose();
  }
}

// A broken <mimic> on a joint the chain does not need (its leader is not in the URDF) does not
// refuse the chain: that joint is held at its own value, and a warning says so.
TEST(UrdfGeometry, ABrokenMimicOffTheChainIsHeldAndSaid) {
  const std::string xml = robot(R"(
  <link name="base"/><link name="tool"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
  <link name="side"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="tool"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="k" type="revolute"><parent link="base"/><child link="side"/><axis xyz="0 0 1"/>
    <limit lower="0.2" upper="1" effort="1" velocity="1"/><mimic joint="missing"/></joint>
)");
  UrdfChain chain;
  chain.tip_link = "tool";
  const KinematicModel model = loadUrdfModelFromString(xml, chain, kSource);
  const RobotGeometry g = loadUrdfGeometryFromString(xml, model, {}, kSource, kDataDir);
  ASSERT_EQ(g.warnings.size(), 1u);
  EXPECT_THAT(g.warnings[0], HasSubstr("joint 'k'"));
  EXPECT_THAT(g.warnings[0], HasSubstr("'missing'"));
  EXPECT_EQ(g.held_joints.at("k"), 0.2);  // 0 moved into its limits
}

// ----------------------------------------------------------------------------------------------
// Bad input names the link, the element and the file

/// The Error loading the branched robot with finger_a's geometry replaced throws.
Error fingerError(const std::string& geometry, const UrdfGeometryOptions& options = {}) {
  const KinematicModel model = branchedModel();
  const auto e = errorOf([&] {
    loadUrdfGeometryFromString(branchedRobot(geometry), model, options, kSource, kDataDir);
  });
  if (!e) throw std::runtime_error("no error for " + geometry);
  return *e;
}

TEST(UrdfGeometryErrors, UnsupportedGeometry) {
  const Error e = fingerError("<capsule radius=\"0.1\" length=\"0.2\"/>");
  EXPECT_EQ(e.file(), kSource);
  EXPECT_EQ(e.element(), "link 'finger_a', <collision> number 1");
  EXPECT_THAT(e.what(), HasSubstr("unsupported geometry <capsule>"));
  EXPECT_THAT(e.hint(), HasSubstr("box, cylinder, sphere and mesh"));
}

TEST(UrdfGeometryErrors, MeshWithoutFilename) {
  const Error e = fingerError("<mesh/>");
  EXPECT_THAT(e.element(), HasSubstr("link 'finger_a'"));
  EXPECT_THAT(e.what(), HasSubstr("no filename"));
}

TEST(UrdfGeometryErrors, MissingMeshFile) {
  const Error e = fingerError("<mesh filename=\"meshes/missing.stl\"/>");
  EXPECT_EQ(e.file(), kSource);
  EXPECT_THAT(e.element(), HasSubstr("link 'finger_a'"));
  EXPECT_THAT(e.element(), HasSubstr("meshes/missing.stl"));
  EXPECT_THAT(e.what(), HasSubstr("mesh file not found"));
}

TEST(UrdfGeometryErrors, NonPositiveSizesAndScales) {
  EXPECT_THAT(fingerError("<box size=\"0.1 0 0.1\"/>").what(), HasSubstr("box size y 0"));
  EXPECT_THAT(fingerError("<sphere radius=\"-1\"/>").what(), HasSubstr("sphere radius -1"));
  EXPECT_THAT(fingerError("<cylinder radius=\"0.1\" length=\"0\"/>").what(),
              HasSubstr("cylinder length 0"));
  for (const char* scale : {"0 1 1", "1 0 1", "1 1 0"}) {
    const Error e =
        fingerError("<mesh filename=\"cube.obj\" scale=\"" + std::string(scale) + "\"/>");
    EXPECT_THAT(e.what(), HasSubstr("mesh scale")) << scale;
    EXPECT_THAT(e.what(), HasSubstr("is zero")) << scale;
    EXPECT_THAT(e.element(), HasSubstr("link 'finger_a'")) << scale;
  }
}

TEST(UrdfGeometryErrors, MeshOutsideTheRoots) {
  const Error e = fingerError("<mesh filename=\"../../../CMakeLists.txt\"/>");
  EXPECT_THAT(e.what(), HasSubstr("outside the allowed directories"));
  EXPECT_THAT(e.element(), HasSubstr("link 'finger_a'"));
}

TEST(UrdfGeometryErrors, VisualElementsThatUrdfdomDrops) {
  // A bad <visual> makes urdfdom skip the link's <collision> elements: reported, not ignored.
  const std::string xml = robot(R"(
  <link name="base"><visual><geometry><capsule radius="1" length="1"/></geometry></visual>
    <collision><geometry><box size="1 1 1"/></geometry></collision></link>
  <link name="tool"/>
  <joint name="j" type="revolute"><parent link="base"/><child link="tool"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
)");
  const KinematicModel model = loadUrdfModelFromString(xml, {}, kSource);
  const auto e = errorOf([&] { loadUrdfGeometryFromString(xml, model, {}, kSource, kDataDir); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->element(), "link 'base', <visual> number 1");
  EXPECT_THAT(e->what(), HasSubstr("dropped the link's <collision> elements"));
}

TEST(UrdfGeometryErrors, ModelOfAnotherUrdf) {
  UrdfChain chain;
  chain.tip_link = "tool";
  const KinematicModel other = loadUrdfModelFromString(
      robot(R"(<link name="base"/><link name="other_link"/><link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="other_link"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="fixed"><parent link="other_link"/><child link="tool"/></joint>)"),
      chain, "other.urdf");
  const auto e =
      errorOf([&] { loadUrdfGeometryFromString(branchedRobot(), other, {}, kSource, kDataDir); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->element(), "link 'other_link'");
  EXPECT_THAT(e->what(), HasSubstr("not a link of robot 't'"));
}

TEST(UrdfGeometryErrors, MalformedUrdfIsDiagnosedByTheLoader) {
  const KinematicModel model = branchedModel();
  const auto e = errorOf(
      [&] { loadUrdfGeometryFromString("<robot name=\"t\"><link", model, {}, kSource, kDataDir); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), kSource);
  EXPECT_THAT(e->what(), HasSubstr("XML"));
  const auto missing = errorOf([&] { loadUrdfGeometry(kDataDir + "/nope.urdf", model); });
  ASSERT_TRUE(missing);
  EXPECT_THAT(missing->what(), HasSubstr("cannot open"));
}

// ----------------------------------------------------------------------------------------------
// Inputs that hung or misled (issue 11)

/// base -j1-> l1 -tool_joint-> tool, and `extra` joints and links.
std::string smallRobot(const std::string& extra) {
  return robot(R"(
  <link name="base"/><link name="l1"/><link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="l1"/><child link="tool"/></joint>
)" + extra);
}

/// The Error loading the geometry of `xml` for the chain base -> tool of smallRobot() throws.
std::optional<Error> smallRobotError(const std::string& xml) {
  const KinematicModel model = loadUrdfModelFromString(smallRobot(""), {"base", "tool"}, kSource);
  return errorOf([&] { loadUrdfGeometryFromString(xml, model, {}, kSource, kDataDir); });
}

TEST(UrdfGeometryErrors, SelfParentedJointIsRefused) {
  // urdfdom accepts it; the traversal used to loop, growing memory, though the tip is valid.
  // "a_loop" sorts before "j1": urdfdom keeps j1 as l1's parent joint.
  const auto e = smallRobotError(smallRobot(
      R"(<joint name="a_loop" type="fixed"><parent link="l1"/><child link="l1"/></joint>)"));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), kSource);
  EXPECT_EQ(e->element(), "joint 'a_loop'");
  EXPECT_THAT(e->what(), HasSubstr("parent and child are the same link 'l1'"));
}

TEST(UrdfGeometryErrors, CycleBesideTheRootIsRefused) {
  const auto e = smallRobotError(smallRobot(R"(<link name="x"/><link name="y"/>
  <joint name="xy" type="fixed"><parent link="x"/><child link="y"/></joint>
  <joint name="yx" type="fixed"><parent link="y"/><child link="x"/></joint>)"));
  ASSERT_TRUE(e);
  EXPECT_THAT(e->what(), AllOf(HasSubstr(kSource), HasSubstr("form a cycle"), HasSubstr("'xy'"),
                               HasSubstr("'yx'")));
}

TEST(UrdfGeometryErrors, DeepNestingIsRefused) {
  std::string deep;
  for (int i = 0; i < 5000; ++i) deep += "<x>";
  const auto e = smallRobotError(smallRobot(deep));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), kSource);
  EXPECT_THAT(e->what(), AllOf(HasSubstr("<x> on line 7"), HasSubstr("more than 1000")));
}

TEST(UrdfGeometryErrors, OverflowingMimicOffTheChainIsRefused) {
  // f2 = 1e200 f1 = 1e400 j1: FK of the branch used to be NaN.
  const auto e = smallRobotError(smallRobot(R"(<link name="a"/><link name="b"/>
  <joint name="f1" type="revolute"><parent link="base"/><child link="a"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j1" multiplier="1e200"/></joint>
  <joint name="f2" type="revolute"><parent link="a"/><child link="b"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="f1" multiplier="1e200"/></joint>)"));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->element(), "joint 'f2'");
  EXPECT_THAT(e->what(), AllOf(HasSubstr("'f1'"), HasSubstr("'j1'"), HasSubstr("not finite")));
}

TEST(UrdfGeometry, HugeAxisOffTheChainIsADirection) {
  const std::string xml = smallRobot(R"(<link name="a"/>
  <joint name="f1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 1e200 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>)");
  const KinematicModel model = loadUrdfModelFromString(xml, {"base", "tool"}, kSource);
  const RobotGeometry g = loadUrdfGeometryFromString(xml, model, {}, kSource, kDataDir);
  const LinkGeometry& a = linkOf(g, "a");
  ASSERT_EQ(a.branch.size(), 1u);
  const auto* motion = std::get_if<RevoluteMotion>(&a.branch[0].motion);
  ASSERT_NE(motion, nullptr);
  EXPECT_EQ(motion->axis, Vector3d::UnitY());
}

}  // namespace
}  // namespace cyclik
