// MoveIt's files: PlanningScene YAML into a CollisionWorld (primitives, poses, meshes, the
// scene's matrix, refusals) and SRDF disable_collisions into the allowed-collision matrix, on
// the MotionBenchMaker Panda (models/third_party/mbm_panda).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "cyclik/collision/collision.hpp"
#include "cyclik/collision/collision_data.hpp"
#include "cyclik/collision/collision_model.hpp"
#include "cyclik/collision/moveit_scene.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "support.hpp"
#include "support/scratch_dir.hpp"

namespace cyclik {
namespace {

using test::errorOf;
using ::testing::HasSubstr;

const std::string kMbmDir = test::kRobotsDir + "/mbm_panda";

struct MbmPanda {
  KinematicModel kinematics;
  CollisionModel model;
};

/// The MBM Panda, chain panda_link0 -> panda_hand (the SRDF's arm ends at panda_link8, to which
/// panda_hand is rigidly attached).
const MbmPanda& mbmPanda() {
  static const MbmPanda* const panda = [] {
    UrdfChain chain;
    chain.base_link = "panda_link0";
    chain.tip_link = "panda_hand";
    KinematicModel kinematics = loadUrdfModel(kMbmDir + "/panda.urdf", chain);
    CollisionModel model = loadCollisionModel(kMbmDir + "/panda.urdf", kinematics);
    return new MbmPanda{std::move(kinematics), std::move(model)};
  }();
  return *panda;
}

/// A scene of one object with one primitive.
std::string oneObject(const std::string& id, const std::string& primitive,
                      const std::string& pose) {
  return "world:\n  collision_objects:\n    - id: " + id + "\n      primitives:\n        - " +
         primitive + "\n      primitive_poses:\n        - " + pose + "\n";
}

const std::string kIdentityPose = "{position: [0, 0, 0], orientation: [0, 0, 0, 1]}";

TEST(MoveItScene, ReadsEveryPrimitiveTypeInMoveItsConventions) {
  const std::string text = R"(name: three
world:
  collision_objects:
    - primitive_poses:
        - orientation: [0, 0, 0.7071067811865476, 0.7071067811865476]
          position: [1, 2, 3]
      primitives:
        - dimensions: [0.1, 0.2, 0.3]
          type: box
      id: crate
    - id: ball
      primitives: [{type: 2, dimensions: [0.05]}]
      primitive_poses: [{position: {x: 0.5, z: -1, y: 0.25}}]
    - id: can
      primitives: [{type: CYLINDER, dimensions: [0.14, 0.03]}]
      primitive_poses: [{position: [0, 0, 0], orientation: {w: 1, x: 0, y: 0, z: 0}}]
)";
  const MoveItScene scene = parseMoveItScene(text, {}, "three.yaml");
  EXPECT_EQ(scene.name, "three");
  EXPECT_EQ(scene.world.source(), "three.yaml");
  ASSERT_EQ(scene.world.size(), 3);
  const Obstacle& crate = scene.world.obstacle(0);
  EXPECT_EQ(crate.name, "crate");
  EXPECT_EQ(crate.shape.type, ShapeType::kBox);
  EXPECT_EQ(crate.shape.size, Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(crate.X_BO.translation(), Vector3d(1, 2, 3));
  // [x, y, z, w] = a quarter turn about z: x goes to y.
  EXPECT_TRUE((crate.X_BO.linear() * Vector3d::UnitX()).isApprox(Vector3d::UnitY(), 1e-12));
  const Obstacle& ball = scene.world.obstacle(1);
  EXPECT_EQ(ball.shape.type, ShapeType::kSphere);
  EXPECT_EQ(ball.shape.radius, 0.05);
  EXPECT_EQ(ball.X_BO.translation(), Vector3d(0.5, 0.25, -1));
  EXPECT_TRUE(ball.X_BO.linear().isIdentity());
  const Obstacle& can = scene.world.obstacle(2);
  EXPECT_EQ(can.shape.type, ShapeType::kCylinder);
  EXPECT_EQ(can.shape.length, 0.14);  // dimensions [height, radius]
  EXPECT_EQ(can.shape.radius, 0.03);
}

TEST(MoveItScene, ComposesTheObjectPoseAndNamesSeveralPrimitives) {
  const std::string text = R"(world:
  collision_objects:
    - id: shelf
      pose: {position: [1, 0, 0], orientation: [0, 0, 1, 0]}
      primitives:
        - {type: box, dimensions: [1, 1, 0.02]}
        - {type: box, dimensions: [1, 1, 0.02]}
        - {type: sphere, dimensions: [0.1]}
      primitive_poses:
        - {position: [0, 0, 0]}
        - {position: [0, 0, 0.5]}
        - {position: [0.2, 0, 0]}
)";
  const MoveItScene scene = parseMoveItScene(text);
  ASSERT_EQ(scene.world.size(), 3);
  EXPECT_EQ(scene.world.obstacle(0).name, "shelf");
  EXPECT_EQ(scene.world.obstacle(1).name, "shelf/1");
  EXPECT_EQ(scene.world.obstacle(2).name, "shelf/2");
  EXPECT_TRUE(scene.world.obstacle(1).X_BO.translation().isApprox(Vector3d(1, 0, 0.5), 1e-12));
  // The object is turned half about z: its primitive at +0.2 x lands at 1 - 0.2.
  EXPECT_TRUE(scene.world.obstacle(2).X_BO.translation().isApprox(Vector3d(0.8, 0, 0), 1e-12));
}

/// The hand's position and a configuration with the hand elsewhere.
struct HandPoses {
  VectorXd q_at, q_away;
  Vector3d p_hand;
};

HandPoses handPoses() {
  const KinematicModel& model = mbmPanda().kinematics;
  HandPoses h;
  h.q_at = VectorXd::Zero(model.nq());
  h.q_at << 0, -0.785, 0, -2.356, 0, 1.571, 0.785;  // MBM's start configuration
  h.q_away = h.q_at;
  h.q_away[0] = 1.5;  // the whole arm turned by 86 degrees about the base
  KinematicData data(model);
  forwardKinematics(model, data, h.q_at);
  h.p_hand = data.X_BE.translation();  // the tip is panda_hand
  return h;
}

std::string at(const Vector3d& p, const std::string& quaternion) {
  return "{position: [" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " +
         std::to_string(p.z()) + "], orientation: " + quaternion + "}";
}

bool worldCollision(const CollisionWorld& world, const VectorXd& q) {
  CollisionData data(mbmPanda().model, world);
  CollisionScope scope;
  scope.self = false;
  return isInCollision(mbmPanda().model, data, q, scope);
}

TEST(MoveItScene, ABoxAtTheHandCollidesThereAndNotElsewhere) {
  const HandPoses h = handPoses();
  const MoveItScene scene = parseMoveItScene(
      oneObject("cube", "{type: box, dimensions: [0.03, 0.03, 0.03]}", at(h.p_hand, "[0, 0, 0, 1]")));
  EXPECT_TRUE(worldCollision(scene.world, h.q_at));
  EXPECT_FALSE(worldCollision(scene.world, h.q_away));
}

TEST(MoveItScene, QuaternionOrderIsXyzw) {
  // A thin bar, 1 m along its x axis, 0.4 m beside the hand in y: turned a quarter about z by
  // [x, y, z, w] = [0, 0, s, s] it lies along y through the hand; read as [w, x, y, z] the same
  // numbers would turn it a half about (0, 1, 1) / sqrt 2, along -x, clear of the arm.
  const HandPoses h = handPoses();
  const double s = std::sqrt(0.5);
  const Vector3d centre = h.p_hand + Vector3d(0, 0.4, 0);
  const MoveItScene scene = parseMoveItScene(oneObject(
      "bar", "{type: box, dimensions: [1.0, 0.02, 0.02]}",
      at(centre, "[0, 0, " + std::to_string(s) + ", " + std::to_string(s) + "]")));
  EXPECT_TRUE(worldCollision(scene.world, h.q_at));

  Isometry3d wrong = Isometry3d::Identity();
  wrong.translation() = centre;
  wrong.linear() = Eigen::Quaterniond(0, 0, s, s).normalized().toRotationMatrix();
  CollisionWorld misread;
  misread.addBox("bar", {1.0, 0.02, 0.02}, wrong);
  EXPECT_FALSE(worldCollision(misread, h.q_at)) << "the test would not tell the two orders apart";
}

TEST(MoveItScene, WritesInlineMeshesAsStlFiles) {
  const std::string text = R"(world:
  collision_objects:
    - id: wedge
      meshes:
        - vertices: [[0, 0, 0], [1, 0, 0], [0, 1, 0], {x: 0, y: 0, z: 1}]
          triangles:
            - vertex_indices: [0, 2, 1]
            - vertex_indices: [0, 1, 3]
            - vertex_indices: [0, 3, 2]
            - {vertex_indices: [1, 2, 3]}
      mesh_poses: [{position: [2, 0, 0]}]
      primitives: [{type: sphere, dimensions: [0.1]}]
      primitive_poses: [{position: [0, 0, 0]}]
)";
  const test::ScratchDir dir("moveit_mesh");
  MoveItSceneOptions options;
  options.mesh_dir = dir.path().string();
  const MoveItScene scene = parseMoveItScene(text, options, "wedge.yaml");
  ASSERT_EQ(scene.world.size(), 2);
  const Obstacle& mesh = scene.world.obstacle(1);
  EXPECT_EQ(mesh.name, "wedge/1");
  EXPECT_EQ(mesh.shape.type, ShapeType::kMesh);
  EXPECT_EQ(std::filesystem::path(mesh.shape.mesh_path).parent_path(), dir.path());
  EXPECT_EQ(std::filesystem::file_size(mesh.shape.mesh_path), 84u + 4u * 50u);
  EXPECT_EQ(mesh.X_BO.translation(), Vector3d(2, 0, 0));

