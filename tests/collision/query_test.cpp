// Collision and distance queries on primitives and meshes against analytic values; world
// obstacles; scopes; misuse; several threads.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "cyclik/collision/collision.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/kinematics/random.hpp"
#include "cyclik/urdf/urdf_loader.hpp"
#include "support.hpp"

namespace cyclik {
namespace {

using test::errorOf;
using test::kDataDir;
using ::testing::HasSubstr;

/// A base without geometry, an `anchor` link fixed to it and a `carriage` on a prismatic joint
/// along x (q in [-3, 3] m): anchor and carriage are not adjacent (their common parent has no
/// geometry), so self queries look at them.
std::string sliderUrdf(const std::string& anchor, const std::string& carriage) {
  return R"(<robot name="slider">
  <link name="base_link"/>
  <link name="anchor"><collision>)" +
         anchor + R"(</collision></link>
  <link name="carriage"><collision>)" +
         carriage + R"(</collision></link>
  <joint name="slide" type="prismatic"><parent link="base_link"/><child link="carriage"/>
    <axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="anchor_joint" type="fixed"><parent link="base_link"/><child link="anchor"/></joint>
</robot>)";
}

struct Slider {
  KinematicModel kinematics;
  CollisionModel model;
};

Slider makeSlider(const std::string& anchor, const std::string& carriage) {
  const std::string xml = sliderUrdf(anchor, carriage);
  UrdfChain chain;
  chain.tip_link = "carriage";
  KinematicModel kinematics = loadUrdfModelFromString(xml, chain, "slider.urdf");
  CollisionModel model = buildCollisionModel(
      kinematics, loadUrdfGeometryFromString(xml, kinematics, {}, "slider.urdf", kDataDir));
  return Slider{std::move(kinematics), std::move(model)};
}

std::string geometry(const std::string& shape, const std::string& rpy = "0 0 0") {
  return "<origin xyz=\"0 0 0\" rpy=\"" + rpy + "\"/><geometry>" + shape + "</geometry>";
}

struct AnalyticCase {
  const char* name;
  std::string anchor;
  std::string carriage;
  double contact;      ///< distance = q - contact for q > contact
  bool volume = true;  ///< solids; false with a mesh (a surface: inside is not a collision)
};

std::vector<AnalyticCase> analyticCases() {
  const std::string cube = "<mesh filename=\"cube.obj\" scale=\"0.2 0.2 0.2\"/>";
  return {
      {"sphere_sphere", geometry("<sphere radius=\"0.1\"/>"), geometry("<sphere radius=\"0.2\"/>"),
       0.3},
      {"box_sphere", geometry("<box size=\"0.2 0.4 0.6\"/>"), geometry("<sphere radius=\"0.1\"/>"),
       0.2},
      {"box_box_rotated", geometry("<box size=\"0.2 0.2 0.2\"/>", "0 0 0.7853981633974483"),
       geometry("<box size=\"0.2 0.2 0.2\"/>"), 0.1 * std::sqrt(2.0) + 0.1},
      {"cylinder_cylinder", geometry("<cylinder radius=\"0.1\" length=\"0.5\"/>"),
       geometry("<cylinder radius=\"0.05\" length=\"0.2\"/>"), 0.15},
      {"cylinder_sphere", geometry("<cylinder radius=\"0.1\" length=\"0.5\"/>"),
       geometry("<sphere radius=\"0.05\"/>"), 0.15},
      // FCL 0.7 returns 0 for mesh-sphere distances; cyclik substitutes an ellipsoid.
      {"mesh_sphere", geometry(cube), geometry("<sphere radius=\"0.05\"/>"), 0.15, false},
      {"sphere_mesh", geometry("<sphere radius=\"0.05\"/>"), geometry(cube), 0.15, false},
      {"mesh_mesh", geometry(cube), geometry(cube), 0.2, false},
      {"mesh_box", geometry(cube), geometry("<box size=\"0.1 0.1 0.1\"/>"), 0.15, false},
      {"mesh_cylinder", geometry(cube), geometry("<cylinder radius=\"0.05\" length=\"0.1\"/>"),
       0.15, false},
  };
}

