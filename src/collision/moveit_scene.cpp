#include "cyclik/collision/moveit_scene.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "cyclik/collision/collision_model.hpp"
#include "cyclik/kinematics/error.hpp"
#include "cyclik/kinematics/format.hpp"
#include "cyclik/urdf/srdf.hpp"
#include "yaml_reader.hpp"

namespace cyclik {

namespace {

namespace yml = internal::yaml;
using yml::Context;

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

/// [x, y, z] or {x:, y:, z:}.
Vector3d point(const YAML::Node& node, const std::string& what, const Context& context) {
  if (node.IsMap()) {
    return {yml::number(yml::require(node, "x", context), what + ".x", context),
            yml::number(yml::require(node, "y", context), what + ".y", context),
            yml::number(yml::require(node, "z", context), what + ".z", context)};
  }
  const std::vector<double> v = yml::numbers(node, what, context, 3);
  return {v[0], v[1], v[2]};
}

/// A quaternion [x, y, z, w] or {x:, y:, z:, w:}, of norm 1 within 1e-3, normalized.
Matrix3d rotation(const YAML::Node& node, const std::string& what, const Context& context) {
  std::vector<double> v;
  if (node.IsMap()) {
    for (const char* key : {"x", "y", "z", "w"}) {
      v.push_back(yml::number(yml::require(node, key, context), what + "." + key, context));
    }
  } else {
    v = yml::numbers(node, what, context, 4);
  }
  const Eigen::Quaterniond q(v[3], v[0], v[1], v[2]);
  const double norm = q.norm();
  if (!(std::abs(norm - 1.0) <= 1e-3)) {
    yml::fail(context, node,
              what + " is not a unit quaternion (norm " + std::to_string(norm) + ")",
              "MoveIt writes orientations as quaternions [x, y, z, w] of norm 1");
  }
  return q.normalized().toRotationMatrix();
}

/// A geometry_msgs/Pose: `position`, optional `orientation`.
Isometry3d pose(const YAML::Node& node, const std::string& what, const Context& context) {
  if (!node.IsMap()) yml::fail(context, node, what + " is not a pose (position, orientation)");
  Isometry3d X = Isometry3d::Identity();
  X.translation() = point(yml::require(node, "position", context), what + ".position", context);
  if (yml::has(node, "orientation")) {
    X.linear() = rotation(node["orientation"], what + ".orientation", context);
  }
  return X;
}

/// A shape_msgs/SolidPrimitive.
ShapeDescription primitive(const YAML::Node& node, const std::string& what,
                           const Context& context) {
  const YAML::Node type_node = yml::require(node, "type", context);
  const std::string type = lower(yml::string(type_node, what + ".type", context));
  const YAML::Node dims = yml::require(node, "dimensions", context);
  const auto dimensions = [&](int n) {
    return yml::numbers(dims, what + ".dimensions", context, n);
  };
  if (type == "box" || type == "1") {
    const std::vector<double> d = dimensions(3);
    return ShapeDescription::box({d[0], d[1], d[2]});
  }
  if (type == "sphere" || type == "2") return ShapeDescription::sphere(dimensions(1)[0]);
  if (type == "cylinder" || type == "3") {
    const std::vector<double> d = dimensions(2);  // [height, radius]
    return ShapeDescription::cylinder(d[1], d[0]);
  }
  yml::fail(context, type_node,
            "the primitive type '" + type_node.Scalar() + "' is not supported",
            "cyclik reads box, sphere and cylinder primitives (cones are not supported)");
}

/// 64-bit FNV-1a, to name a mesh file by its content.
std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

void appendBytes(std::string& out, const void* data, size_t n) {
  out.append(static_cast<const char*>(data), n);
}

/// A shape_msgs/Mesh written as a binary STL file into `dir`; returns its path.
std::string writeMesh(const YAML::Node& node, const std::string& what, const Context& context,
                      const std::string& dir) {
  if (dir.empty()) {
    yml::fail(context, node, what + ": inline meshes are not read without a mesh directory",
              "a CollisionWorld loads meshes from files; set MoveItSceneOptions::mesh_dir to a "
              "directory where they may be written as STL files");
  }
  const YAML::Node vertices = yml::list(yml::require(node, "vertices", context),
                                        what + ".vertices", context);
  const YAML::Node triangles = yml::list(yml::require(node, "triangles", context),
                                         what + ".triangles", context);
  std::vector<Vector3d> points;
  for (size_t i = 0; i < vertices.size(); ++i) {
    points.push_back(point(vertices[i], what + ".vertices[" + std::to_string(i) + "]", context));
  }
  if (triangles.size() == 0) yml::fail(context, node, what + " has no triangles");
  std::string stl(80, '\0');
  std::memcpy(stl.data(), "cyclik: mesh of a MoveIt PlanningScene", 38);
  const auto count = static_cast<std::uint32_t>(triangles.size());
  appendBytes(stl, &count, 4);
  bool area = false;  // some triangle has an area, in the file's single precision
  for (size_t t = 0; t < triangles.size(); ++t) {
    const std::string name = what + ".triangles[" + std::to_string(t) + "]";
    const YAML::Node triangle = triangles[t];
    const YAML::Node indices = triangle.IsMap() ? yml::require(triangle, "vertex_indices", context)
                                                : triangle;
    const std::vector<double> index = yml::numbers(indices, name, context, 3);
    const float zero[3] = {0.0f, 0.0f, 0.0f};  // the normal: readers recompute it
    appendBytes(stl, zero, sizeof zero);
    Vector3d corners[3];
    for (size_t c = 0; c < 3; ++c) {
      const double k = index[c];
      if (k < 0 || k >= static_cast<double>(points.size()) || k != std::floor(k)) {
        yml::fail(context, indices,
                  name + " names the vertex " + std::to_string(k) + " of " +
                      std::to_string(points.size()));
      }
      const Vector3d& p = points[static_cast<size_t>(k)];
      const float xyz[3] = {static_cast<float>(p.x()), static_cast<float>(p.y()),
                            static_cast<float>(p.z())};
      appendBytes(stl, xyz, sizeof xyz);
      corners[c] = Vector3d(xyz[0], xyz[1], xyz[2]);
    }
    area = area || (corners[1] - corners[0]).cross(corners[2] - corners[0]).squaredNorm() > 0.0;
    const std::uint16_t attributes = 0;
    appendBytes(stl, &attributes, 2);
  }
  if (!area) {
    yml::fail(context, node,
              what + " has no triangle of non-zero area (" + std::to_string(triangles.size()) +
                  " degenerate): it could never collide",
              "a triangle's three vertices must not lie on one line");
  }
  char file[40];
  std::snprintf(file, sizeof file, "mesh_%016llx.stl",
                static_cast<unsigned long long>(fnv1a(stl)));
  const std::string path = (std::filesystem::path(dir) / file).string();
  writeTextFile(path, stl);
  return path;
}

/// The PlanningScene's refusals that are not about one object.
void refuseUnsupported(const YAML::Node& root, const Context& context) {
  const YAML::Node robot_state = yml::map(root["robot_state"], "robot_state", context, true);
  if (yml::has(robot_state, "attached_collision_objects")) {
    const YAML::Node attached = yml::list(robot_state["attached_collision_objects"],
                                          "robot_state.attached_collision_objects", context, true);
    if (attached.size() > 0) {
      yml::fail(context, attached,
                "attached_collision_objects are not supported (" +
                    std::to_string(attached.size()) + " in robot_state)",
                "add the object to the robot's URDF, or as an obstacle with allowed links");
    }
  }
  if (yml::has(root, "world") && yml::has(root["world"], "octomap")) {
    const YAML::Node octomap = yml::map(root["world"]["octomap"], "world.octomap", context, true);
    const YAML::Node inner = yml::map(octomap["octomap"], "world.octomap.octomap", context, true);
    const YAML::Node data = yml::list(inner["data"], "world.octomap.octomap.data", context, true);
    if (data.size() > 0) {
      yml::fail(context, octomap, "octomaps are not supported (world.octomap holds data)");
    }
  }
}

/// The pose in W of an object's `header.frame_id` (the identity for W itself).
Isometry3d sceneFrame(const MoveItSceneOptions& options, const std::string& id,
                      const YAML::Node& node, const Context& context) {
  const auto& world = options.world_frames;
  if (id.empty() || std::find(world.begin(), world.end(), id) != world.end()) {
    return Isometry3d::Identity();
  }
  const auto fixed = options.fixed_frames.find(id);
  if (fixed != options.fixed_frames.end()) return fixed->second;
  const auto& moving = options.moving_frames;
  if (std::find(moving.begin(), moving.end(), id) != moving.end()) {
    yml::fail(context, node,
              "the frame '" + id + "' is a link that moves with the planned joints: the object "
              "would be attached to the robot",
              "attached objects are not supported; give the object in a frame fixed in the world");
  }
  std::string known;
  for (const std::string& f : world) known += (known.empty() ? "'" : ", '") + f + "'";
  for (const auto& f : options.fixed_frames) known += (known.empty() ? "'" : ", '") + f.first + "'";
  yml::fail(context, node, "the frame '" + id + "' is not a frame of the world",
            "the frames here are the world frame and the links fixed in it: " + known);
}

void readObject(const YAML::Node& object, size_t index, const MoveItSceneOptions& options,
                const Context& file_context, CollisionWorld& world) {
  Context context = file_context.at("world.collision_objects[" + std::to_string(index) + "]");
  if (!object.IsMap()) yml::fail(context, object, "a collision object is not a map");
  const std::string id = yml::string(yml::require(object, "id", context), "id", context);
  context = file_context.at("collision object '" + id + "'");
  if (yml::has(object, "operation")) {
    const YAML::Node op = object["operation"];
    const std::string value = lower(yml::string(op, "operation", context));
    if (value != "0" && value != "add") {
      static const char* const kNames[] = {"ADD", "REMOVE", "APPEND", "MOVE"};
      const std::string name =
          value.size() == 1 && value[0] >= '0' && value[0] <= '3' ? kNames[value[0] - '0']
                                                                  : op.Scalar();
      yml::fail(context, op, "operation " + name + " is not supported",
                "a scene file is read as a whole: only ADD (0)");
    }
  }
  Isometry3d X_WF = Isometry3d::Identity();  // the object's frame in W
  const YAML::Node header = yml::map(object["header"], "header", context, true);
  if (yml::has(header, "frame_id")) {
    const YAML::Node frame = header["frame_id"];
    const std::string id_frame = frame.IsNull() ? "" : yml::string(frame, "frame_id", context);
    X_WF = sceneFrame(options, id_frame, frame, context);
  }
  const YAML::Node planes = yml::list(object["planes"], "planes", context, true);
  if (planes.size() > 0) {
    yml::fail(context, planes, "planes are not supported");
  }
  const Isometry3d X_BP =
      X_WF *
      (yml::has(object, "pose") ? pose(object["pose"], "pose", context) : Isometry3d::Identity());

  std::vector<std::pair<ShapeDescription, Isometry3d>> shapes;
  const auto read = [&](const char* shapes_key, const char* poses_key, bool mesh) {
    const YAML::Node list = yml::list(object[shapes_key], shapes_key, context, true);
    const YAML::Node poses = yml::list(object[poses_key], poses_key, context, true);
    if (poses.size() != list.size()) {
      yml::fail(context, object,
                std::to_string(list.size()) + " " + shapes_key + " but " +
                    std::to_string(poses.size()) + " " + poses_key);
    }
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string what = std::string(shapes_key) + "[" + std::to_string(i) + "]";
      const Isometry3d X_BO =
          X_BP * pose(poses[i], std::string(poses_key) + "[" + std::to_string(i) + "]", context);
      ShapeDescription shape = mesh ? ShapeDescription::mesh(
                                          writeMesh(list[i], what, context, options.mesh_dir))
                                    : primitive(list[i], what, context);
      shapes.emplace_back(std::move(shape), X_BO);
    }
  };
  read("primitives", "primitive_poses", false);
  read("meshes", "mesh_poses", true);
  if (shapes.empty()) yml::fail(context, object, "the object has neither primitives nor meshes");
  for (size_t i = 0; i < shapes.size(); ++i) {
    Obstacle obstacle;
    obstacle.name = i == 0 ? id : id + "/" + std::to_string(i);
    obstacle.shape = std::move(shapes[i].first);
    obstacle.X_BO = shapes[i].second;
    try {
      world.add(std::move(obstacle));
    } catch (const Error& e) {
      yml::fail(context, object, e.message(), e.hint());
    }
  }
}

void readAllowedPairs(const YAML::Node& node, const Context& file_context, MoveItScene& scene) {
  const Context context = file_context.at("allowed_collision_matrix");
  const std::vector<std::string> names =
      yml::strings(yml::require(node, "entry_names", context), "entry_names", context);
  std::map<std::string, size_t> first;  // of each name, its index in entry_names
  for (size_t a = 0; a < names.size(); ++a) {
    const auto [at, inserted] = first.emplace(names[a], a);
    if (!inserted) {
      yml::fail(context, node["entry_names"][a],
                "entry_names[" + std::to_string(a) + "] names '" + names[a] +
                    "' again (entry_names[" + std::to_string(at->second) + "])",
                "each link or object is one row and one column of the matrix");
    }
  }
  const YAML::Node rows = yml::list(yml::require(node, "entry_values", context), "entry_values",
                                    context);
  if (rows.size() != names.size()) {
    yml::fail(context, rows,
              "entry_values has " + std::to_string(rows.size()) + " rows for " +
                  std::to_string(names.size()) + " entry_names");
  }
  std::vector<std::vector<bool>> values(names.size());
  for (size_t a = 0; a < names.size(); ++a) {
    const YAML::Node row = yml::list(rows[a], "entry_values[" + std::to_string(a) + "]", context);
    if (row.size() != names.size()) {
      yml::fail(context, row,
                "entry_values[" + std::to_string(a) + "] has " + std::to_string(row.size()) +
                    " values for " + std::to_string(names.size()) + " entry_names");
    }
    for (size_t b = 0; b < row.size(); ++b) {
      bool value = false;
      if (!row[b].IsScalar() || !YAML::convert<bool>::decode(row[b], value)) {
        yml::fail(context, row[b], "an entry of entry_values is not true or false");
      }
      values[a].push_back(value);
    }
  }
  for (size_t a = 0; a < names.size(); ++a) {
    for (size_t b = a + 1; b < names.size(); ++b) {
      if (values[a][b] != values[b][a]) {
        yml::fail(context, rows[a][b],
                  "entry_values is not symmetric ('" + names[a] + "', '" + names[b] + "')");
      }
      if (values[a][b]) scene.allowed_pairs.emplace_back(names[a], names[b]);
    }
  }
}

}  // namespace