  const auto error = errorOf([&] { parseMoveItScene(text, {}, "wedge.yaml"); });
  ASSERT_TRUE(error);
  EXPECT_EQ(error->file(), "wedge.yaml");
  EXPECT_THAT(error->element(), HasSubstr("'wedge'"));
  EXPECT_THAT(error->message(), HasSubstr("mesh directory"));
}

TEST(MoveItScene, ReturnsTheScenesMatrixAndRobotState) {
  const std::string text = R"(robot_state:
  joint_state: {name: [a, b], position: [0.5, -1]}
allowed_collision_matrix:
  entry_names: [panda_hand, panda_link0, panda_leftfinger]
  entry_values:
    - [false, false, true]
    - [false, false, false]
    - [true, false, false]
world: {collision_objects: []}
)";
  const MoveItScene scene = parseMoveItScene(text);
  EXPECT_TRUE(scene.world.empty());
  EXPECT_EQ(scene.joint_names, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(scene.joint_positions, (std::vector<double>{0.5, -1}));
  using Pairs = std::vector<std::pair<std::string, std::string>>;
  EXPECT_EQ(scene.allowed_pairs, (Pairs{{"panda_hand", "panda_leftfinger"}}));

  const AllowedCollisionMatrix& base = mbmPanda().model.allowedCollisions();
  Pairs skipped;
  const AllowedCollisionMatrix acm =
      allowCollisions(base, {{"panda_link0", "panda_link7"}, {"panda_link8", "panda_hand"}},
                      &skipped);
  EXPECT_FALSE(base.allowed(base.find("panda_link0"), base.find("panda_link7")));
  EXPECT_EQ(acm.reason(acm.find("panda_link0"), acm.find("panda_link7")), AllowedReason::kUser);
  EXPECT_EQ(skipped, (Pairs{{"panda_link8", "panda_hand"}}));  // panda_link8 has no geometry
}

