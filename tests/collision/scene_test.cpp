// Scene files: reading the documented format, round trips, malformed files.

#include <fcl/geometry/collision_geometry.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <string>
#include <tuple>

#include "cyclik/collision/collision_world.hpp"
#include "support.hpp"
#include "support/scratch_dir.hpp"

namespace cyclik {
namespace {

namespace fs = std::filesystem;
using test::errorOf;
using test::kDataDir;
using ::testing::HasSubstr;
using ::testing::Not;

SceneOptions packages() {
  SceneOptions options;
  options.package_dirs = {kDataDir + "/packages"};
  return options;
}

void expectSameWorld(const CollisionWorld& a, const CollisionWorld& b) {
  ASSERT_EQ(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) {
    const Obstacle& x = a.obstacle(i);
    const Obstacle& y = b.obstacle(i);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.shape.type, y.shape.type) << x.name;
    EXPECT_EQ(x.shape.size, y.shape.size) << x.name;
    EXPECT_EQ(x.shape.radius, y.shape.radius) << x.name;
    EXPECT_EQ(x.shape.length, y.shape.length) << x.name;
    EXPECT_EQ(x.shape.mesh_uri, y.shape.mesh_uri) << x.name;
    EXPECT_EQ(x.shape.mesh_path, y.shape.mesh_path) << x.name;
    EXPECT_EQ(x.shape.scale, y.shape.scale) << x.name;
    EXPECT_EQ(x.X_BO.translation(), y.X_BO.translation()) << x.name;  // shortest round trip
    EXPECT_LT((x.X_BO.linear() - y.X_BO.linear()).cwiseAbs().maxCoeff(), 1e-15) << x.name;
    EXPECT_EQ(x.allowed_links, y.allowed_links) << x.name;
  }
}

TEST(Scene, ReadsTheDocumentedFormat) {
  const CollisionWorld world = loadScene(kDataDir + "/scene.json", packages());
  EXPECT_EQ(world.source(), kDataDir + "/scene.json");
  ASSERT_EQ(world.size(), 5);
  const Obstacle& table = world.obstacle(0);
  EXPECT_EQ(table.name, "table");
  EXPECT_EQ(table.shape.type, ShapeType::kBox);
  EXPECT_EQ(table.shape.size, Vector3d(1.2, 0.8, 0.04));
  EXPECT_TRUE(table.X_BO.linear().isIdentity());
  EXPECT_EQ(table.X_BO.translation(), Vector3d(0.5, 0, -0.03));
  EXPECT_EQ(table.allowed_links, std::vector<std::string>{"panda_link0"});

  const Obstacle& post = world.obstacle(1);
  EXPECT_EQ(post.shape.type, ShapeType::kCylinder);
  EXPECT_EQ(post.shape.radius, 0.04);
  EXPECT_EQ(post.shape.length, 0.8);
  // rpy as URDF: R = Rz(yaw) Ry(pitch) Rx(roll).
  const Matrix3d R =
      (Eigen::AngleAxisd(0.5, Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.2, Vector3d::UnitY()) *
       Eigen::AngleAxisd(0.1, Vector3d::UnitX()))
          .toRotationMatrix();
  EXPECT_TRUE(post.X_BO.linear().isApprox(R, 1e-15));

  EXPECT_EQ(world.obstacle(2).shape.type, ShapeType::kSphere);
  EXPECT_EQ(world.obstacle(2).shape.radius, 0.08);

  const Obstacle& crate = world.obstacle(3);
  EXPECT_EQ(crate.shape.type, ShapeType::kMesh);
  EXPECT_EQ(crate.shape.mesh_uri, "cube.obj");
  EXPECT_EQ(crate.shape.mesh_path, std::filesystem::canonical(kDataDir + "/cube.obj").string());
  EXPECT_EQ(crate.shape.scale, Vector3d(0.2, 0.3, 0.25));
  // 45 degrees about z.
  EXPECT_TRUE(crate.X_BO.linear().isApprox(
      Eigen::AngleAxisd(0.7853981633974483, Vector3d::UnitZ()).toRotationMatrix(), 1e-15));
  const auto& box = world.geometry(3)->aabb_local;
  EXPECT_TRUE(box.max_.isApprox(Vector3d(0.1, 0.15, 0.125), 1e-15));

  const Obstacle& bin = world.obstacle(4);
  EXPECT_EQ(bin.shape.mesh_uri, "package://demo_pkg/meshes/cube.obj");
  EXPECT_EQ(bin.shape.scale, Vector3d::Ones());
}

TEST(Scene, TextRoundTrip) {
  const CollisionWorld world = loadScene(kDataDir + "/scene.json", packages());
  const std::string text = formatScene(world);
  const CollisionWorld again = parseScene(text, packages(), "again.json", kDataDir);
  expectSameWorld(world, again);
}

TEST(Scene, FileRoundTrip) {
  // The scene file and its mesh in two directories of the test's own, so that the mesh lies
  // outside the scene file's directory wherever the checkout and the temporary directory are.
  const test::ScratchDir scene_dir("scene_test");
  const test::ScratchDir mesh_dir("scene_test_mesh");
  fs::copy_file(kDataDir + "/cube.obj", mesh_dir.path() / "cube.obj");
  const std::string mesh_path = fs::canonical(mesh_dir.path() / "cube.obj").string();

  CollisionWorld world;
  Isometry3d X = Isometry3d::Identity();
  X.translation() = Vector3d(0.1, -0.2, 1.0 / 3.0);
  X.linear() = Eigen::AngleAxisd(2.0, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  world.addBox("box \"one\"", Vector3d(0.1, 0.2, 0.3), X);
  world.addCylinder("c", 0.01, 2.5, Isometry3d::Identity());
  world.addSphere("caf\xc3\xa9", 1e-3, X.inverse());
  Obstacle mesh{"m", ShapeDescription::mesh(mesh_path, Vector3d(1, 2, 3)), X, {"link_a", "link_b"}};
  mesh.shape.mesh_uri = "file://" + mesh_path;
  world.add(mesh);
  const std::string path = (scene_dir.path() / "scene.json").string();
  saveScene(world, path);
  // The mesh is outside the scene file's directory: allowed only with its directory as a root.
  const auto refused = errorOf([&] { loadScene(path); });
  ASSERT_TRUE(refused);
  EXPECT_THAT(refused->what(), HasSubstr("outside the allowed directories"));
  SceneOptions options;
  options.package_dirs = {mesh_dir.path().string()};
  const CollisionWorld loaded = loadScene(path, options);
  expectSameWorld(world, loaded);
  EXPECT_EQ(parseScene(formatScene(CollisionWorld()), {}, "empty", kDataDir).size(), 0);
}

struct BadScene {
  std::string json;
  std::string element;
  std::string message;
};

/// Each text is refused by parseScene() with an error naming the file, the element and the message.
template <std::size_t N>
void expectRefused(const BadScene (&cases)[N]) {
  for (const BadScene& c : cases) {
    const auto e = errorOf([&] { parseScene(c.json, {}, "bad.json", kDataDir); });
    ASSERT_TRUE(e) << c.json;
    EXPECT_EQ(e->file(), "bad.json") << c.json;
    EXPECT_EQ(e->element(), c.element) << c.json;
    EXPECT_THAT(e->what(), HasSubstr(c.message)) << c.json;
  }
}

std::string scene(const std::string& obstacles) {
  return "{\"cyclik_scene\": 1, \"obstacles\": [" + obstacles + "]}";
}

TEST(Scene, MalformedFilesNameTheEntry) {
  const std::string box = "\"box\": {\"size\": [1, 1, 1]}";
  const BadScene cases[] = {
      {"[]", "document", "not an object"},
      {"{\"obstacles\": []}", "document", "no \"cyclik_scene\""},
      {"{\"cyclik_scene\": 2, \"obstacles\": []}", "\"cyclik_scene\"", "unsupported"},
      {"{\"cyclik_scene\": 1}", "document", "no \"obstacles\""},
      {"{\"cyclik_scene\": 1, \"obstacles\": {}}", "\"obstacles\"", "not an array"},
      {"{\"cyclik_scene\": 1, \"obstacles\": [], \"extra\": 1}", "the scene",
       "unknown key \"extra\""},
      {scene("3"), "obstacles[0]", "not an object"},
      {scene("{" + box + "}"), "obstacles[0]", "no \"name\""},
      {scene("{\"name\": \"\", " + box + "}"), "obstacles[0]", "no \"name\""},
      {scene("{\"name\": \"a\"}"), "obstacle 'a'", "no geometry"},
      {scene("{\"name\": \"a\", " + box + ", \"sphere\": {\"radius\": 1}}"), "obstacle 'a'",
       "two geometries"},
      {scene("{\"name\": \"a\", " + box + ", \"colour\": \"red\"}"), "obstacle 'a'",
       "unknown key \"colour\""},
      {scene("{\"name\": \"a\", \"box\": {\"size\": [1, 1]}}"), "obstacle 'a'",
       "array of 3 numbers"},
      {scene("{\"name\": \"a\", \"box\": {\"size\": [1, 0, 1]}}"), "obstacle 'a'", "positive"},
      {scene("{\"name\": \"a\", \"box\": {\"size\": [1, \"1\", 1]}}"), "obstacle 'a'",
       "a string, not a number"},
      {scene("{\"name\": \"a\", \"box\": {}}"), "obstacle 'a'", "has no \"size\""},
      {scene("{\"name\": \"a\", \"sphere\": {\"radius\": -1}}"), "obstacle 'a'", "positive"},
      {scene("{\"name\": \"a\", \"cylinder\": {\"radius\": 1}}"), "obstacle 'a'",
       "has no \"length\""},
      {scene("{\"name\": \"a\", \"sphere\": 1}"), "obstacle 'a'", "not an object"},
      {scene("{\"name\": \"a\", \"mesh\": {\"uri\": \"cube.obj\", \"scale\": [1, 0, 1]}}"),
       "obstacle 'a'", "must not be zero"},
      {scene("{\"name\": \"a\", \"mesh\": {\"uri\": 3}}"), "obstacle 'a'", "not a string"},
      {scene("{\"name\": \"a\", \"mesh\": {\"uri\": \"missing.stl\"}}"),
       "obstacle 'a' mesh \"missing.stl\"", "mesh file not found"},
      {scene("{\"name\": \"a\", \"mesh\": {\"uri\": \"corrupt.stl\"}}"), "obstacle 'a'",
       "cannot read the mesh"},
      {scene("{\"name\": \"a\", \"mesh\": {\"uri\": \"empty.stl\"}}"), "obstacle 'a'", "empty"},
      {scene("{\"name\": \"a\", \"mesh\": {\"uri\": \"../../CMakeLists.txt\"}}"),
       "obstacle 'a' mesh \"../../CMakeLists.txt\"", "outside the allowed"},
      {scene("{\"name\": \"a\", " + box + ", \"rpy\": [0, 0, 0], \"quaternion\": [1, 0, 0, 0]}"),
       "obstacle 'a'", "both \"rpy\" and \"quaternion\""},
      {scene("{\"name\": \"a\", " + box + ", \"quaternion\": [0, 0, 0, 0]}"), "obstacle 'a'",
       "quaternion is zero"},
      {scene("{\"name\": \"a\", " + box + ", \"quaternion\": [1, 0, 0]}"), "obstacle 'a'",
       "4 numbers"},
      {scene("{\"name\": \"a\", " + box + ", \"xyz\": \"0 0 0\"}"), "obstacle 'a'",
       "array of 3 numbers"},
      {scene("{\"name\": \"a\", " + box + ", \"allowed_links\": \"l\"}"), "obstacle 'a'",
       "not an array"},
      {scene("{\"name\": \"a\", " + box + ", \"allowed_links\": [1]}"), "obstacle 'a'",
       "other than a link name"},
      {scene("{\"name\": \"a\", " + box + "}, {\"name\": \"a\", " + box + "}"), "obstacle 'a'",
       "a second obstacle named 'a'"},
  };
  expectRefused(cases);
}

TEST(Scene, JsonSyntaxErrorsGiveLineAndColumn) {
  // nlohmann-json's messages, with the way to the value being read.
  const BadScene cases[] = {
      {"", "line 1, column 1", "unexpected end of input"},
      {"{\"cyclik_scene\": 1,\n \"obstacles\": [],}", "line 2, column 18",
       "unexpected '}'; expected string literal"},
      {"{\"cyclik_scene\": 1, \"obstacles\": [\n\n  {\"name\": \"a\nb\"}]}", "line 3, column 14",
       "in obstacles[0].name: syntax error while parsing value - invalid string: control "
       "character"},
      {"{\"cyclik_scene\": NaN}", "line 1, column 18", "in cyclik_scene: "},
      {"{\"cyclik_scene\": NaN}", "line 1, column 18", "invalid literal"},
      {"{\"cyclik_scene\": 1, \"cyclik_scene\": 1}", "line 1, column 21",
       "duplicate key \"cyclik_scene\""},
      {"{\"cyclik_scene\": 1e999}", "line 1, column 18", "number overflow parsing '1e999'"},
      {"{\"cyclik_scene\": 01}", "line 1, column 19", "unexpected number literal"},
      {"{\"cyclik_scene\": 1.}", "line 1, column 20", "expected digit after '.'"},
      {"{\"cyclik_scene\": 1} x", "line 1, column 21", "expected end of input"},
      {"{\"a\": \"\\x\"}", "line 1, column 9", "forbidden character after backslash"},
      {"{\"a\": \"\\ud800\"}", "line 1, column 14", "U+D800..U+DBFF must be followed by"},
      {"{\"a\": tru}", "line 1, column 10", "invalid literal"},
      {std::string(100, '[') + std::string(100, ']'), "line 1, column 66", "deeper than 64"},
      {std::string(65, '[') + "1" + std::string(65, ']'), "line 1, column 66", "deeper than 64"},
  };
  expectRefused(cases);
  // Escapes and underflow read as JSON says.
  const CollisionWorld w =
      parseScene(scene("{\"name\": \"\\u00e9\\ud83d\\ude00\\\"\", \"sphere\": {\"radius\": 1}, "
                       "\"xyz\": [1e-400, -0.0, 2.5E+1]}"),
                 {}, "ok.json", kDataDir);
  EXPECT_EQ(w.obstacle(0).name, "\xc3\xa9\xf0\x9f\x98\x80\"");
  EXPECT_EQ(w.obstacle(0).X_BO.translation(), Vector3d(0, 0, 25));
}

TEST(Scene, EntryErrorsGiveTheLineAndColumnOfTheValue) {
  const std::string text =
      "{\"cyclik_scene\": 1,\n \"obstacles\": [\n  {\"name\": \"a\", \"box\": {\"size\": [1, 1, "
      "1]}},\n"
      "  {\"name\": \"b\", \"sphere\": {\"radius\": \"big\"}}]}";
  const auto e = errorOf([&] { parseScene(text, {}, "bad.json", kDataDir); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->element(), "obstacle 'b'");
  EXPECT_THAT(e->what(), HasSubstr("sphere radius is a string, not a number (line 4, column 38)"));
  const auto unknown = errorOf([&] {
    parseScene(scene("\n{\"name\": \"c\", \"box\": {\"size\": [1, 1, 1]},\n \"colour\": [1, 0]}"),
               {}, "bad.json", kDataDir);
  });
  ASSERT_TRUE(unknown);
  EXPECT_THAT(unknown->what(), HasSubstr("unknown key \"colour\" (line 3, column 12)"));
}

TEST(Scene, AcceptsAByteOrderMark) {
  const std::string bom = "\xEF\xBB\xBF";
  const CollisionWorld world = parseScene(
      bom + scene("{\"name\": \"a\", \"sphere\": {\"radius\": 1}}"), {}, "bom.json", kDataDir);
  ASSERT_EQ(world.size(), 1);
  EXPECT_EQ(world.obstacle(0).name, "a");
  // Columns count characters after the mark, lines and characters of the file being UTF-8.
  const BadScene cases[] = {
      {bom + "{\"cyclik_scene\": NaN}", "line 1, column 18", "invalid literal"},
      {"{\"a\": \"\xc3\xa9\", \"b\": NaN}", "line 1, column 17", "invalid literal"},
      {bom + bom + "{}", "line 1, column 1", "invalid literal"},  // one mark, not two
      {"\xEF\xBB{}", "line 1, column 2", "BOM"},
  };
  expectRefused(cases);
}

TEST(Scene, RefusesNamesThatAreNotUtf8) {
  // In a file: the error names the entry and quotes no invalid byte.
  const std::string bad_names[] = {"caf\xff", "caf\xc3", "\xc0\xaf", "\xed\xa0\x80"};
  for (const std::string& name : bad_names) {
    const std::string text =
        scene("{\"name\": \"ok\", \"sphere\": {\"radius\": 1}},\n" + std::string("{\"name\": \"") +
              name + "\", \"sphere\": {\"radius\": 1}}");
    const auto e = errorOf([&] { parseScene(text, {}, "bad.json", kDataDir); });
    ASSERT_TRUE(e) << text;
    EXPECT_THAT(e->element(), HasSubstr("line 2, column")) << text;
    EXPECT_THAT(e->what(), HasSubstr("obstacles[1].name")) << text;
    EXPECT_THAT(e->what(), HasSubstr("UTF-8")) << text;
    EXPECT_THAT(e->what(), Not(HasSubstr(name))) << text;
  }
  const auto link = errorOf([&] {
    parseScene(scene("{\"name\": \"a\", \"sphere\": {\"radius\": 1}, \"allowed_links\": "
                     "[\"l\", \"\xfe\"]}"),
               {}, "bad.json", kDataDir);
  });
  ASSERT_TRUE(link);
  EXPECT_THAT(link->what(), HasSubstr("obstacles[0].allowed_links[1]"));
  // In code: refused when added, so that every world can be written as a scene file.
  CollisionWorld world;
  world.addSphere("caf\xc3\xa9", 1.0, Isometry3d::Identity());
  const auto added = errorOf([&] { world.addSphere("caf\xff", 1.0, Isometry3d::Identity()); });
  ASSERT_TRUE(added);
  EXPECT_EQ(added->element(), "obstacles[1]");
  EXPECT_THAT(added->what(), HasSubstr("not valid UTF-8"));
  EXPECT_THAT(added->what(), Not(HasSubstr("\xff")));
  Obstacle bad_link{"b", ShapeDescription::sphere(1.0), Isometry3d::Identity(), {"l\xff"}};
  const auto added_link = errorOf([&] { world.add(bad_link); });
  ASSERT_TRUE(added_link);
  EXPECT_EQ(added_link->element(), "obstacle 'b'");
  EXPECT_THAT(added_link->what(), HasSubstr("not valid UTF-8"));
  const Obstacle bad_uri{
      "c", ShapeDescription::mesh("cube\xff.obj", Vector3d::Ones()), Isometry3d::Identity(), {}};
  const auto added_uri = errorOf([&] { world.add(bad_uri); });
  ASSERT_TRUE(added_uri);
  EXPECT_THAT(added_uri->what(), HasSubstr("mesh uri \"cube<FF>.obj\" is not valid UTF-8"));
  EXPECT_EQ(world.size(), 1);
  EXPECT_EQ(parseScene(formatScene(world), {}, "again.json", kDataDir).obstacle(0).name,
            "caf\xc3\xa9");
}

TEST(Scene, ManyObstacles) {
  constexpr int kCount = 20000;
  std::string obstacles;
  for (int i = 0; i < kCount; ++i) {
    obstacles += (i > 0 ? ",\n" : "") + std::string("{\"name\": \"box_") + std::to_string(i) +
                 "\", \"box\": {\"size\": [1, 1, 1]}, \"xyz\": [" + std::to_string(i) + ", 0, 0]}";
  }
  const CollisionWorld world = parseScene(scene(obstacles), {}, "many.json", kDataDir);
  ASSERT_EQ(world.size(), kCount);
  for (const int i : {0, 1, 12345, kCount - 1}) {
    EXPECT_EQ(world.find("box_" + std::to_string(i)), i);
    EXPECT_EQ(world.obstacle(i).X_BO.translation().x(), i);
  }
  EXPECT_EQ(world.find("box_20000"), -1);
  const CollisionWorld again = parseScene(formatScene(world), {}, "again.json", kDataDir);
  expectSameWorld(world, again);
  // A repeated name at the end is still found.
  const auto e = errorOf([&] {
    parseScene(scene(obstacles + ",\n{\"name\": \"box_7\", \"sphere\": {\"radius\": 1}}"), {},
               "many.json", kDataDir);
  });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->element(), "obstacle 'box_7'");
  EXPECT_THAT(e->what(), HasSubstr("a second obstacle named 'box_7' (line 20001, column 1)"));
}

}  // namespace
}  // namespace cyclik
