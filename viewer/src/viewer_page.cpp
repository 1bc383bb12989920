#include "viewer_page.hpp"

#include <fcl/geometry/bvh/BVH_model.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "cyclik/collision/mesh_loader.hpp"
#include "cyclik/kinematics/error.hpp"
#include "cyclik/kinematics/kinematics.hpp"

#if CYCLIK_VIEWER_HAVE_PAGE
#include "viewer_assets.hpp"
#endif

namespace cyclik::viewer {
namespace {

using nlohmann::json;

double rounded(double x) { return std::round(x * 1e5) / 1e5; }

/// x y z qx qy qz qw (three.js's quaternion order), rounded to 10 um.
void appendPose(json& out, const Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  for (int i = 0; i < 3; ++i) out.push_back(rounded(X.translation()[i]));
  out.push_back(rounded(q.x()));
  out.push_back(rounded(q.y()));
  out.push_back(rounded(q.z()));
  out.push_back(rounded(q.w()));
}

json poseJson(const Isometry3d& X) {
  json out = json::array();
  appendPose(out, X);
  return out;
}

/// The triangles of an FCL mesh (vertices scaled as loaded), listed once per geometry.
int meshIndex(const fcl::CollisionGeometryd* geometry, json& meshes,
              std::map<const fcl::CollisionGeometryd*, int>& seen) {
  const auto found = seen.find(geometry);
  if (found != seen.end()) return found->second;
  const auto* mesh = dynamic_cast<const MeshGeometry*>(geometry);
  json vertices = json::array(), triangles = json::array();
  if (mesh != nullptr) {
    for (int i = 0; i < mesh->num_vertices; ++i) {
      for (int k = 0; k < 3; ++k) vertices.push_back(rounded(mesh->vertices[i][k]));
    }
    for (int i = 0; i < mesh->num_tris; ++i) {
      for (int k = 0; k < 3; ++k) triangles.push_back(mesh->tri_indices[i][k]);
    }
  }
  meshes.push_back({{"vertices", std::move(vertices)}, {"triangles", std::move(triangles)}});
  const int index = static_cast<int>(meshes.size()) - 1;
  seen.emplace(geometry, index);
  return index;
}

json shapeJson(const ShapeDescription& shape, const fcl::CollisionGeometryd* geometry,
               json& meshes, std::map<const fcl::CollisionGeometryd*, int>& seen) {
  json out = {{"type", shapeTypeName(shape.type)}};
  switch (shape.type) {
    case ShapeType::kBox:
      out["size"] = {shape.size.x(), shape.size.y(), shape.size.z()};
      break;
    case ShapeType::kCylinder:
      out["radius"] = shape.radius;
      out["length"] = shape.length;
      break;
    case ShapeType::kSphere:
      out["radius"] = shape.radius;
      break;
    case ShapeType::kMesh:
      out["mesh"] = meshIndex(geometry, meshes, seen);
      break;
  }
  return out;
}

void checkPath(const KinematicModel& model, const std::vector<VectorXd>& path) {
  if (path.empty()) throw std::invalid_argument("the viewer's path has no state");
  for (size_t i = 0; i < path.size(); ++i) {
    if (path[i].size() != model.nq() || !path[i].allFinite()) {
      throw std::invalid_argument("state " + std::to_string(i) + " of the viewer's path has " +
                                  std::to_string(path[i].size()) +
                                  " values or some not finite; " + model.name() + " has " +
                                  std::to_string(model.nq()) + " variables");
    }
  }
}

/// The page's data: shapes, meshes, per-frame shape poses, obstacles, goals, the tool's trace.
json pageData(const CollisionModel& robot, const CollisionWorld& world,
              const std::vector<VectorXd>& path, const std::vector<Isometry3d>& goals,
              const ViewerOptions& options) {
  const KinematicModel& model = robot.kinematics();
  KinematicData data(model);
  json meshes = json::array();
  std::map<const fcl::CollisionGeometryd*, int> seen;

  json shapes = json::array();
  for (const RobotShape& s : robot.shapes()) {
    json shape = shapeJson(s.description, s.geometry.get(), meshes, seen);
    shape["link"] = robot.link(s.link).name;
    shapes.push_back(std::move(shape));
  }
  json obstacles = json::array();
  for (int i = 0; i < world.size(); ++i) {
    const Obstacle& o = world.obstacle(i);
    json shape = shapeJson(o.shape, world.geometry(i).get(), meshes, seen);
    shape["name"] = o.name;
    shape["pose"] = poseJson(o.X_BO);
    obstacles.push_back(std::move(shape));
  }

  // Frames at evenly spaced states, the first and the last included; the trace at every state.
  const int n = static_cast<int>(path.size());
  const int frames = std::max(1, std::min(n, std::max(2, options.max_frames)));
  json poses = json::array(), tips = json::array(), trace = json::array();
  for (int i = 0; i < n; ++i) {
    forwardKinematics(model, data, path[static_cast<size_t>(i)]);
    const Isometry3d X_WB = worldFromBase(robot, data);
    const Vector3d p = X_WB * data.X_BE.translation();
    for (int k = 0; k < 3; ++k) trace.push_back(rounded(p[k]));
  }
  Isometry3d X_WB0 = Isometry3d::Identity();
  for (int f = 0; f < frames; ++f) {
    const int i = frames == 1 ? 0 : static_cast<int>(std::lround(double(f) * (n - 1) / (frames - 1)));
    forwardKinematics(model, data, path[static_cast<size_t>(i)]);
    const Isometry3d X_WB = worldFromBase(robot, data);
    if (f == 0) X_WB0 = X_WB;
    json frame = json::array();
    for (size_t s = 0; s < robot.shapes().size(); ++s) {
      appendPose(frame, shapePlacement(robot, data, static_cast<int>(s)));
    }
    poses.push_back(std::move(frame));
    tips.push_back(poseJson(X_WB * data.X_BE));
  }
  json goal_poses = json::array();
  for (const Isometry3d& X_BG : goals) goal_poses.push_back(poseJson(X_WB0 * X_BG));

  json point_positions = json::array(), point_colours = json::array();
  const ViewerPoints& points = options.points;
  if (points.colours.size() != points.positions.size()) {
    throw std::invalid_argument("viewer points: " + std::to_string(points.positions.size()) +
                                " positions, " + std::to_string(points.colours.size()) +
                                " colours");
  }
  for (size_t i = 0; i < points.positions.size(); ++i) {
    const Vector3d p = X_WB0 * points.positions[i];
    for (int k = 0; k < 3; ++k) {
      point_positions.push_back(rounded(p[k]));
      point_colours.push_back(std::round(points.colours[i][k] * 1000.0) / 1000.0);
    }
  }

  return {{"title", options.title},     {"robot", robot.robotName()},
          {"length", model.length()},   {"duration", options.duration},
          {"states", n},                {"shapes", std::move(shapes)},
          {"meshes", std::move(meshes)}, {"obstacles", std::move(obstacles)},
          {"frames", std::move(poses)}, {"tips", std::move(tips)},
          {"trace", std::move(trace)},  {"goals", std::move(goal_poses)},
          {"points", {{"positions", std::move(point_positions)},
                      {"colours", std::move(point_colours)},
                      {"size", points.size}}}};
}

}  // namespace

bool viewerAvailable() { return CYCLIK_VIEWER_HAVE_PAGE != 0; }

std::string formatViewerPage(const CollisionModel& robot, const CollisionWorld& world,
                             const std::vector<VectorXd>& path,
                             const std::vector<Isometry3d>& goals, const ViewerOptions& options) {
  checkPath(robot.kinematics(), path);
  if (!viewerAvailable()) {
    throw std::runtime_error(
        "cyclik was built without the viewer's three.js: run `npm ci --prefix viewer` in the "
        "source tree (scripts/test and scripts/demo do), then build again");
  }
  std::string text = pageData(robot, world, path, goals, options).dump();
  // Inside <script>, "</" could end the element: JSON allows "<\/" for it.
  std::string safe;
  safe.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') {
      safe += "<\\/";
      ++i;
    } else {
      safe += text[i];
    }
  }
  std::string page;