struct BadScene {
  const char* name;
  std::string text;
  const char* element;  // what the error's element names
  const char* message;  // part of its message
};

class MoveItSceneBad : public ::testing::TestWithParam<BadScene> {};

TEST_P(MoveItSceneBad, IsRefusedNamingFileObjectAndLine) {
  const BadScene& bad = GetParam();
  const auto error = errorOf([&] { parseMoveItScene(bad.text, {}, "bad.yaml"); });
  ASSERT_TRUE(error) << bad.name;
  EXPECT_EQ(error->file(), "bad.yaml");
  EXPECT_THAT(error->element(), HasSubstr(bad.element));
  EXPECT_THAT(error->element(), HasSubstr("line "));
  EXPECT_THAT(error->message(), HasSubstr(bad.message));
}

const std::string kBox = "{type: box, dimensions: [1, 1, 1]}";

INSTANTIATE_TEST_SUITE_P(
    Inputs, MoveItSceneBad,
    ::testing::Values(
        BadScene{"missing_dimensions", oneObject("t", "{type: box}", kIdentityPose),
                 "collision object 't'", "'dimensions' is missing"},
        BadScene{"missing_position", oneObject("t", kBox, "{orientation: [0, 0, 0, 1]}"),
                 "collision object 't'", "'position' is missing"},
        BadScene{"missing_id", "world:\n  collision_objects:\n    - primitives: []\n",
                 "world.collision_objects[0]", "'id' is missing"},
        BadScene{"dimension_not_a_number",
                 oneObject("t", "{type: box, dimensions: [1, wide, 1]}", kIdentityPose),
                 "collision object 't'", "is not a number: 'wide'"},
        BadScene{"position_not_a_list", oneObject("t", kBox, "{position: 3}"),
                 "collision object 't'", "position is not a list"},
        BadScene{"box_with_two_dimensions",
                 oneObject("t", "{type: box, dimensions: [1, 1]}", kIdentityPose),
                 "collision object 't'", "has 2 numbers, not 3"},
        BadScene{"cone", oneObject("t", "{type: cone, dimensions: [1, 1]}", kIdentityPose),
                 "collision object 't'", "'cone' is not supported"},
        BadScene{"negative_size",
                 oneObject("t", "{type: sphere, dimensions: [-1]}", kIdentityPose),
                 "collision object 't'", "radius"},
        BadScene{"quaternion_not_unit",
                 oneObject("t", kBox, "{position: [0, 0, 0], orientation: [0, 0, 0, 2]}"),
                 "collision object 't'", "not a unit quaternion"},
        BadScene{"quaternion_zero",
                 oneObject("t", kBox, "{position: [0, 0, 0], orientation: [0, 0, 0, 0]}"),
                 "collision object 't'", "not a unit quaternion"},
        BadScene{"quaternion_of_three",
                 oneObject("t", kBox, "{position: [0, 0, 0], orientation: [0, 0, 1]}"),
                 "collision object 't'", "has 3 numbers, not 4"},
        BadScene{"poses_count",
                 "world:\n  collision_objects:\n    - id: t\n      primitives: [" + kBox +
                     "]\n      primitive_poses: []\n",
                 "collision object 't'", "1 primitives but 0 primitive_poses"},
        BadScene{"remove",
                 "world:\n  collision_objects:\n    - id: t\n      operation: 1\n",
                 "collision object 't'", "operation REMOVE is not supported"},
        BadScene{"planes",
                 "world:\n  collision_objects:\n    - id: t\n      planes: [{coef: [0, 0, 1, 0]}]\n",
                 "collision object 't'", "planes are not supported"},
        BadScene{"other_frame",
                 "world:\n  collision_objects:\n    - id: t\n      header: {frame_id: camera}\n",
                 "collision object 't'", "frame 'camera'"},
        BadScene{"duplicate_id",
                 oneObject("t", kBox, kIdentityPose) +
                     "    - id: t\n      primitives: [" + kBox + "]\n      primitive_poses: [" +
                     kIdentityPose + "]\n",
                 "collision object 't'", "second obstacle named 't'"},
        BadScene{"attached",
                 "robot_state:\n  attached_collision_objects:\n    - link_name: panda_hand\n"
                 "world: {collision_objects: []}\n",
                 "line 3", "attached_collision_objects are not supported"},
        BadScene{"octomap",
                 "world:\n  collision_objects: []\n  octomap:\n    octomap: {data: [1, 2]}\n",
                 "line 4", "octomaps are not supported"},
        BadScene{"no_world", "name: x\n", "line 1", "'world' is missing"},
        BadScene{"world_not_a_map", "world: 3\n", "line 1", "world is not a map"},
        BadScene{"primitives_not_a_list",
                 "world:\n  collision_objects:\n    - {id: t, primitives: 5, primitive_poses: 5}\n",
                 "collision object 't'", "primitives is not a list"},
        BadScene{"object_not_a_map", "world:\n  collision_objects: [7]\n",
                 "world.collision_objects[0]", "not a map"},
        BadScene{"syntax", "world: [\n", "line ", "not valid YAML"},
        // Half-read files: yaml-cpp keeps the first of two keys and reads one document.
        BadScene{"two_worlds",
                 "world:\n  collision_objects: []\nworld:\n  collision_objects: [{id: t}]\n",
                 "the top level (line 3", "the key 'world' is given twice (first at line 1)"},
        BadScene{"two_ids", "world:\n  collision_objects:\n    - id: t\n      id: u\n",
                 "world.collision_objects[0] (line 4", "the key 'id' is given twice"},
        BadScene{"two_documents", oneObject("t", kBox, kIdentityPose) + "---\n" +
                                      oneObject("u", kBox, kIdentityPose),
                 "line 8", "the file holds a second YAML document"},
        BadScene{"key_not_a_scalar", "? [a, b]\n: 1\nworld: {collision_objects: []}\n",
                 "the top level (line 1", "a key is a list or a map"},
        BadScene{"alias",
                 "world:\n  collision_objects:\n    - id: a\n      primitives: &p [" + kBox +
                     "]\n      primitive_poses: [" + kIdentityPose + "]\n    - id: b\n"
                     "      primitives: *p\n      primitive_poses: [" + kIdentityPose + "]\n",
                 "world.collision_objects[1].primitives (line 7",
                 "the alias '*p' is not read: YAML aliases are refused"},
        BadScene{"too_deep", "world: " + std::string(100, '[') + std::string(100, ']') + "\n",
                 "world[0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0]"
                 "[0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0]"
                 "[0][0][0][0][0][0][0][0][0][0] (line 1, column 71)",
                 "the YAML nests deeper than 64 lists and maps"},
        // Silent acceptances.
        BadScene{"header_scalar", "world:\n  collision_objects:\n    - id: t\n      header: 5\n",
                 "collision object 't' (line 4", "header is not a map"},
        BadScene{"robot_state_scalar", "robot_state: 5\nworld: {collision_objects: []}\n",
                 "line 1", "robot_state is not a map"},
        BadScene{"entry_names_twice",
                 "world: {collision_objects: []}\nallowed_collision_matrix:\n"
                 "  entry_names: [a, a]\n  entry_values: [[false, false], [false, false]]\n",
                 "allowed_collision_matrix (line 3", "entry_names[1] names 'a' again (entry_names[0])"},
        BadScene{"binary_id", "world:\n  collision_objects:\n    - id: !!binary dA==\n",
                 "world.collision_objects[0] (line 3", "id is a !!binary scalar, not text"},
        BadScene{"id_not_utf8", "world:\n  collision_objects:\n    - id: t\xff\n",
                 "world.collision_objects[0] (line 3", "id \"t<FF>\" is not valid UTF-8"}),
    [](const ::testing::TestParamInfo<BadScene>& param) { return std::string(param.param.name); });