namespace {

MoveItScene readMoveItScene(const std::string& text, const MoveItSceneOptions& options,
                            const std::string& source_name) {
  const YAML::Node root = yml::parse(text, source_name);
  const Context context{source_name, {}};
  if (!root.IsMap()) yml::fail(context, root, "a PlanningScene is a map (world, robot_state, ...)");
  refuseUnsupported(root, context);
  MoveItScene scene;
  scene.world.setSource(source_name);
  if (yml::has(root, "name") && !root["name"].IsNull()) {
    scene.name = yml::string(root["name"], "name", context);
  }
  const YAML::Node world = yml::require(root, "world", context);
  if (!world.IsMap()) yml::fail(context, world, "world is not a map (collision_objects, octomap)");
  const YAML::Node objects =
      yml::list(world["collision_objects"], "world.collision_objects", context, true);
  for (size_t i = 0; i < objects.size(); ++i) {
    readObject(objects[i], i, options, context, scene.world);
  }
  if (yml::has(root, "allowed_collision_matrix")) {
    readAllowedPairs(root["allowed_collision_matrix"], context, scene);
  }
  const YAML::Node robot_state = yml::map(root["robot_state"], "robot_state", context, true);
  if (yml::has(robot_state, "joint_state")) {
    yml::jointState(robot_state["joint_state"], context.at("robot_state.joint_state"),
                    scene.joint_names, scene.joint_positions);
  }
  return scene;
}

}  // namespace

