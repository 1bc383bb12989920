#pragma once

// Reading ROS message YAML (MoveIt's PlanningScene, MotionPlanRequest) with yaml-cpp: a key, a
// number, a string, a list, each failure a cyclik::Error naming the file, the entry (`where`,
// e.g. "collision object 'table'") and the YAML line and column (yaml-cpp's Mark). Private to
// the libraries that link yaml-cpp (cyclik::collision, cyclik::planners); header-only.

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cyclik/kinematics/error.hpp"
#include "utf8.hpp"

namespace cyclik::internal::yaml {

/// The file and the entry being read, for errors.
struct Context {
  std::string source;
  std::string where;

  Context at(std::string what) const { return Context{source, std::move(what)}; }
};

/// "line L, column C" of a node (yaml-cpp counts from 0; this from 1).
inline std::string position(const YAML::Mark& mark) {
  if (mark.is_null()) return "unknown line";
  return "line " + std::to_string(mark.line + 1) + ", column " + std::to_string(mark.column + 1);
}

[[noreturn]] inline void fail(const Context& context, const YAML::Node& node,
                              const std::string& message, const std::string& hint = {}) {
  const std::string at = position(node.Mark());
  throw Error(context.source, context.where.empty() ? at : context.where + " (" + at + ")", message,
              hint);
}

/// The lists and maps a file may nest (a PlanningScene's deepest entry, a triangle's
/// vertex_indices, is 5 maps and 4 lists deep): yaml-cpp reads nesting recursively.
constexpr int kMaxDepth = 64;

/// What yaml-cpp's tree does not show, checked on the parser's events before the tree is built:
/// an alias (yaml-cpp shares the anchored node, which the readers expand once per alias: a
/// small file of aliases of aliases becomes millions of objects), a key given twice in a map
/// (the tree keeps the first one), a second document (YAML::Load reads the first), a key that
/// is not a scalar, and nesting deeper than kMaxDepth. MoveIt writes none of these. Each is a
/// cyclik::Error naming the entry (a path such as world.collision_objects[2].id) and the line.
class StructureCheck : public YAML::EventHandler {
 public:
  StructureCheck(const std::string& text, const std::string& source)
      : text_(text), source_(source) {}