// One anchored list of 1,000 boxes aliased by 1,000 objects (69 kB): a million obstacles, each
// with its own FCL geometry, were made of it. No file MoveIt writes holds an alias.
TEST(MoveItScene, AliasesAreRefusedBeforeTheyAreExpanded) {
  std::string boxes;
  for (int k = 0; k < 1000; ++k) boxes += (k == 0 ? "" : ", ") + kBox;
  std::string poses;
  for (int k = 0; k < 1000; ++k) poses += (k == 0 ? "" : ", ") + kIdentityPose;
  std::string text = "world:\n  collision_objects:\n    - id: o0\n      primitives: &b [" + boxes +
                     "]\n      primitive_poses: &p [" + poses + "]\n";
  for (int k = 1; k < 1000; ++k) {
    text += "    - {id: o" + std::to_string(k) + ", primitives: *b, primitive_poses: *p}\n";
  }
  const auto error = errorOf([&] { parseMoveItScene(text, {}, "bomb.yaml"); });
  ASSERT_TRUE(error);
  EXPECT_EQ(error->file(), "bomb.yaml");
  EXPECT_THAT(error->element(), HasSubstr("world.collision_objects[1].primitives (line 6"));
  EXPECT_THAT(error->message(), HasSubstr("the alias '*b' is not read"));
  // The same list written out in full is read: 1,000 obstacles of one object.
  const std::string full = "world:\n  collision_objects:\n    - id: o0\n      primitives: [" +
                           boxes + "]\n      primitive_poses: [" + poses + "]\n";
  EXPECT_EQ(parseMoveItScene(full, {}, "full.yaml").world.size(), 1000);
}