class Analytic : public ::testing::TestWithParam<AnalyticCase> {};

TEST_P(Analytic, CollisionAndDistance) {
  const AnalyticCase& c = GetParam();
  const Slider s = makeSlider(c.anchor, c.carriage);
  ASSERT_EQ(s.model.links().size(), 2u);
  ASSERT_EQ(s.model.selfCheckPairs().size(), 1u);
  CollisionData data(s.model);
  KinematicData kd(s.kinematics);
  const CollisionScope self{true, false};
  for (double q : {c.contact + 0.001, c.contact + 0.05, c.contact + 0.4, c.contact + 1.5}) {
    forwardKinematics(s.kinematics, kd, VectorXd::Constant(1, q));
    EXPECT_FALSE(isInCollision(s.model, data, kd, self)) << q;
    const DistanceResult d = minimumSelfDistance(s.model, data, kd, {true});
    EXPECT_NEAR(d.distance, q - c.contact, 2e-6) << q;
    EXPECT_EQ(d.pair, (CollisionPair{0, 1, false}));
    // The nearest points are on the x axis' line of centres (for these symmetric cases the
    // gap is along x), p_B2 - p_B1 spans the distance.
    EXPECT_NEAR((d.p_B2 - d.p_B1).norm(), d.distance, 2e-6) << q;
    EXPECT_NEAR(d.p_B2.x() - d.p_B1.x(), d.distance, 2e-6) << q;
  }
  std::vector<double> touching = {c.contact - 0.001, c.contact - 0.05, -c.contact + 0.01};
  if (c.volume) touching.push_back(0.0);  // one inside the other
  for (double q : touching) {
    forwardKinematics(s.kinematics, kd, VectorXd::Constant(1, q));
    EXPECT_TRUE(isInCollision(s.model, data, kd)) << q;
    EXPECT_EQ(collidingPairs(s.model, data, VectorXd::Constant(1, q)),
              (std::vector<CollisionPair>{{0, 1, false}}))
        << q;
    EXPECT_EQ(minimumSelfDistance(s.model, data, kd).distance, 0.0) << q;
  }
  // Beyond the other side the carriage is free again (the anchor is symmetric about x = 0).
  forwardKinematics(s.kinematics, kd, VectorXd::Constant(1, -c.contact - 0.01));
  EXPECT_FALSE(isInCollision(s.model, data, kd));
}

INSTANTIATE_TEST_SUITE_P(Primitives, Analytic, ::testing::ValuesIn(analyticCases()),
                         [](const ::testing::TestParamInfo<AnalyticCase>& param) {
                           return std::string(param.param.name);
                         });

TEST(Queries, MeshesAreSurfaces) {
  // A sphere inside a closed mesh does not collide with it (FCL 0.7, fcl#78); inside a box it
  // does.
  const std::string sphere = geometry("<sphere radius=\"0.02\"/>");
  const Slider mesh =
      makeSlider(geometry("<mesh filename=\"cube.obj\" scale=\"0.2 0.2 0.2\"/>"), sphere);
  const Slider box = makeSlider(geometry("<box size=\"0.2 0.2 0.2\"/>"), sphere);
  CollisionData mesh_data(mesh.model);
  CollisionData box_data(box.model);
  EXPECT_FALSE(isInCollision(mesh.model, mesh_data, VectorXd::Zero(1)));
  EXPECT_TRUE(isInCollision(box.model, box_data, VectorXd::Zero(1)));
  EXPECT_TRUE(isInCollision(mesh.model, mesh_data, VectorXd::Constant(1, 0.1)));  // on the face
}

