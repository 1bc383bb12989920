#pragma once

// The fuzzed entry points, shared by the libFuzzer targets (fuzzer.cpp, built with
// CYCLIK_BUILD_FUZZERS) and by the replay of the seed corpus and the regression inputs in the
// normal test build (replay.cpp). Each runs one input through a loader: the loader either
// returns or throws cyclik::Error; anything else (another exception, a crash, a hang, a
// sanitizer report) is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

namespace cyclik::fuzz {

/// One input through one loader; returns normally if the loader returned or threw
/// cyclik::Error.
using EntryPoint = void (*)(const std::uint8_t* data, std::size_t size);

/// loadUrdfModelFromString() with the default chain (the root to the only leaf) and, if the
/// document names a link tool0, with the chain to tool0.
void urdfModel(const std::uint8_t* data, std::size_t size);
/// loadUrdfGeometryFromString() (collision, then visual elements) for the model of the same
/// document (chain to tool0 if named, else the default), meshes resolved in
/// tests/collision/data (not read).
void urdfGeometry(const std::uint8_t* data, std::size_t size);
/// parseScene(), meshes resolved and loaded from tests/collision/data.
void scene(const std::uint8_t* data, std::size_t size);
/// loadMesh() on the input written to a file of this process's own, once for each of the
/// extensions .stl, .obj, .dae, .ply and .3ds (the loader is given the bytes under every name a
/// URDF or a scene could give them).
void mesh(const std::uint8_t* data, std::size_t size);

/// parseSrdf(), then its world frame and every group it defines resolved against a small fixed
/// URDF (a torso, two arms with a mimic finger each, a head: entry_points.cpp).
void srdf(const std::uint8_t* data, std::size_t size);

/// parseMoveItScene() (a PlanningScene YAML), inline meshes written as STL files into a
/// directory of this process's own and loaded.
void moveitScene(const std::uint8_t* data, std::size_t size);
/// planners::parseMotionPlanRequest() for the MotionBenchMaker Panda's arm (panda_joint1..7,
/// models/third_party/mbm_panda).
void motionPlanRequest(const std::uint8_t* data, std::size_t size);

/// The entry point of a target by its name (urdf_model, urdf_geometry, scene, mesh,
/// srdf, moveit_scene, motion_plan_request), or nullptr.
EntryPoint entryPoint(const std::string& target);

}  // namespace cyclik::fuzz