TEST(MoveItScene, AMeshOfOnlyZeroAreaTrianglesIsRefused) {
  const auto scene = [](const std::string& triangles) {
    return "world:\n  collision_objects:\n    - id: line\n      meshes:\n"
           "        - vertices: [[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]]\n"
           "          triangles: " +
           triangles + "\n      mesh_poses: [{position: [0, 0, 0]}]\n";
  };
  const test::ScratchDir dir("moveit_flat_mesh");
  MoveItSceneOptions options;
  options.mesh_dir = dir.path().string();
  // Three points on a line, and a triangle that repeats a vertex: it can never collide.
  const auto error =
      errorOf([&] { parseMoveItScene(scene("[[0, 1, 2], [0, 0, 3]]"), options, "flat.yaml"); });
  ASSERT_TRUE(error);
  EXPECT_EQ(error->file(), "flat.yaml");
  EXPECT_THAT(error->element(), HasSubstr("collision object 'line' (line 5"));
  EXPECT_THAT(error->message(),
              HasSubstr("meshes[0] has no triangle of non-zero area (2 degenerate)"));
  // One triangle with an area among them: read.
  EXPECT_EQ(parseMoveItScene(scene("[[0, 1, 2], [0, 1, 3]]"), options, "ok.yaml").world.size(), 1);
}

