#include "cyclik/collision/collision_world.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

#include "cyclik/kinematics/error.hpp"
#include "cyclik/urdf/urdf_collision.hpp"
#include "internal.hpp"
#include "utf8.hpp"

namespace cyclik {

namespace {

namespace fs = std::filesystem;
using internal::isUtf8;
using internal::printable;

std::string obstacleElement(const std::string& name, int index) {
  if (name.empty()) return "obstacles[" + std::to_string(index) + "]";
  return "obstacle '" + name + "'";
}

/// Throws unless `text`, a string of the obstacle that a scene file holds, is UTF-8.
void requireUtf8(const std::string& text, const char* what, const std::string& source,
                 const std::string& element) {
  if (!isUtf8(text)) {
    throw Error(source, element,
                std::string("the ") + what + " \"" + printable(text) + "\" is not valid UTF-8",
                "scene files hold UTF-8 text; the bytes that are not are shown as <XX>");
  }
}

}  // namespace

int CollisionWorld::find(const std::string& name) const {
  const auto it = index_.find(name);
  return it == index_.end() ? -1 : it->second;
}

int CollisionWorld::add(Obstacle obstacle) {
  requireUtf8(obstacle.name, "name", source_, obstacleElement({}, size()));
  const std::string element = obstacleElement(obstacle.name, size());
  if (obstacle.name.empty()) throw Error(source_, element, "the obstacle has no name");
  if (find(obstacle.name) >= 0) {
    throw Error(source_, element, "a second obstacle named '" + obstacle.name + "'",
                "obstacle names must be unique");
  }
  for (const std::string& link : obstacle.allowed_links) {
    requireUtf8(link, "allowed link", source_, element);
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
    requireUtf8(s.mesh_uri, "mesh uri", source_, element);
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
  index_.emplace(obstacles_.back().name, size() - 1);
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

using Json = nlohmann::json;

constexpr int kMaxJsonDepth = 64;

/// The length of the UTF-8 byte order mark `text` starts with (nlohmann's parser skips it), or 0.
size_t bomLength(const std::string& text) {
  return text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
}

/// "line L, column C" of text[offset]; columns count characters (UTF-8), not a leading BOM.
std::string lineColumn(const std::string& text, size_t offset) {
  offset = std::min(offset, text.size());
  int line = 1;
  size_t line_start = bomLength(text);
  for (size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  int column = 1;
  for (size_t i = line_start; i < offset; ++i) {
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) ++column;
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

/// nlohmann's message without its prefix ("[json.exception.parse_error.101] parse error at line
/// 1, column 2: "), the position being given otherwise.
std::string nlohmannMessage(const Json::exception& e) {
  const std::string what = e.what();
  size_t start = what.find("] ");
  start = start == std::string::npos ? 0 : start + 2;
  if (what.compare(start, 11, "parse error") == 0) {
    const size_t colon = what.find(": ", start);
    if (colon != std::string::npos) start = colon + 2;
  }
  return printable(what.substr(start));
}

/// A character iterator for nlohmann's parser that records how far the parser has read, so
/// that its events can be given a position.
class TrackedChar {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  TrackedChar(const char* at, const char** read) : at_(at), read_(read) {}
  reference operator*() const { return *at_; }
  TrackedChar& operator++() {
    *read_ = ++at_;
    return *this;
  }
  bool operator==(const TrackedChar& other) const { return at_ == other.at_; }
  bool operator!=(const TrackedChar& other) const { return at_ != other.at_; }

 private:
  const char* at_;
  const char** read_;
};

/// One step from a container to a value in it.
struct JsonStep {
  bool in_array = false;
  size_t index = 0;  // in an array
  std::string key;   // in an object

  bool operator==(const JsonStep& other) const {
    return in_array == other.in_array && (in_array ? index == other.index : key == other.key);
  }
};

/// The way from `node` to `target` (a value inside it, found by address). Recursive: documents
/// are at most 64 levels deep.
bool pathTo(const Json& node, const Json* target, std::vector<JsonStep>& path) {
  if (&node == target) return true;
  if (node.is_object()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      path.push_back(JsonStep{false, 0, it.key()});
      if (pathTo(it.value(), target, path)) return true;
      path.pop_back();
    }
  } else if (node.is_array()) {
    for (size_t i = 0; i < node.size(); ++i) {
      path.push_back(JsonStep{true, i, {}});
      if (pathTo(node[i], target, path)) return true;
      path.pop_back();
    }
  }
  return false;
}

/// One parse of a document by nlohmann::json (RFC 8259; strings UTF-8, a leading BOM skipped),
/// made stricter: duplicate keys and nesting deeper than 64 levels are errors. A SAX handler (the
/// parser with a callback is quadratic in the length of an array of objects): it builds the
/// document and follows the events to know where the parser is (the position, and the way from
/// the document to the value being read) for messages; it can record where the value at a given
/// path starts.
class JsonParse {
 public:
  JsonParse(const std::string& text, const std::string& source,
            const std::vector<JsonStep>* target = nullptr)
      : text_(text), source_(source), target_(target) {
    read_ = text.data();
    last_ = text.data() + bomLength(text);
  }

  /// @throws cyclik::Error(source, "line L, column C", message naming the way to the value)
  Json run() {
    const char* const first = text_.data();
    Json::sax_parse(TrackedChar(first, &read_), TrackedChar(first + text_.size(), &read_), this);
    return std::move(root_);
  }

  /// The offset where the value at the target path starts (run() first).
  size_t located() const { return located_; }

  // The SAX interface of nlohmann::json.
  bool null() { return value(nullptr); }
  bool boolean(bool v) { return value(v); }
  bool number_integer(Json::number_integer_t v) { return value(v); }
  bool number_unsigned(Json::number_unsigned_t v) { return value(v); }
  bool number_float(Json::number_float_t v, const Json::string_t& /*text*/) { return value(v); }
  bool string(Json::string_t& v) { return value(std::move(v)); }
  bool binary(Json::binary_t& v) { return value(std::move(v)); }
  bool start_object(std::size_t /*size*/) { return open(Json::value_t::object); }
  bool start_array(std::size_t /*size*/) { return open(Json::value_t::array); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(Json::string_t& key) {
    const size_t start = tokenStart();
    last_ = read_;
    Frame& f = frames_.back();
    const auto inserted = f.container->get_ref<Json::object_t&>().emplace(key, nullptr);
    if (!inserted.second) fail(start, "duplicate key \"" + key + "\"");
    f.step.key = key;
    f.has_key = true;
    f.member = &inserted.first->second;
    return true;
  }

  bool parse_error(std::size_t position, const std::string& /*last_token*/,
                   const Json::exception& e) {
    // A syntax error where the parser stopped; a number out of range at the number.
    const bool syntax = dynamic_cast<const Json::parse_error*>(&e) != nullptr;
    fail(syntax ? (position > 0 ? position - 1 : 0) : tokenStart(), nlohmannMessage(e));
  }

 private:
  struct Frame {
    Json* container = nullptr;
    JsonStep step;           // of the value being read in this container
    bool has_key = false;    // in an object: step.key is read, its value not yet
    Json* member = nullptr;  // in an object: where that value goes
  };

  [[noreturn]] void fail(size_t offset, const std::string& message) const {
    const std::string at = path();
    throw Error(source_, lineColumn(text_, offset),
                "invalid JSON" + (at.empty() ? std::string() : " in " + at) + ": " + message);
  }

  /// The way to the value being read: obstacles[3].name.
  std::string path() const {
    std::string out;
    for (const Frame& f : frames_) {
      if (f.step.in_array) {
        out += "[" + std::to_string(f.step.index) + "]";
      } else if (f.has_key) {
        out += (out.empty() ? "" : ".") + printable(f.step.key);
      }
    }
    return out;
  }

  /// Where the token after the previous event starts: only whitespace and the separators ',' and
  /// ':' (tokens without an event) lie between. The parser may have read one character past a
  /// number, never past the next token's first one.
  size_t tokenStart() const {
    const char* p = last_;
    const char* const end = text_.data() + text_.size();
    while (p != end &&
           (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r' || *p == ',' || *p == ':')) {
      ++p;
    }
    return static_cast<size_t>(p - text_.data());
  }

  bool atTarget() const {
    if (target_ == nullptr || frames_.size() != target_->size()) return false;
    for (size_t k = 0; k < frames_.size(); ++k) {
      if (!(frames_[k].step == (*target_)[k])) return false;
    }
    return true;
  }

  /// Puts a value that starts here into the document.
  template <typename Value>
  Json* place(Value&& v) {
    const size_t start = tokenStart();
    last_ = read_;
    if (frames_.size() > static_cast<size_t>(kMaxJsonDepth)) {
      fail(start, "nesting deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    }
    if (located_ == std::string::npos && atTarget()) located_ = start;
    if (frames_.empty()) {
      root_ = Json(std::forward<Value>(v));
      return &root_;
    }
    Frame& f = frames_.back();
    if (f.step.in_array) {
      auto& array = f.container->get_ref<Json::array_t&>();
      array.emplace_back(std::forward<Value>(v));
      return &array.back();
    }
    *f.member = Json(std::forward<Value>(v));
    return f.member;
  }

  /// A value of the innermost container is complete.
  void valueRead() {
    if (frames_.empty()) return;
    Frame& f = frames_.back();
    if (f.step.in_array) {
      ++f.step.index;
    } else {
      f.has_key = false;
    }
  }

  template <typename Value>
  bool value(Value&& v) {
    place(std::forward<Value>(v));
    valueRead();
    return true;
  }

  bool open(Json::value_t type) {
    Json* container = place(type);
    frames_.emplace_back();
    frames_.back().container = container;
    frames_.back().step.in_array = type == Json::value_t::array;
    return true;
  }

  bool close() {
    last_ = read_;
    frames_.pop_back();
    valueRead();
    return true;
  }

  const std::string& text_;
  const std::string& source_;
  const std::vector<JsonStep>* target_;
  const char* read_;  // how far the parser has read
  const char* last_;  // how far it had read at the previous event
  std::vector<Frame> frames_;
  Json root_;
  size_t located_ = std::string::npos;
};

/// A parsed document that can tell where its values are.
class JsonDocument {
 public:
  /// @throws cyclik::Error(source, "line L, column C", message) for anything but one JSON value
  JsonDocument(const std::string& text, const std::string& source)
      : text_(text), source_(source), root_(JsonParse(text, source).run()) {}

  const Json& root() const { return root_; }

  /// "line L, column C" of the first character of `value`, a value of root(). Looked up again in
  /// the text (only for messages: nlohmann::json keeps no positions).
  std::string where(const Json& value) const {
    std::vector<JsonStep> path;
    if (!pathTo(root_, &value, path)) return "position unknown";
    JsonParse again(text_, source_, &path);
    again.run();
    return lineColumn(text_, again.located());
  }

 private:
  const std::string& text_;
  const std::string& source_;
  Json root_;
};

const char* typeName(const Json& v) {
  switch (v.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::boolean:
      return "a boolean";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float:
      return "a number";
    case Json::value_t::string:
      return "a string";
    case Json::value_t::array:
      return "an array";
    case Json::value_t::object:
      return "an object";
    default:
      return "unknown";
  }
}

/// The member `key` of an object, or null.
const Json* member(const Json& object, const char* key) {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

class SceneReader {
 public:
  SceneReader(const JsonDocument& document, const SceneOptions& options, const std::string& source,
              const std::string& base_dir)
      : document_(document), options_(options), source_(source), base_dir_(base_dir) {}

  CollisionWorld read() {
    const Json& root = document_.root();
    CollisionWorld world;
    world.setSource(source_);
    if (!root.is_object()) {
      fail("document", std::string("the scene is ") + typeName(root) + ", not an object", root);
    }
    onlyKeys(root, {"cyclik_scene", "obstacles"}, "the scene");
    const Json* version = member(root, "cyclik_scene");
    if (version == nullptr) {
      fail("document", "the scene has no \"cyclik_scene\" version", root,
           "a scene file starts with {\"cyclik_scene\": 1, \"obstacles\": [...]}");
    }
    if (!version->is_number() || version->get<double>() != 1.0) {
      fail("\"cyclik_scene\"", "unsupported scene format version", *version,
           "this cyclik reads version 1");
    }
    const Json* obstacles = member(root, "obstacles");
    if (obstacles == nullptr) fail("document", "the scene has no \"obstacles\" array", root);
    if (!obstacles->is_array()) {
      fail("\"obstacles\"", "\"obstacles\" is not an array", *obstacles);
    }
    for (size_t i = 0; i < obstacles->size(); ++i) {
      readObstacle((*obstacles)[i], static_cast<int>(i), world);
    }
    return world;
  }

 private:
  [[noreturn]] void fail(const std::string& element, const std::string& message, const Json& at,
                         const std::string& hint = {}) const {
    throw Error(source_, element, message + " (" + document_.where(at) + ")", hint);
  }

  void onlyKeys(const Json& object, std::initializer_list<const char*> keys,
                const std::string& element) const {
    for (auto it = object.begin(); it != object.end(); ++it) {
      bool known = false;
      std::string list;
      for (const char* k : keys) {
        known = known || it.key() == k;
        list += (list.empty() ? "" : ", ") + std::string(k);
      }
      if (!known) {
        fail(element, "unknown key \"" + it.key() + "\"", it.value(), "the keys here are " + list);
      }
    }
  }

  double number(const Json& v, const std::string& element, const std::string& what) const {
    if (!v.is_number()) fail(element, what + " is " + typeName(v) + ", not a number", v);
    return v.get<double>();
  }

  double positive(const Json& v, const std::string& element, const std::string& what) const {
    const double x = number(v, element, what);
    if (!(x > 0.0)) fail(element, what + " must be positive", v);
    return x;
  }

  Vector3d vector3(const Json& v, const std::string& element, const std::string& what) const {
    if (!v.is_array() || v.size() != 3) fail(element, what + " must be an array of 3 numbers", v);
    return Vector3d(number(v[0], element, what), number(v[1], element, what),
                    number(v[2], element, what));
  }

  const Json& required(const Json& object, const char* key, const std::string& element,
                       const std::string& what) const {
    const Json* v = member(object, key);
    if (v == nullptr) fail(element, what + " has no \"" + key + "\"", object);
    return *v;
  }

  ShapeDescription shape(const Json& entry, const std::string& element) const {
    const char* const kinds[] = {"box", "cylinder", "sphere", "mesh"};
    const char* kind = nullptr;
    for (const char* k : kinds) {
      if (member(entry, k) != nullptr) {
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
    const Json& g = *member(entry, kind);
    const std::string what = std::string("\"") + kind + "\"";
    if (!g.is_object()) fail(element, what + " is not an object", g);
    const std::string kind_name = kind;
    if (kind_name == "box") {
      onlyKeys(g, {"size"}, element);
      const Vector3d size = vector3(required(g, "size", element, what), element, "box size");
      for (int k = 0; k < 3; ++k) {
        if (!(size[k] > 0.0)) fail(element, "box size must be positive", g);
      }
      return ShapeDescription::box(size);
    }
    if (kind_name == "cylinder") {
      onlyKeys(g, {"radius", "length"}, element);
      return ShapeDescription::cylinder(
          positive(required(g, "radius", element, what), element, "cylinder radius"),
          positive(required(g, "length", element, what), element, "cylinder length"));
    }
    if (kind_name == "sphere") {
      onlyKeys(g, {"radius"}, element);
      return ShapeDescription::sphere(
          positive(required(g, "radius", element, what), element, "sphere radius"));
    }
    onlyKeys(g, {"uri", "scale"}, element);
    const Json& uri = required(g, "uri", element, what);
    if (!uri.is_string()) fail(element, "the mesh \"uri\" is not a string", uri);
    ShapeDescription s;
    s.type = ShapeType::kMesh;
    s.mesh_uri = uri.get<std::string>();
    if (const Json* scale = member(g, "scale")) {
      s.scale = vector3(*scale, element, "mesh scale");
      for (int k = 0; k < 3; ++k) {
        if (!(s.scale[k] != 0.0)) {
          fail(element, "mesh scale factors must not be zero (a negative one mirrors)", *scale);
        }
      }
    }
    s.mesh_path = resolveResourceUri(s.mesh_uri, base_dir_, options_.package_dirs, source_,
                                     element + " mesh \"" + s.mesh_uri + "\"");
    return s;
  }

  void readObstacle(const Json& entry, int index, CollisionWorld& world) const {
    std::string element = obstacleElement({}, index);
    if (!entry.is_object()) fail(element, "the obstacle is not an object", entry);
    const Json* name = member(entry, "name");
    if (name == nullptr || !name->is_string() || name->get_ref<const std::string&>().empty()) {
      fail(element, "the obstacle has no \"name\" (a non-empty string)", entry);
    }
    element = obstacleElement(name->get<std::string>(), index);
    onlyKeys(
        entry,
        {"name", "box", "cylinder", "sphere", "mesh", "xyz", "rpy", "quaternion", "allowed_links"},
        element);
    Obstacle o;
    o.name = name->get<std::string>();
    o.shape = shape(entry, element);
    Isometry3d X = Isometry3d::Identity();
    if (const Json* xyz = member(entry, "xyz")) X.translation() = vector3(*xyz, element, "xyz");
    const Json* rpy = member(entry, "rpy");
    const Json* quaternion = member(entry, "quaternion");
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
      if (!quaternion->is_array() || quaternion->size() != 4) {
        fail(element, "quaternion must be an array of 4 numbers [w, x, y, z]", *quaternion);
      }
      const Json& wxyz = *quaternion;
      Eigen::Quaterniond q(
          number(wxyz[0], element, "quaternion w"), number(wxyz[1], element, "quaternion x"),
          number(wxyz[2], element, "quaternion y"), number(wxyz[3], element, "quaternion z"));
      if (!(q.norm() > 1e-9) || !std::isfinite(q.norm())) {
        fail(element, "the quaternion is zero", *quaternion);
      }
      X.linear() = q.normalized().toRotationMatrix();
    }
    o.X_BO = X;
    if (const Json* links = member(entry, "allowed_links")) {
      if (!links->is_array()) {
        fail(element, "\"allowed_links\" is not an array of link names", *links);
      }
      for (const Json& link : *links) {
        if (!link.is_string() || link.get_ref<const std::string&>().empty()) {
          fail(element, "\"allowed_links\" holds something other than a link name", link);
        }
        o.allowed_links.push_back(link.get<std::string>());
      }
    }
    if (world.find(o.name) >= 0) {
      fail(element, "a second obstacle named '" + o.name + "'", entry,
           "obstacle names must be unique");
    }
    world.add(std::move(o));
  }

  const JsonDocument& document_;
  const SceneOptions& options_;
  const std::string& source_;
  const std::string& base_dir_;
};

using OrderedJson = nlohmann::ordered_json;  // keys in the order written

OrderedJson vectorJson(const double* v, int n) {
  OrderedJson out = OrderedJson::array();
  for (int k = 0; k < n; ++k) out.push_back(v[k] == 0.0 ? 0.0 : v[k]);  // no "-0.0"
  return out;
}

}  // namespace

CollisionWorld parseScene(const std::string& text, const SceneOptions& options,
                          const std::string& source_name, const std::string& base_dir) {
  const JsonDocument document(text, source_name);
  return SceneReader(document, options, source_name, base_dir).read();
}

CollisionWorld loadScene(const std::string& path, const SceneOptions& options) {
  const std::string text = readTextFile(path);
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  return parseScene(text, options, path, absolute.parent_path().string());
}

std::string formatScene(const CollisionWorld& world) {
  // One obstacle a line. Its strings are UTF-8 (add() checks), so dump() cannot throw.
  std::string out = "{\n  \"cyclik_scene\": 1,\n  \"obstacles\": [";
  for (int i = 0; i < world.size(); ++i) {
    const Obstacle& o = world.obstacle(i);
    OrderedJson entry;
    entry["name"] = o.name;
    const ShapeDescription& s = o.shape;
    switch (s.type) {
      case ShapeType::kBox:
        entry["box"]["size"] = vectorJson(s.size.data(), 3);
        break;
      case ShapeType::kCylinder:
        entry["cylinder"]["radius"] = s.radius;
        entry["cylinder"]["length"] = s.length;
        break;
      case ShapeType::kSphere:
        entry["sphere"]["radius"] = s.radius;
        break;
      case ShapeType::kMesh:
        entry["mesh"]["uri"] = s.mesh_uri;
        entry["mesh"]["scale"] = vectorJson(s.scale.data(), 3);
        break;
    }
    const Vector3d p = o.X_BO.translation();
    Eigen::Quaterniond q(o.X_BO.linear());
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    const double wxyz[4] = {q.w(), q.x(), q.y(), q.z()};
    entry["xyz"] = vectorJson(p.data(), 3);
    entry["quaternion"] = vectorJson(wxyz, 4);
    if (!o.allowed_links.empty()) entry["allowed_links"] = o.allowed_links;
    out += (i == 0 ? "\n    " : ",\n    ") + entry.dump();
  }
  out += world.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return out;
}

void saveScene(const CollisionWorld& world, const std::string& path) {
  writeTextFile(path, formatScene(world));
}

}  // namespace cyclik