TEST(Queries, AllowedPairsAreNotChecked) {
  Slider s = makeSlider(geometry("<sphere radius=\"0.1\"/>"), geometry("<sphere radius=\"0.1\"/>"));
  AllowedCollisionMatrix acm = s.model.allowedCollisions();
  acm.set("anchor", "carriage", AllowedReason::kUser);
  const CollisionModel allowed = s.model.withAllowedCollisions(acm);
  EXPECT_TRUE(allowed.selfCheckPairs().empty());
  CollisionData data(allowed);
  EXPECT_FALSE(isInCollision(allowed, data, VectorXd::Zero(1)));
  forwardKinematics(s.kinematics, data.kinematics(), VectorXd::Zero(1));
  EXPECT_TRUE(std::isinf(minimumSelfDistance(allowed, data, data.kinematics()).distance));
}

/// The slider's carriage (a sphere of radius 0.1) and a world of a box, a sphere and a mesh
/// cube; the anchor (inside every obstacle's reach) is allowed to touch all of them.
struct WorldFixture {
  Slider slider =
      makeSlider(geometry("<sphere radius=\"0.3\"/>"), geometry("<sphere radius=\"0.1\"/>"));
  CollisionWorld world;

  WorldFixture() {
    Isometry3d X = Isometry3d::Identity();
    X.translation() = Vector3d(1.0, 0, 0);
    world.add(Obstacle{"box", ShapeDescription::box(Vector3d::Constant(0.2)), X, {"anchor"}});
    X.translation() = Vector3d(0, 0.2, 0);  // overlaps the anchor only
    world.add(Obstacle{"ball", ShapeDescription::sphere(0.05), X, {"anchor"}});
    X.translation() = Vector3d(-1.0, 0, 0);
    world.add(Obstacle{"crate",
                       ShapeDescription::mesh(kDataDir + "/cube.obj", Vector3d::Constant(0.2)),
                       X,
                       {"anchor"}});
  }
};

TEST(Queries, WorldCollisionAndClearance) {
  WorldFixture f;
  const CollisionModel& model = f.slider.model;
  const CollisionModel no_self = model.withAllowedCollisions([&] {
    AllowedCollisionMatrix acm = model.allowedCollisions();
    acm.set(0, 1, AllowedReason::kUser);
    return acm;
  }());
  CollisionData data(no_self, f.world);
  EXPECT_EQ(data.numObstacles(), 3);
  KinematicData kd(f.slider.kinematics);
  for (double q : {0.5, 0.7, 0.79}) {  // towards the box: clearance 0.8 - q
    forwardKinematics(f.slider.kinematics, kd, VectorXd::Constant(1, q));
    EXPECT_FALSE(isInCollision(no_self, data, kd)) << q;
    const DistanceResult d = minimumWorldDistance(no_self, data, kd, {true});
    EXPECT_NEAR(d.distance, 0.8 - q, 2e-6) << q;
    EXPECT_EQ(d.pair, (CollisionPair{1, 0, true}));
    EXPECT_TRUE(d.p_B1.isApprox(Vector3d(q + 0.1, 0, 0), 1e-5)) << d.p_B1.transpose();
    EXPECT_TRUE(d.p_B2.isApprox(Vector3d(0.9, 0, 0), 1e-5)) << d.p_B2.transpose();
  }
  for (double q : {-0.5, -0.7, -0.79}) {  // towards the mesh cube: clearance 0.8 + q
    forwardKinematics(f.slider.kinematics, kd, VectorXd::Constant(1, q));
    EXPECT_FALSE(isInCollision(no_self, data, kd)) << q;
    const DistanceResult d = minimumWorldDistance(no_self, data, kd);
    EXPECT_NEAR(d.distance, 0.8 + q, 2e-6) << q;
    EXPECT_EQ(d.pair, (CollisionPair{1, 2, true}));
  }
  forwardKinematics(f.slider.kinematics, kd, VectorXd::Constant(1, 0.85));
  EXPECT_TRUE(isInCollision(no_self, data, kd));
  EXPECT_FALSE(isInCollision(no_self, data, kd, {true, false}));  // self only
  std::vector<CollisionPair> pairs;
  EXPECT_EQ(collidingPairs(no_self, data, kd, pairs), 1);
  EXPECT_EQ(pairs[0], (CollisionPair{1, 0, true}));
  EXPECT_EQ(pairName(no_self, data, pairs[0]), "carriage / obstacle 'box'");
  EXPECT_EQ(minimumWorldDistance(no_self, data, kd).distance, 0.0);

  // The anchor overlaps the ball at every q but is allowed to; a new world without that
  // permission collides.
  CollisionWorld strict;
  for (const Obstacle& o : f.world.obstacles()) {
    Obstacle copy = o;
    copy.allowed_links.clear();
    strict.add(copy);
  }
  data.setWorld(no_self, strict);
  EXPECT_EQ(collidingPairs(no_self, data, VectorXd::Constant(1, 0.5)),
            (std::vector<CollisionPair>{{0, 1, true}}));
}