TEST(MoveItScene, LoadErrorsNameTheFile) {
  const test::ScratchDir dir("moveit_scene");
  const std::string path = dir.write("scene.yaml", oneObject("t", "{type: box}", kIdentityPose));
  const auto error = errorOf([&] { loadMoveItScene(path); });
  ASSERT_TRUE(error);
  EXPECT_EQ(error->file(), path);
  EXPECT_THAT(error->element(), HasSubstr("collision object 't' (line 5"));
}

TEST(Srdf, DisableCollisionsPairsEndUpAllowed) {
  const CollisionModel& model = mbmPanda().model;
  std::vector<std::pair<std::string, std::string>> skipped;
  const AllowedCollisionMatrix acm =
      loadSrdfAllowedCollisions(model, kMbmDir + "/panda.srdf", &skipped);
  EXPECT_TRUE(skipped.empty());
  const auto reason = [&](const char* a, const char* b) {
    return acm.reason(acm.find(a), acm.find(b));
  };
  EXPECT_EQ(reason("panda_link0", "panda_link2"), AllowedReason::kNever);
  EXPECT_EQ(reason("panda_link4", "panda_link7"), AllowedReason::kNever);
  EXPECT_EQ(reason("panda_leftfinger", "panda_rightfinger"), AllowedReason::kUser);  // Default
  EXPECT_TRUE(acm.allowed(acm.find("panda_link0"), acm.find("panda_link1")));
  EXPECT_FALSE(acm.allowed(acm.find("panda_link0"), acm.find("panda_link5")));
  EXPECT_FALSE(acm.allowed(acm.find("panda_link1"), acm.find("panda_hand")));
  // Every one of the file's 34 pairs, and nothing else beyond the adjacency the model had.
  int srdf_only = 0;
  const AllowedCollisionMatrix& adjacent = model.allowedCollisions();
  for (int a = 0; a < acm.size(); ++a) {
    for (int b = a + 1; b < acm.size(); ++b) {
      if (adjacent.allowed(a, b)) {
        EXPECT_TRUE(acm.allowed(a, b));
      }
      srdf_only += acm.allowed(a, b) && !adjacent.allowed(a, b);
    }
  }
  EXPECT_EQ(acm.count(), 34);
  EXPECT_GT(srdf_only, 20);
}

