#include "entry_points.hpp"

#include <filesystem>
#include <string>

#include "cyclik/collision/collision_world.hpp"
#include "cyclik/collision/mesh_loader.hpp"
#include "cyclik/collision/moveit_scene.hpp"
#include "cyclik/kinematics/error.hpp"
#include "cyclik/urdf/srdf.hpp"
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

void srdf(const std::uint8_t* data, std::size_t size) {
  // base -torso- torso -{l,r}_j1- {l,r}_upper -{l,r}_j2- {l,r}_hand -{l,r}_finger (mimic)-
  // {l,r}_finger_link -{l,r}_tip (fixed)- {l,r}_tip_link; torso -head- head.
  static const std::string kUrdf = [] {
    const auto joint = [](const std::string& name, const std::string& type,
                          const std::string& parent, const std::string& child,
                          const std::string& extra = "") {
      return "<link name=\"" + child + "\"/><joint name=\"" + name + "\" type=\"" + type +
             "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
             "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" "
             "velocity=\"1\"/>" +
             extra + "</joint>";
    };
    std::string xml = "<robot name=\"fuzz\"><link name=\"base\"/>" +
                      joint("torso", "prismatic", "base", "torso") +
                      joint("head", "revolute", "torso", "head");
    for (const std::string side : {"l", "r"}) {
      xml += joint(side + "_j1", "revolute", "torso", side + "_upper") +
             joint(side + "_j2", "continuous", side + "_upper", side + "_hand") +
             joint(side + "_finger", "prismatic", side + "_hand", side + "_finger_link",
                   "<mimic joint=\"" + side + "_j2\"/>") +
             joint(side + "_tip", "fixed", side + "_finger_link", side + "_tip_link");
    }
    return xml + "</robot>";
  }();
  expectErrorOrSuccess([&] {
    const SrdfModel model = parseSrdf(text(data, size), "fuzz.srdf");
    expectErrorOrSuccess([&] { srdfWorldFrameFromString(model, kUrdf, "fuzz.urdf"); });
    for (const SrdfGroup& group : model.groups) {
      expectErrorOrSuccess(
          [&] { resolvePlanningGroupFromString(model, kUrdf, group.name, "fuzz.urdf"); });
    }
  });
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
  if (target == "srdf") return srdf;
  if (target == "moveit_scene") return moveitScene;
  if (target == "motion_plan_request") return motionPlanRequest;
  return nullptr;
}

}  // namespace cyclik::fuzz
