#include "cyclik/collision/collision_world.hpp"

#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include "cyclik/kinematics/error.hpp"
#include "internal.hpp"
#include "json.hpp"

namespace cyclik {

namespace {

namespace fs = std::filesystem;
using internal::JsonValue;

std::string obstacleElement(const std::string& name, int index) {
  if (name.empty()) return "obstacles[" + std::to_string(index) + "]";
  return "obstacle '" + name + "'";
}

}  // namespace

int CollisionWorld::find(const std::string& name) const {
  for (size_t i = 0; i < obstacles_.size(); ++i) {
    if (obstacles_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int CollisionWorld::add(Obstacle obstacle) {
  const std::string element = obstacleElement(obstacle.name, size());
  if (obstacle.name.empty()) throw Error(source_, element, "the obstacle has no name");
  if (find(obstacle.name) >= 0) {
    throw Error(source_, element, "a second obstacle named '" + obstacle.name + "'",
                "obstacle names must be unique");
  }
  if (!obstacle.X_BO.matrix().allFinite()) throw Error(source_, element, "the pose is not finite");
  const Matrix3d R = obstacle.X_BO.linear();
  if (!(R.transpose() * R).isApprox(Matrix3d::Identity(), 1e-9) || R.determinant() < 0.0) {
    throw Error(source_, element, "the pose's rotation is not a rotation matrix");
  }
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  if (obstacle.shape.type == ShapeType::kMesh) {
    ShapeDescription& s = obstacle.shape;
    if (s.mesh_path.empty()) s.mesh_path = s.mesh_uri;
    if (s.mesh_uri.empty()) s.mesh_uri = s.mesh_path;
    if (s.mesh_path.empty()) throw Error(source_, element, "the mesh has no file");
    // Share a mesh of the same file and scale with an earlier obstacle.
    for (size_t i = 0; i < obstacles_.size() && !geometry; ++i) {
      const ShapeDescription& other = obstacles_[i].shape;
      if (other.type == ShapeType::kMesh && other.mesh_path == s.mesh_path &&
          other.scale == s.scale) {
        geometry = geometries_[i];
      }
    }
    if (!geometry) {
      internal::MeshCache cache;
      geometry = cache.get(s.mesh_path, s.scale, source_, element);
    }
  } else {
    geometry = internal::makePrimitive(obstacle.shape, source_, element);
  }
  obstacles_.push_back(std::move(obstacle));
  geometries_.push_back(std::move(geometry));
  return size() - 1;
}

int CollisionWorld::addBox(const std::string& name, const Vector3d& size, const Isometry3d& X_BO) {
  return add(Obstacle{name, ShapeDescription::box(size), X_BO, {}});
}

int CollisionWorld::addCylinder(const std::string& name, double radius, double length,
                                const Isometry3d& X_BO) {
  return add(Obstacle{name, ShapeDescription::cylinder(radius, length), X_BO, {}});
}

int CollisionWorld::addSphere(const std::string& name, double radius, const Isometry3d& X_BO) {
  return add(Obstacle{name, ShapeDescription::sphere(radius), X_BO, {}});
}

int CollisionWorld::addMesh(const std::string& name, const std::string& path, const Vector3d& scale,
                            const Isometry3d& X_BO) {
  return add(Obstacle{name, ShapeDescription::mesh(path, scale), X_BO, {}});
}

// ----------------------------------------------------------------------------------------------
// Scene files

namespace {

class SceneReader {
 public:
  SceneReader(const SceneOptions& options, const std::string& source, const std::string& base_dir)
      : options_(options), source_(source), base_dir_(base_dir) {}

  CollisionWorld read(const JsonValue& root) {
    CollisionWorld world;
    world.setSource(source_);
    if (root.type != JsonValue::Type::kObject) {
      fail("document",
           "the scene is " + std::string(internal::jsonTypeName(root.type)) + ", not an object",
           root);
    }
    onlyKeys(root, {"cyclik_scene", "obstacles"}, "the scene");
    const JsonValue* version = root.find("cyclik_scene");
    if (version == nullptr) {
      fail("document", "the scene has no \"cyclik_scene\" version", root,
           "a scene file starts with {\"cyclik_scene\": 1, \"obstacles\": [...]}");
    }
    if (version->type != JsonValue::Type::kNumber || version->number != 1.0) {
      fail("\"cyclik_scene\"", "unsupported scene format version", *version,
           "this cyclik reads version 1");
    }
    const JsonValue* obstacles = root.find("obstacles");
    if (obstacles == nullptr) fail("document", "the scene has no \"obstacles\" array", root);
    if (obstacles->type != JsonValue::Type::kArray) {
      fail("\"obstacles\"", "\"obstacles\" is not an array", *obstacles);
    }
    for (size_t i = 0; i < obstacles->array.size(); ++i) {
      readObstacle(obstacles->array[i], static_cast<int>(i), world);
    }
    return world;
  }

 private:
  [[noreturn]] void fail(const std::string& element, const std::string& message,
                         const JsonValue& at, const std::string& hint = {}) const {
    throw Error(source_, element,
                message + " (line " + std::to_string(at.line) + ", column " +
                    std::to_string(at.column) + ")",
                hint);
  }

  void onlyKeys(const JsonValue& object, std::initializer_list<const char*> keys,
                const std::string& element) const {
    for (const auto& member : object.object) {
      bool known = false;
      std::string list;
      for (const char* k : keys) {
        known = known || member.first == k;
        list += (list.empty() ? "" : ", ") + std::string(k);
      }
      if (!known) {
        fail(element, "unknown key \"" + member.first + "\"", member.second,
             "the keys here are " + list);
      }
    }
  }

  double number(const JsonValue& v, const std::string& element, const std::string& what) const {
    if (v.type != JsonValue::Type::kNumber) {
      fail(element, what + " is " + internal::jsonTypeName(v.type) + ", not a number", v);
    }
    return v.number;
  }

  double positive(const JsonValue& v, const std::string& element, const std::string& what) const {
    const double x = number(v, element, what);
    if (!(x > 0.0)) fail(element, what + " must be positive", v);
    return x;
  }

  Vector3d vector3(const JsonValue& v, const std::string& element, const std::string& what) const {
    if (v.type != JsonValue::Type::kArray || v.array.size() != 3) {
      fail(element, what + " must be an array of 3 numbers", v);
    }
    return Vector3d(number(v.array[0], element, what), number(v.array[1], element, what),
                    number(v.array[2], element, what));
  }

  const JsonValue& member(const JsonValue& object, const char* key, const std::string& element,
                          const std::string& what) const {
    const JsonValue* v = object.find(key);
    if (v == nullptr) fail(element, what + " has no \"" + key + "\"", object);
    return *v;
  }

  ShapeDescription shape(const JsonValue& entry, const std::string& element) const {
    const char* const kinds[] = {"box", "cylinder", "sphere", "mesh"};
    const char* kind = nullptr;
    for (const char* k : kinds) {
      if (entry.find(k) != nullptr) {
        if (kind != nullptr) {
          fail(element, std::string("the obstacle has two geometries, ") + kind + " and " + k,
               entry);
        }
        kind = k;
      }
    }
    if (kind == nullptr) {
      fail(element, "the obstacle has no geometry", entry,
           "give one of \"box\", \"cylinder\", \"sphere\", \"mesh\"");
    }
    const JsonValue& g = *entry.find(kind);
    const std::string what = std::string("\"") + kind + "\"";
    if (g.type != JsonValue::Type::kObject) fail(element, what + " is not an object", g);
    const std::string kind_name = kind;
    if (kind_name == "box") {
      onlyKeys(g, {"size"}, element);
      const Vector3d size = vector3(member(g, "size", element, what), element, "box size");
      for (int k = 0; k < 3; ++k) {
        if (!(size[k] > 0.0)) fail(element, "box size must be positive", g);
      }
      return ShapeDescription::box(size);
    }
    if (kind_name == "cylinder") {
      onlyKeys(g, {"radius", "length"}, element);
      return ShapeDescription::cylinder(
          positive(member(g, "radius", element, what), element, "cylinder radius"),
          positive(member(g, "length", element, what), element, "cylinder length"));
    }
    if (kind_name == "sphere") {
      onlyKeys(g, {"radius"}, element);
      return ShapeDescription::sphere(
          positive(member(g, "radius", element, what), element, "sphere radius"));
    }
    onlyKeys(g, {"uri", "scale"}, element);
    const JsonValue& uri = member(g, "uri", element, what);
    if (uri.type != JsonValue::Type::kString)
      fail(element, "the mesh \"uri\" is not a string", uri);
    ShapeDescription s;
    s.type = ShapeType::kMesh;
    s.mesh_uri = uri.string;
    if (const JsonValue* scale = g.find("scale")) {
      s.scale = vector3(*scale, element, "mesh scale");
      for (int k = 0; k < 3; ++k) {
        if (!(s.scale[k] > 0.0)) fail(element, "mesh scale must be positive", *scale);
      }
    }
    s.mesh_path = resolveResourceUri(s.mesh_uri, base_dir_, options_.package_dirs, source_,
                                     element + " mesh \"" + s.mesh_uri + "\"");
    return s;
  }

  void readObstacle(const JsonValue& entry, int index, CollisionWorld& world) const {
    std::string element = obstacleElement({}, index);
    if (entry.type != JsonValue::Type::kObject)
      fail(element, "the obstacle is not an object", entry);
    const JsonValue* name = entry.find("name");
    if (name == nullptr || name->type != JsonValue::Type::kString || name->string.empty()) {
      fail(element, "the obstacle has no \"name\" (a non-empty string)", entry);
    }
    element = obstacleElement(name->string, index);
    onlyKeys(
        entry,
        {"name", "box", "cylinder", "sphere", "mesh", "xyz", "rpy", "quaternion", "allowed_links"},
        element);
    Obstacle o;
    o.name = name->string;
    o.shape = shape(entry, element);
    Isometry3d X = Isometry3d::Identity();
    if (const JsonValue* xyz = entry.find("xyz")) X.translation() = vector3(*xyz, element, "xyz");
    const JsonValue* rpy = entry.find("rpy");
    const JsonValue* quaternion = entry.find("quaternion");
    if (rpy != nullptr && quaternion != nullptr) {
      fail(element, "the obstacle has both \"rpy\" and \"quaternion\"", entry);
    }
    if (rpy != nullptr) {
      const Vector3d a = vector3(*rpy, element, "rpy");
      X.linear() = (Eigen::AngleAxisd(a.z(), Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(a.y(), Vector3d::UnitY()) *
                    Eigen::AngleAxisd(a.x(), Vector3d::UnitX()))
                       .toRotationMatrix();
    }
    if (quaternion != nullptr) {
      if (quaternion->type != JsonValue::Type::kArray || quaternion->array.size() != 4) {
        fail(element, "quaternion must be an array of 4 numbers [w, x, y, z]", *quaternion);
      }
      Eigen::Quaterniond q(number(quaternion->array[0], element, "quaternion w"),
                           number(quaternion->array[1], element, "quaternion x"),
                           number(quaternion->array[2], element, "quaternion y"),
                           number(quaternion->array[3], element, "quaternion z"));
      if (!(q.norm() > 1e-9) || !std::isfinite(q.norm())) {
        fail(element, "the quaternion is zero", *quaternion);
      }
      X.linear() = q.normalized().toRotationMatrix();
    }
    o.X_BO = X;
    if (const JsonValue* links = entry.find("allowed_links")) {
      if (links->type != JsonValue::Type::kArray) {
        fail(element, "\"allowed_links\" is not an array of link names", *links);
      }
      for (const JsonValue& link : links->array) {
        if (link.type != JsonValue::Type::kString || link.string.empty()) {
          fail(element, "\"allowed_links\" holds something other than a link name", link);
        }
        o.allowed_links.push_back(link.string);
      }
    }
    if (world.find(o.name) >= 0) {
      fail(element, "a second obstacle named '" + o.name + "'", entry,
           "obstacle names must be unique");
    }
    world.add(std::move(o));
  }

  const SceneOptions& options_;
  const std::string& source_;
  const std::string& base_dir_;
};

std::string vectorJson(const double* v, int n) {
  std::string out = "[";
  for (int k = 0; k < n; ++k) {
    if (k > 0) out += ", ";
    out += internal::formatJsonNumber(v[k] == 0.0 ? 0.0 : v[k]);  // no "-0"
  }
  return out + "]";
}

}  // namespace

CollisionWorld parseScene(const std::string& text, const SceneOptions& options,
                          const std::string& source_name, const std::string& base_dir) {
  const JsonValue root = internal::parseJson(text, source_name);
  return SceneReader(options, source_name, base_dir).read(root);
}

CollisionWorld loadScene(const std::string& path, const SceneOptions& options) {
  const std::string text = readTextFile(path);
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  return parseScene(text, options, path, absolute.parent_path().string());
}

std::string formatScene(const CollisionWorld& world) {
  std::string out = "{\n  \"cyclik_scene\": 1,\n  \"obstacles\": [";
  for (int i = 0; i < world.size(); ++i) {
    const Obstacle& o = world.obstacle(i);
    out += i == 0 ? "\n" : ",\n";
    out += "    {\"name\": " + internal::formatJsonString(o.name) + ", ";
    const ShapeDescription& s = o.shape;
    switch (s.type) {
      case ShapeType::kBox:
        out += "\"box\": {\"size\": " + vectorJson(s.size.data(), 3) + "}";
        break;
      case ShapeType::kCylinder:
        out += "\"cylinder\": {\"radius\": " + internal::formatJsonNumber(s.radius) +
               ", \"length\": " + internal::formatJsonNumber(s.length) + "}";
        break;
      case ShapeType::kSphere:
        out += "\"sphere\": {\"radius\": " + internal::formatJsonNumber(s.radius) + "}";
        break;
      case ShapeType::kMesh:
        out += "\"mesh\": {\"uri\": " + internal::formatJsonString(s.mesh_uri) +
               ", \"scale\": " + vectorJson(s.scale.data(), 3) + "}";
        break;
    }
    const Vector3d p = o.X_BO.translation();
    Eigen::Quaterniond q(o.X_BO.linear());
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    const double wxyz[4] = {q.w(), q.x(), q.y(), q.z()};
    out +=
        ",\n     \"xyz\": " + vectorJson(p.data(), 3) + ", \"quaternion\": " + vectorJson(wxyz, 4);
    if (!o.allowed_links.empty()) {
      out += ", \"allowed_links\": [";
      for (size_t k = 0; k < o.allowed_links.size(); ++k) {
        out += (k > 0 ? ", " : "") + internal::formatJsonString(o.allowed_links[k]);
      }
      out += "]";
    }
    out += "}";
  }
  out += world.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return out;
}

void saveScene(const CollisionWorld& world, const std::string& path) {
  const std::string text = formatScene(world);
  errno = 0;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    const int error = errno;
    throw Error(path, {},
                "cannot write the file" +
                    (error != 0 ? ": " + std::generic_category().message(error) : std::string()));
  }
  out << text;
  out.close();
  if (!out) throw Error(path, {}, "cannot write the file");
}

}  // namespace cyclik