std::string srdf(const std::string& body, const std::string& robot = "panda") {
  return "<?xml version=\"1.0\"?>\n<robot name=\"" + robot + "\">\n" + body + "</robot>\n";
}

TEST(Srdf, LinksWithoutGeometryAreSkippedAndNamed) {
  std::vector<std::pair<std::string, std::string>> skipped;
  const AllowedCollisionMatrix acm = parseSrdfAllowedCollisions(
      mbmPanda().model,
      srdf("  <disable_collisions link1=\"panda_link8\" link2=\"panda_link0\" reason=\"Never\"/>\n"),
      "x.srdf", &skipped);
  EXPECT_EQ(acm, mbmPanda().model.allowedCollisions());
  ASSERT_EQ(skipped.size(), 1u);
  EXPECT_EQ(skipped[0].first, "panda_link8");
}

TEST(Srdf, BadInputIsRefusedNamingFileAndLine) {
  const CollisionModel& model = mbmPanda().model;
  const auto error = [&](const std::string& text) {
    return errorOf([&] { parseSrdfAllowedCollisions(model, text, "bad.srdf"); });
  };
  const auto missing = error(srdf("  <disable_collisions link1=\"panda_link0\"/>\n"));
  ASSERT_TRUE(missing);
  EXPECT_THAT(missing->message(), HasSubstr("link2 is missing"));
  const auto self = error(srdf("  <disable_collisions link1=\"panda_hand\" link2=\"panda_hand\"/>\n"));
  ASSERT_TRUE(self);
  EXPECT_THAT(self->message(), HasSubstr("paired with itself"));
  EXPECT_THAT(self->element(), HasSubstr("on line 3"));
  const auto robot = error(srdf("", "ur5"));
  ASSERT_TRUE(robot);
  EXPECT_THAT(robot->message(), HasSubstr("'ur5'"));
  const auto xml = error("<robot name=\"panda\">\n<disable_collisions\n");
  ASSERT_TRUE(xml);
  EXPECT_THAT(xml->message(), HasSubstr("XML syntax error"));
  const auto no_link2 = error(srdf("\n  <disable_collisions link1=\"panda_link0\"/>\n"));
  ASSERT_TRUE(no_link2);
  EXPECT_EQ(no_link2->element(), "<disable_collisions> on line 4");
  const auto file = errorOf([&] { loadSrdfAllowedCollisions(model, "/nonexistent/x.srdf"); });
  ASSERT_TRUE(file);
  EXPECT_EQ(file->file(), "/nonexistent/x.srdf");
}