#if CYCLIK_VIEWER_HAVE_PAGE
  for (const char* chunk : assets::kPagePrefix) page += chunk;
  page += safe;
  for (const char* chunk : assets::kPageSuffix) page += chunk;
#endif
  return page;
}

void saveViewerPage(const std::string& file, const CollisionModel& robot,
                    const CollisionWorld& world, const std::vector<VectorXd>& path,
                    const std::vector<Isometry3d>& goals, const ViewerOptions& options) {
  writeTextFile(file, formatViewerPage(robot, world, path, goals, options));
}

std::vector<VectorXd> loadPathCsv(const std::string& file, const KinematicModel& model) {
  std::istringstream in(readTextFile(file));
  std::string line;
  if (!std::getline(in, line)) throw Error(file, "line 1", "the path file is empty");
  std::vector<std::string> header;
  {
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) header.push_back(cell);
  }
  std::vector<int> column(static_cast<size_t>(model.nq()), -1);
  for (int v = 0; v < model.nq(); ++v) {
    const std::string name = "q_" + model.variable(v).name;
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) {
      throw Error(file, "line 1", "the header has no column " + name + " (a variable of " +
                                      model.name() + ")",
                  "a path of this robot written by cyclik plan");
    }
    column[static_cast<size_t>(v)] = static_cast<int>(it - header.begin());
  }
  std::vector<VectorXd> path;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::istringstream row(line);
    std::string cell;
    while (std::getline(row, cell, ',')) cells.push_back(cell);
    VectorXd q(model.nq());
    for (int v = 0; v < model.nq(); ++v) {
      const size_t c = static_cast<size_t>(column[static_cast<size_t>(v)]);
      const std::string where = "line " + std::to_string(number);
      if (c >= cells.size()) throw Error(file, where, "the row has no value of " + header[c]);
      try {
        size_t used = 0;
        q[v] = std::stod(cells[c], &used);
        if (used != cells[c].size() || !std::isfinite(q[v])) throw std::invalid_argument("");
      } catch (const std::exception&) {
        throw Error(file, where, "'" + cells[c] + "' in column " + header[c] + " is not a number");
      }
    }
    path.push_back(q);
  }
  if (path.empty()) throw Error(file, "line 2", "the path file has no state");
  return path;
}

}  // namespace cyclik::viewer