  /// Reads every document of the text. @throws cyclik::Error.
  void run() {
    std::istringstream stream(text_);
    YAML::Parser parser(stream);
    try {
      while (parser.HandleNextDocument(*this)) {
      }
    } catch (const YAML::ParserException& e) {
      throw Error(source_, position(e.mark), "not valid YAML: " + e.msg);
    }
  }

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1) {
      throw Error(source_, position(mark),
                  "the file holds a second YAML document (from its '---'); it would not be read",
                  "a MoveIt file is one document: split it in two files");
    }
  }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { scalar(mark, "~"); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    const std::string here = path();
    std::string name;  // the alias as written: '*' and the anchor's name
    const size_t begin = mark.pos < 0 ? text_.size() : static_cast<size_t>(mark.pos);
    for (size_t i = begin; i < text_.size() && i < begin + 64; ++i) {
      const char c = text_[i];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == ',' || c == ']' || c == '}') {
        break;
      }
      name += c;
    }
    throw Error(source_, entry(here, mark),
                "the alias '" + printable(name) + "' is not read: YAML aliases are refused",
                "MoveIt never writes anchors and aliases; write the entry out in full");
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string& value) override {
    scalar(mark, value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    open(mark, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    open(mark, true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Level {
    bool map = false;
    std::string path;                  // of this list or map
    size_t index = 0;                  // of the next item of a list
    bool key_next = true;              // of a map: a key comes next (else its value)
    std::string key;                   // of a map: the key whose value comes next
    std::map<std::string, int> lines;  // of a map: its keys, at their lines (from 1)
  };

  /// The path of the node that comes next: "world.collision_objects[2]", "" for the root.
  std::string path() const {
    if (levels_.empty()) return {};
    const Level& level = levels_.back();
    if (!level.map) return level.path + "[" + std::to_string(level.index) + "]";
    return level.path.empty() ? level.key : level.path + "." + level.key;
  }

  static std::string entry(const std::string& path, const YAML::Mark& mark) {
    return (path.empty() ? "the top level" : printable(path)) + " (" + position(mark) + ")";
  }

  /// A scalar or a null: a key of the map being read, or a value.
  void scalar(const YAML::Mark& mark, const std::string& value) {
    if (levels_.empty() || !levels_.back().map || !levels_.back().key_next) return next();
    Level& level = levels_.back();
    const auto [at, inserted] = level.lines.emplace(value, mark.line + 1);
    if (!inserted) {
      throw Error(source_, entry(level.path, mark),
                  "the key '" + printable(value) + "' is given twice (first at line " +
                      std::to_string(at->second) + "); the second would not be read");
    }
    level.key = value;
    level.key_next = false;
  }

  /// After a value: the next item of a list, or the next key of a map.
  void next() {
    if (levels_.empty()) return;
    Level& level = levels_.back();
    level.key_next = true;
    ++level.index;
  }

  /// The start of a list or a map.
  void open(const YAML::Mark& mark, bool map) {
    if (!levels_.empty() && levels_.back().map && levels_.back().key_next) {
      throw Error(source_, entry(levels_.back().path, mark),
                  "a key is a list or a map, not a scalar");
    }
    if (static_cast<int>(levels_.size()) >= kMaxDepth) {
      throw Error(source_, entry(path(), mark),
                  "the YAML nests deeper than " + std::to_string(kMaxDepth) + " lists and maps");
    }
    Level level;
    level.map = map;
    level.path = path();
    levels_.push_back(std::move(level));
  }

  void close() {
    levels_.pop_back();
    next();
  }

  const std::string& text_;
  const std::string& source_;
  int documents_ = 0;
  std::vector<Level> levels_;
};

/// The whole text as YAML, one document without aliases, duplicate keys or deep nesting
/// (StructureCheck). @throws cyclik::Error with yaml-cpp's message and position.
inline YAML::Node parse(const std::string& text, const std::string& source) {
  StructureCheck(text, source).run();
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw Error(source, position(e.mark), "not valid YAML: " + e.msg);
  }
}

/// read(), with any yaml-cpp exception it lets through (a subscript of an unexpected node kind)
/// turned into a cyclik::Error naming `source` and the position.
template <typename Read>
auto guarded(const std::string& source, Read read) -> decltype(read()) {
  try {
    return read();
  } catch (const YAML::Exception& e) {
    throw Error(source, position(e.mark), "unexpected YAML structure: " + e.msg);
  }
}

/// True if `node` is a map holding `key`.
inline bool has(const YAML::Node& node, const char* key) {
  return node.IsMap() && node[key].IsDefined();
}

/// node[key], which must exist.
inline YAML::Node require(const YAML::Node& node, const char* key, const Context& context) {
  if (!node.IsMap()) fail(context, node, "expected a map with the key '" + std::string(key) + "'");
  const YAML::Node child = node[key];
  if (!child.IsDefined()) fail(context, node, "the key '" + std::string(key) + "' is missing");
  return child;
}

/// A finite number.
inline double number(const YAML::Node& node, const std::string& what, const Context& context) {
  if (!node.IsScalar()) fail(context, node, what + " is not a number");
  double value = 0.0;
  if (!YAML::convert<double>::decode(node, value)) {
    fail(context, node, what + " is not a number: '" + node.Scalar() + "'");
  }
  if (!std::isfinite(value)) fail(context, node, what + " is not finite");
  return value;
}

/// A string of UTF-8 text (not a `!!binary` scalar, whose text is base64).
inline std::string string(const YAML::Node& node, const std::string& what,
                          const Context& context) {
  if (!node.IsScalar()) fail(context, node, what + " is not a string");
  if (node.Tag() == "tag:yaml.org,2002:binary") {
    fail(context, node, what + " is a !!binary scalar, not text",
         "MoveIt writes names as plain strings");
  }
  if (!isUtf8(node.Scalar())) {
    fail(context, node, what + " \"" + printable(node.Scalar()) + "\" is not valid UTF-8",
         "MoveIt files hold UTF-8 text; the bytes that are not are shown as <XX>");
  }
  return node.Scalar();
}

/// A list (a YAML sequence; `null` or a missing key counts as empty where `optional`).
inline YAML::Node list(const YAML::Node& node, const std::string& what, const Context& context,
                       bool optional = false) {
  if (optional && (!node.IsDefined() || node.IsNull())) return YAML::Node(YAML::NodeType::Sequence);
  if (!node.IsSequence()) fail(context, node, what + " is not a list");
  return node;
}

/// A map (`null` or a missing key counts as an empty map where `optional`).
inline YAML::Node map(const YAML::Node& node, const std::string& what, const Context& context,
                      bool optional = false) {
  if (optional && (!node.IsDefined() || node.IsNull())) return YAML::Node(YAML::NodeType::Map);
  if (!node.IsMap()) fail(context, node, what + " is not a map");
  return node;
}

/// A list of numbers; of `size` of them unless size < 0.
inline std::vector<double> numbers(const YAML::Node& node, const std::string& what,
                                   const Context& context, int size = -1) {
  list(node, what, context);
  if (size >= 0 && static_cast<int>(node.size()) != size) {
    fail(context, node,
         what + " has " + std::to_string(node.size()) + " numbers, not " + std::to_string(size));
  }
  std::vector<double> values;
  for (size_t i = 0; i < node.size(); ++i) {
    values.push_back(number(node[i], what + "[" + std::to_string(i) + "]", context));
  }
  return values;
}

inline std::vector<std::string> strings(const YAML::Node& node, const std::string& what,
                                        const Context& context) {
  list(node, what, context);
  std::vector<std::string> values;
  for (size_t i = 0; i < node.size(); ++i) {
    values.push_back(string(node[i], what + "[" + std::to_string(i) + "]", context));
  }
  return values;
}

/// A ROS sensor_msgs/JointState's `name` and `position` lists, of the same length.
inline void jointState(const YAML::Node& node, const Context& context,
                       std::vector<std::string>& names, std::vector<double>& positions) {
  names = strings(require(node, "name", context), "name", context);
  positions = numbers(require(node, "position", context), "position", context);
  if (names.size() != positions.size()) {
    fail(context, node,
         "the joint state has " + std::to_string(names.size()) + " names and " +
             std::to_string(positions.size()) + " positions");
  }
}

}  // namespace cyclik::internal::yaml