TEST(Srdf, PairsNamingLinksTheModelLacksAreSkippedWithOneWarning) {
  const CollisionModel& model = mbmPanda().model;
  const std::string text =
      srdf("  <disable_collisions link1=\"panda_link0\" link2=\"gripper\"/>\n"
           "  <disable_collisions link1=\"camera\" link2=\"gripper\" reason=\"Never\"/>\n"
           "  <disable_collisions link1=\"panda_link0\" link2=\"panda_link5\"/>\n");
  std::vector<std::string> warnings;
  const AllowedCollisionMatrix acm =
      parseSrdfAllowedCollisions(model, text, "x.srdf", nullptr, &warnings);
  EXPECT_TRUE(acm.allowed(acm.find("panda_link0"), acm.find("panda_link5")));
  EXPECT_EQ(acm.count(), model.allowedCollisions().count() + 1);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0],
            "x.srdf: 2 of 3 disable_collisions pairs name 2 links the URDF lacks, skipped: "
            "camera, gripper");

  // Strict: the first such pair is refused, naming its element and line.
  SrdfCollisionOptions strict;
  strict.strict = true;
  const auto error =
      errorOf([&] { parseSrdfAllowedCollisions(model, text, "x.srdf", nullptr, nullptr, strict); });
  ASSERT_TRUE(error);
  EXPECT_EQ(error->file(), "x.srdf");
  EXPECT_EQ(error->element(),
            "<disable_collisions link1=\"panda_link0\" link2=\"gripper\"> on line 3");
  EXPECT_THAT(error->message(), HasSubstr("'gripper' is not a link of the robot 'panda'"));
}

/// The collision model of a stock MBM robot from its URDF root (every link at or below it).
CollisionModel stockModel(const std::string& dir, const std::string& robot,
                          const std::string& root, const std::string& tip) {
  UrdfChain chain;
  chain.base_link = root;
  chain.tip_link = tip;
  const std::string urdf = test::kRobotsDir + "/" + dir + "/" + robot + ".urdf";
  UrdfGeometryOptions options;
  options.package_dirs = {test::kRobotsDir + "/" + dir};
  return loadCollisionModel(urdf, loadUrdfModel(urdf, chain), options);
}

TEST(Srdf, StockFetchAndBaxterLoadWithTheWarningMoveItGives) {
  const CollisionModel fetch = stockModel("mbm_fetch", "fetch", "base_link", "gripper_link");
  const std::string fetch_srdf = test::kRobotsDir + "/mbm_fetch/fetch.srdf";
  std::vector<std::string> warnings;
  std::vector<std::pair<std::string, std::string>> skipped;
  const AllowedCollisionMatrix acm =
      loadSrdfAllowedCollisions(fetch, fetch_srdf, &skipped, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], fetch_srdf +
                             ": 87 of 162 disable_collisions pairs name 7 links the URDF lacks, "
                             "skipped: bellows_link2, estop_link, l_wheel_link, laser_link, "
                             "r_wheel_link, torso_lift_link_collision_3, "
                             "torso_link_link_collision_2");
  EXPECT_GT(acm.count(), fetch.allowedCollisions().count());
  EXPECT_TRUE(acm.allowed(acm.find("base_link"), acm.find("torso_lift_link")));
  SrdfCollisionOptions strict;
  strict.strict = true;
  const auto error = errorOf(
      [&] { loadSrdfAllowedCollisions(fetch, fetch_srdf, nullptr, nullptr, strict); });
  ASSERT_TRUE(error);
  EXPECT_EQ(error->file(), fetch_srdf);
  EXPECT_THAT(error->element(), HasSubstr("<disable_collisions link1="));
  EXPECT_THAT(error->element(), HasSubstr("on line "));

  const CollisionModel baxter = stockModel("mbm_baxter", "baxter", "base", "left_gripper");
  warnings.clear();
  loadSrdfAllowedCollisions(baxter, test::kRobotsDir + "/mbm_baxter/baxter.srdf", nullptr,
                            &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr(": 112 of 450 disable_collisions pairs name 8 links"));
  EXPECT_THAT(warnings[0], HasSubstr("collision_head_link, left_hand_accelerometer"));
}

}  // namespace
}  // namespace cyclik
