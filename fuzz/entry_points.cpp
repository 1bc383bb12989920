#include "entry_points.hpp"

#include <filesystem>
#include <string>

#include "cyclik/collision/collision_world.hpp"
#include "cyclik/collision/mesh_loader.hpp"
#include "cyclik/collision/moveit_scene.hpp"
#include "cyclik/kinematics/error.hpp"
#include "cyclik/planners/motion_plan_request.hpp"
#include "cyclik/urdf/urdf_collision.hpp"
#include "cyclik/urdf/urdf_loader.hpp"
#include "support/scratch_dir.hpp"

namespace cyclik::fuzz {
namespace {

/// Where fuzzed URDFs and scenes find their meshes: the collision tests' data (a cube, broken
/// meshes, a ROS package), so that mesh references resolve and the meshes load.
const std::string kMeshDir = std::string(CYCLIK_TEST_DATA_DIR) + "/collision/data";

std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Runs `load`; cyclik::Error is the loaders' answer to a bad file, anything else escapes.
template <class Load>
void expectErrorOrSuccess(Load&& load) {
  try {
    load();
  } catch (const Error&) {
  }
}

/// The chain the URDF targets load: to a link named tool0 if the document names one (so that a
/// tree with links off the chain, e.g. a gripper's fingers, loads), else the default chain.
UrdfChain chainOf(const std::string& xml) {
  UrdfChain chain;
  if (xml.find("\"tool0\"") != std::string::npos) chain.tip_link = "tool0";
  return chain;
}

}  // namespace

void urdfModel(const std::uint8_t* data, std::size_t size) {
  const std::string xml = text(data, size);
  expectErrorOrSuccess([&] { loadUrdfModelFromString(xml, {}, "fuzz.urdf"); });
  const UrdfChain chain = chainOf(xml);
  if (!chain.tip_link.empty()) {
    expectErrorOrSuccess([&] { loadUrdfModelFromString(xml, chain, "fuzz.urdf"); });
  }
}

void urdfGeometry(const std::uint8_t* data, std::size_t size) {
  const std::string xml = text(data, size);
  expectErrorOrSuccess([&] {
    const KinematicModel model = loadUrdfModelFromString(xml, chainOf(xml), "fuzz.urdf");
    UrdfGeometryOptions options;
    options.package_dirs = {kMeshDir + "/packages"};
    expectErrorOrSuccess(
        [&] { loadUrdfGeometryFromString(xml, model, options, "fuzz.urdf", kMeshDir); });
    options.visual = true;
    loadUrdfGeometryFromString(xml, model, options, "fuzz.urdf", kMeshDir);
  });
}

void scene(const std::uint8_t* data, std::size_t size) {
  SceneOptions options;
  options.package_dirs = {kMeshDir + "/packages"};
  expectErrorOrSuccess([&] { parseScene(text(data, size), options, "fuzz.json", kMeshDir); });
}

void mesh(const std::uint8_t* data, std::size_t size) {
  static const test::ScratchDir dir("fuzz_mesh");  // of this process, removed at exit
  for (const char* extension : {".stl", ".obj", ".dae", ".ply", ".3ds"}) {
    const std::string path = dir.write(std::string("input") + extension, text(data, size));
    expectErrorOrSuccess([&] { loadMesh(path); });
  }
}

void moveitScene(const std::uint8_t* data, std::size_t size) {
  static const test::ScratchDir dir("fuzz_moveit_scene");  // of this process, removed at exit
  MoveItSceneOptions options;
  options.mesh_dir = dir.path().string();
  expectErrorOrSuccess([&] { parseMoveItScene(text(data, size), options, "fuzz.yaml"); });
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    std::filesystem::remove(entry.path());  // the meshes of this input (named by their bytes)
  }
}

void motionPlanRequest(const std::uint8_t* data, std::size_t size) {
  static const KinematicModel* const arm = [] {
    UrdfChain chain;
    chain.base_link = "panda_link0";
    chain.tip_link = "panda_hand";
    return new KinematicModel(
        loadUrdfModel(std::string(CYCLIK_ROBOTS_DIR) + "/mbm_panda/panda.urdf", chain));
  }();
  expectErrorOrSuccess(
      [&] { planners::parseMotionPlanRequest(text(data, size), *arm, "fuzz.yaml"); });
}

EntryPoint entryPoint(const std::string& target) {
  if (target == "urdf_model") return urdfModel;
  if (target == "urdf_geometry") return urdfGeometry;
  if (target == "scene") return scene;
  if (target == "mesh") return mesh;
  if (target == "moveit_scene") return moveitScene;
  if (target == "motion_plan_request") return motionPlanRequest;
  return nullptr;
}

}  // namespace cyclik::fuzz