MoveItScene parseMoveItScene(const std::string& text, const MoveItSceneOptions& options,
                             const std::string& source_name) {
  return yml::guarded(source_name, [&] { return readMoveItScene(text, options, source_name); });
}

MoveItScene loadMoveItScene(const std::string& path, const MoveItSceneOptions& options) {
  return parseMoveItScene(readTextFile(path), options, path);
}

AllowedCollisionMatrix allowCollisions(
    AllowedCollisionMatrix acm, const std::vector<std::pair<std::string, std::string>>& pairs,
    std::vector<std::pair<std::string, std::string>>* skipped) {
  for (const auto& [first, second] : pairs) {
    const int a = acm.find(first);
    const int b = acm.find(second);
    if (a < 0 || b < 0 || a == b) {
      if (skipped != nullptr) skipped->emplace_back(first, second);
      continue;
    }
    if (!acm.allowed(a, b)) acm.set(a, b, AllowedReason::kUser);
  }
  return acm;
}

// ----------------------------------------------------------------------------------------------
// SRDF

namespace {

AllowedReason srdfReason(const std::string& reason) {
  const std::string r = lower(reason);
  if (r == "adjacent") return AllowedReason::kAdjacent;
  if (r == "never") return AllowedReason::kNever;
  if (r == "always") return AllowedReason::kAlways;
  return AllowedReason::kUser;
}

std::string pairElement(const SrdfDisabledCollision& pair) {
  return "<disable_collisions link1=\"" + pair.link1 + "\" link2=\"" + pair.link2 +
         "\"> on line " + std::to_string(pair.line);
}

}  // namespace