TEST(Queries, CollidingPairsAgreeWithTheEarlyExitCheck) {
  WorldFixture f;
  CollisionData data(f.slider.model, f.world);
  Rng rng(3);
  for (int k = 0; k < 200; ++k) {
    const VectorXd q = randomConfiguration(f.slider.kinematics, rng);
    const bool hit = isInCollision(f.slider.model, data, q);
    EXPECT_EQ(hit, !collidingPairs(f.slider.model, data, q).empty()) << q.transpose();
    forwardKinematics(f.slider.kinematics, data.kinematics(), q);
    EXPECT_EQ(hit, isInCollision(f.slider.model, data, data.kinematics(), {true, false}) ||
                       isInCollision(f.slider.model, data, data.kinematics(), {false, true}));
  }
}

TEST(Queries, Misuse) {
  WorldFixture f;
  CollisionData data(f.slider.model, f.world);
  EXPECT_THROW(isInCollision(f.slider.model, data, VectorXd::Zero(2)), std::invalid_argument);
  const Slider other =
      makeSlider(geometry("<sphere radius=\"0.1\"/>"), geometry("<sphere radius=\"0.1\"/>"));
  EXPECT_THROW(isInCollision(other.model, data, VectorXd::Zero(1)), std::invalid_argument);
  EXPECT_THROW(f.slider.model.linkIndex("nope"), std::invalid_argument);
  EXPECT_THROW(f.slider.model.withAllowedCollisions(AllowedCollisionMatrix({"a", "b"})),
               std::invalid_argument);
  // An obstacle allowed to touch a link the robot does not have.
  CollisionWorld world;
  world.setSource("scene.json");
  world.add(Obstacle{
      "box", ShapeDescription::box(Vector3d::Ones()), Isometry3d::Identity(), {"gripper"}});
  const auto e = errorOf([&] { CollisionData bad(f.slider.model, world); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), "scene.json");
  EXPECT_EQ(e->element(), "obstacle 'box'");
  EXPECT_THAT(e->what(), HasSubstr("'gripper'"));
  // base_link has no geometry but is a link: accepted.
  world = CollisionWorld();
  world.add(Obstacle{
      "box", ShapeDescription::box(Vector3d::Ones()), Isometry3d::Identity(), {"base_link"}});
  EXPECT_NO_THROW(CollisionData ok(f.slider.model, world));
}

TEST(Queries, ThreadsWithTheirOwnDataAgree) {
  WorldFixture f;
  Rng rng(11);
  std::vector<VectorXd> states;
  for (int k = 0; k < 300; ++k) states.push_back(randomConfiguration(f.slider.kinematics, rng));
  std::vector<char> expected;
  {
    CollisionData data(f.slider.model, f.world);
    for (const VectorXd& q : states) expected.push_back(isInCollision(f.slider.model, data, q));
  }
  std::vector<std::vector<char>> results(3);
  std::vector<std::thread> threads;
  for (size_t t = 0; t < results.size(); ++t) {
    threads.emplace_back([&, t] {
      CollisionData data(f.slider.model, f.world);  // made concurrently on shared geometry
      for (const VectorXd& q : states) {
        results[t].push_back(isInCollision(f.slider.model, data, q));
        forwardKinematics(f.slider.kinematics, data.kinematics(), q);
        minimumWorldDistance(f.slider.model, data, data.kinematics());
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (const auto& r : results) EXPECT_EQ(r, expected);
}

}  // namespace
}  // namespace cyclik
