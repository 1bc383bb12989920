// The viewer page writer: the path files it reads (those cyclik plan writes, and their errors)
// and the data it puts into the page (states sampled into frames, the first and last kept; no
// "</" that would end the page's script element; bad paths refused).

#include <gtest/gtest.h>

#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "cyclik/collision/collision_model.hpp"
#include "cyclik/collision/collision_world.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/planners/planning_setup.hpp"
#include "cyclik/urdf/urdf_loader.hpp"
#include "support/error_of.hpp"
#include "support/scratch_dir.hpp"
#include "viewer_page.hpp"

namespace cyclik {
namespace {

const std::string kKr16 = std::string(CYCLIK_MODELS_DIR) + "/kr16.urdf";
const std::string kF200i = std::string(CYCLIK_MODELS_DIR) + "/f200i.urdf";

std::vector<VectorXd> straightPath(const KinematicModel& model, int states) {
  std::vector<VectorXd> path;
  const VectorXd a = VectorXd::Constant(model.nq(), -0.3), b = VectorXd::Constant(model.nq(), 0.4);
  for (int i = 0; i < states; ++i) path.push_back(a + (b - a) * (double(i) / (states - 1)));
  return path;
}

/// The JSON the page carries between its data script's tags.
nlohmann::json pageData(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"cyclik-data\">";
  const size_t begin = page.find(open);
  EXPECT_NE(begin, std::string::npos);
  const size_t end = page.find("</script>", begin);
  const std::string text = page.substr(begin + open.size(), end - begin - open.size());
  EXPECT_EQ(text.find("</"), std::string::npos);
  return nlohmann::json::parse(text);
}

TEST(ViewerPathCsv, ReadsWhatCyclikPlanWrites) {
  const KinematicModel model = loadUrdfModel(kKr16);
  const std::vector<VectorXd> path = straightPath(model, 7);
  test::ScratchDir dir("viewer");
  const std::string file = dir.file("path.csv");
  planners::savePath(file, model, path);
  const std::vector<VectorXd> read = viewer::loadPathCsv(file, model);
  ASSERT_EQ(read.size(), path.size());
  for (size_t i = 0; i < path.size(); ++i) EXPECT_TRUE(read[i].isApprox(path[i], 1e-12)) << i;
}

TEST(ViewerPathCsv, ErrorsNameTheFileTheLineAndTheColumn) {
  const KinematicModel kr16 = loadUrdfModel(kKr16);
  test::ScratchDir dir("viewer");
  const std::string file = dir.file("path.csv");
  planners::savePath(file, kr16, straightPath(kr16, 3));
  const auto other = test::errorOf([&] { viewer::loadPathCsv(file, loadUrdfModel(kF200i)); });
  ASSERT_TRUE(other.has_value());
  EXPECT_EQ(other->file(), file);
  EXPECT_EQ(other->element(), "line 1");
  EXPECT_NE(std::string(other->what()).find("q_"), std::string::npos) << other->what();

  const std::string bad = dir.write("bad.csv", "step,q_joint_a1,q_joint_a2,q_joint_a3,q_joint_a4,"
                                               "q_joint_a5,q_joint_a6\n0,0,0,0,0,0,0\n1,0,x,0,0,0,0\n");
  const auto number = test::errorOf([&] { viewer::loadPathCsv(bad, kr16); });
  ASSERT_TRUE(number.has_value());
  EXPECT_EQ(number->element(), "line 3");
  EXPECT_NE(std::string(number->what()).find("q_joint_a2"), std::string::npos) << number->what();
  EXPECT_TRUE(test::errorOf([&] { viewer::loadPathCsv(dir.file("none.csv"), kr16); }));
}

TEST(ViewerPage, FramesSampleThePathKeepingItsEnds) {
  const KinematicModel model = loadUrdfModel(kKr16);
  const CollisionModel robot = loadCollisionModel(kKr16, model);
  CollisionWorld world;
  world.addBox("table </script> edge", Vector3d(1, 1, 0.04), Isometry3d::Identity());
  const std::vector<VectorXd> path = straightPath(model, 1001);
  if (!viewer::viewerAvailable()) {
    EXPECT_THROW(viewer::formatViewerPage(robot, world, path, {}), std::runtime_error);
    return;
  }
  viewer::ViewerOptions options;
  options.max_frames = 50;
  const nlohmann::json data =
      pageData(viewer::formatViewerPage(robot, world, path, {Isometry3d::Identity()}, options));
  EXPECT_EQ(data["states"], 1001);
  ASSERT_EQ(data["frames"].size(), 50u);
  EXPECT_EQ(data["trace"].size(), 3u * 1001u);
  EXPECT_EQ(data["shapes"].size(), robot.shapes().size());
  EXPECT_EQ(data["obstacles"][0]["name"], "table </script> edge");
  EXPECT_EQ(data["goals"].size(), 1u);
  // The last frame is the last state: its tip is FK of that state.
  KinematicData kd(model);
  forwardKinematics(model, kd, path.back());
  const nlohmann::json& tip = data["tips"].back();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(tip[k].get<double>(), kd.X_BE.translation()[k], 1e-5);
  forwardKinematics(model, kd, path.front());
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(data["tips"][0][k].get<double>(), kd.X_BE.translation()[k], 1e-5);
  }
}

TEST(ViewerPage, CarriesColouredPoints) {
  const KinematicModel model = loadUrdfModel(kKr16);
  const CollisionModel robot = loadCollisionModel(kKr16, model);
  const std::vector<VectorXd> path = straightPath(model, 2);
  viewer::ViewerOptions options;
  options.points.positions = {Vector3d(0.5, 0.25, 0.125), Vector3d(-0.5, 0, 1)};
  options.points.colours = {Vector3d(1, 0, 0), Vector3d(0.25, 0.5, 0.75)};
  options.points.size = 0.02;
  if (!viewer::viewerAvailable()) return;
  const nlohmann::json data = pageData(viewer::formatViewerPage(robot, {}, path, {}, options));
  const nlohmann::json& points = data["points"];
  ASSERT_EQ(points["positions"].size(), 6u);
  EXPECT_EQ(points["positions"][4].get<double>(), 0.0);
  EXPECT_EQ(points["positions"][5].get<double>(), 1.0);
  EXPECT_EQ(points["colours"][3].get<double>(), 0.25);
  EXPECT_EQ(points["size"].get<double>(), 0.02);
  // Without points, an empty list.
  EXPECT_TRUE(pageData(viewer::formatViewerPage(robot, {}, path, {}))["points"]["positions"].empty());
  options.points.colours.pop_back();
  EXPECT_THROW(viewer::formatViewerPage(robot, {}, path, {}, options), std::invalid_argument);
}

TEST(ViewerPage, RefusesEmptyAndMisshapenPaths) {
  const KinematicModel model = loadUrdfModel(kKr16);
  const CollisionModel robot = loadCollisionModel(kKr16, model);
  EXPECT_THROW(viewer::formatViewerPage(robot, CollisionWorld(), {}, {}), std::invalid_argument);
  EXPECT_THROW(viewer::formatViewerPage(robot, CollisionWorld(), {VectorXd::Zero(3)}, {}),
               std::invalid_argument);
  VectorXd nan = VectorXd::Zero(model.nq());
  nan[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(viewer::formatViewerPage(robot, CollisionWorld(), {nan}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace cyclik