AllowedCollisionMatrix parseSrdfAllowedCollisions(
    const CollisionModel& model, const std::string& text, const std::string& source_name,
    std::vector<std::pair<std::string, std::string>>* skipped, std::vector<std::string>* warnings,
    const SrdfCollisionOptions& options) {
  const SrdfModel srdf = parseSrdf(text, source_name);
  if (!model.robotName().empty() && model.robotName() != srdf.robot_name) {
    throw Error(source_name, "<robot name=\"" + srdf.robot_name + "\">",
                "the SRDF describes the robot '" + srdf.robot_name + "', not '" +
                    model.robotName() + "'");
  }
  AllowedCollisionMatrix acm = model.allowedCollisions();
  std::vector<std::string> missing;  // links the model lacks, in the order first named
  int missing_pairs = 0;
  for (const SrdfDisabledCollision& pair : srdf.disable_collisions) {
    bool known = true;
    for (const std::string& link : {pair.link1, pair.link2}) {
      if (model.isUrdfLink(link)) continue;
      if (options.strict) {
        throw Error(source_name, pairElement(pair),
                    inQuotes(link) + " is not a link of the robot " + inQuotes(model.robotName()),
                    "MoveIt skips such pairs with a warning, as cyclik does unless "
                    "SrdfCollisionOptions::strict is set");
      }
      known = false;
      if (std::find(missing.begin(), missing.end(), link) == missing.end()) {
        missing.push_back(link);
      }
    }
    if (!known) {
      ++missing_pairs;
      continue;
    }
    if (pair.link1 == pair.link2) {
      throw Error(source_name, pairElement(pair),
                  "the link " + inQuotes(pair.link1) + " is paired with itself");
    }
    const int a = acm.find(pair.link1);
    const int b = acm.find(pair.link2);
    if (a < 0 || b < 0) {  // a link without geometry
      if (skipped != nullptr) skipped->emplace_back(pair.link1, pair.link2);
      continue;
    }
    if (!acm.allowed(a, b)) acm.set(a, b, srdfReason(pair.reason));
  }
  if (warnings != nullptr) {
    warnings->insert(warnings->end(), srdf.warnings.begin(), srdf.warnings.end());
    if (missing_pairs > 0) {
      std::sort(missing.begin(), missing.end());
      std::string names;
      for (const std::string& link : missing) names += (names.empty() ? "" : ", ") + link;
      warnings->push_back(source_name + ": " + std::to_string(missing_pairs) + " of " +
                          std::to_string(srdf.disable_collisions.size()) +
                          " disable_collisions pairs name " + std::to_string(missing.size()) +
                          (missing.size() == 1 ? " link" : " links") +
                          " the URDF lacks, skipped: " + names);
    }
  }
  return acm;
}

AllowedCollisionMatrix loadSrdfAllowedCollisions(
    const CollisionModel& model, const std::string& path,
    std::vector<std::pair<std::string, std::string>>* skipped, std::vector<std::string>* warnings,
    const SrdfCollisionOptions& options) {
  return parseSrdfAllowedCollisions(model, readTextFile(path), path, skipped, warnings, options);
}

}  // namespace cyclik
