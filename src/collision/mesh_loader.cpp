#include "cyclik/collision/mesh_loader.hpp"

#include <assimp/BaseImporter.h>
#include <assimp/MemoryIOWrapper.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <utility>
#include <vector>

#include "cyclik/kinematics/error.hpp"

namespace cyclik {
namespace {

namespace fs = std::filesystem;

/// The formats cyclik reads. Every other one is refused before assimp sees the file: assimp
/// 5.2's other readers (PLY first) hang, abort or crash on bad files.
enum class MeshFormat { kStl, kCollada, kObj };

struct FormatInfo {
  MeshFormat format;
  const char* extension;  // lower case, without the dot; also assimp's key for its reader
  const char* name;
};

constexpr FormatInfo kFormats[] = {{MeshFormat::kStl, "stl", "STL"},
                                   {MeshFormat::kCollada, "dae", "COLLADA"},
                                   {MeshFormat::kObj, "obj", "Wavefront OBJ"}};

constexpr const char* kFormatsHint =
    "cyclik reads STL (ASCII or binary, .stl), COLLADA (.dae) and Wavefront OBJ (.obj) meshes; "
    "convert the file to one of them (e.g. with MeshLab or `assimp export`)";

constexpr const char* kTruncatedHint =
    "the file was cut short (an interrupted copy or download?); export it again";

bool startsWith(std::string_view text, std::string_view prefix) {
  return text.substr(0, prefix.size()) == prefix;
}

bool isBlank(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

/// `text` without its leading UTF-8 byte order mark and white space.
std::string_view skipBlank(std::string_view text) {
  if (startsWith(text, "\xEF\xBB\xBF")) text.remove_prefix(3);
  while (!text.empty() && isBlank(text.front())) text.remove_prefix(1);
  return text;
}

/// The offset of the first control character that text does not hold (NUL, ESC, ...), or npos.
size_t firstBinaryByte(std::string_view bytes) {
  for (size_t k = 0; k < bytes.size(); ++k) {
    const auto c = static_cast<unsigned char>(bytes[k]);
    if (c < 0x20 && !isBlank(static_cast<char>(c))) return k;
  }
  return std::string_view::npos;
}

/// A short printable excerpt of `bytes`, non-printable bytes written as \xNN.
std::string excerpt(std::string_view bytes, size_t count = 16) {
  std::string out;
  for (const char c : bytes.substr(0, count)) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7F) {
      out += c;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", u);
      out += hex;
    }
  }
  return out;
}

/// The length of the XML declaration, processing instruction, comment, CDATA section or
/// DOCTYPE (with its internal subset) that `text` begins with, or npos when it is not closed.
size_t markupLength(std::string_view text) {
  const auto past = [&](std::string_view end, size_t from) {
    const size_t at = text.find(end, from);
    return at == std::string_view::npos ? at : at + end.size();
  };
  if (startsWith(text, "<?")) return past("?>", 2);
  if (startsWith(text, "<!--")) return past("-->", 4);
  if (startsWith(text, "<![CDATA[")) return past("]]>", 9);
  const size_t subset = text.find_first_of("[>");
  if (subset == std::string_view::npos || text[subset] == '>') return past(">", 2);
  const size_t subset_end = past("]", subset);
  return subset_end == std::string_view::npos ? subset_end : past(">", subset_end);
}

/// The name of the root element of an XML document (after the declaration, comments and a
/// DOCTYPE); nothing when `bytes` do not begin as XML does, an empty name when they end
/// before the root element's name does.
std::optional<std::string> xmlRootName(std::string_view bytes) {
  std::string_view text = skipBlank(bytes);
  if (!startsWith(text, "<")) return std::nullopt;
  while (startsWith(text, "<?") || startsWith(text, "<!")) {
    const size_t length = markupLength(text);
    if (length == std::string_view::npos) return std::string();
    text = skipBlank(text.substr(length));
  }
  if (!startsWith(text, "<")) return text.empty() ? std::optional<std::string>("") : std::nullopt;
  size_t n = 1;
  while (n < text.size() && !isBlank(text[n]) && text[n] != '>' && text[n] != '/') ++n;
  if (n == text.size()) return std::string();
  return std::string(text.substr(1, n - 1));
}

/// The triangle count a binary STL's header announces, and the file size that follows from it.
struct BinaryStlHeader {
  uint32_t triangles = 0;
  uint64_t expected_bytes = 0;
};

BinaryStlHeader binaryStlHeader(std::string_view bytes) {
  BinaryStlHeader header;
  std::memcpy(&header.triangles, bytes.data() + 80, sizeof header.triangles);  // little endian
  header.expected_bytes = 84 + 50 * static_cast<uint64_t>(header.triangles);
  return header;
}

bool isBinaryStl(std::string_view bytes) {
  return bytes.size() >= 84 && binaryStlHeader(bytes).expected_bytes == bytes.size();
}

/// The first statement of a text (its first word that is not blank or in a `#` comment).
std::string_view firstStatement(std::string_view text, size_t& line) {
  line = 1;
  size_t k = 0;
  while (k < text.size()) {
    if (text[k] == '\n') {
      ++line;
      ++k;
    } else if (isBlank(text[k])) {
      ++k;
    } else if (text[k] == '#') {
      while (k < text.size() && text[k] != '\n') ++k;
    } else {
      size_t end = k;
      while (end < text.size() && !isBlank(text[end])) ++end;
      return text.substr(k, end - k);
    }
  }
  return {};
}

bool isObjStatement(std::string_view word) {
  static constexpr std::string_view kStatements[] = {"v", "vt", "vn", "vp", "f",      "l",
                                                     "p", "o",  "g",  "s",  "mtllib", "usemtl"};
  return std::find(std::begin(kStatements), std::end(kStatements), word) != std::end(kStatements);
}

/// What `bytes` hold, when it is a format recognised by its first bytes ("a PLY file"), or
/// empty. Only used to say what was found instead of the expected format.
std::string recognisedFormat(std::string_view bytes) {
  const std::string_view text = skipBlank(bytes);
  if (startsWith(text, "ply\n") || startsWith(text, "ply\r")) return "a PLY file";
  if (startsWith(bytes, "glTF")) return "a binary glTF file";
  if (startsWith(bytes, "PK\x03\x04")) return "a ZIP archive";
  if (isBinaryStl(bytes)) return "a binary STL";
  const bool text_only = firstBinaryByte(bytes) == std::string_view::npos;
  if (startsWith(text, "solid") && text_only) return "an ASCII STL";
  const std::optional<std::string> root = xmlRootName(bytes);
  if (root && root->empty()) return "XML cut before its root element";
  if (root) return *root == "COLLADA" ? "a COLLADA document" : "XML with the root <" + *root + ">";
  if (startsWith(text, "{")) return "JSON";
  size_t line = 0;
  const std::string_view statement = firstStatement(bytes, line);
  const bool whole_line = bytes.find('\n', statement.data() + statement.size() - bytes.data()) !=
                          std::string_view::npos;
  if (text_only && whole_line && isObjStatement(statement)) return "Wavefront OBJ text";
  return {};
}

/// "it holds a PLY file" or "it begins with 'abc'": what was found instead of `expected`.
std::string whatIsThere(std::string_view bytes) {
  const std::string found = recognisedFormat(bytes);
  if (!found.empty()) return "it holds " + found;
  return "it begins with '" + excerpt(skipBlank(bytes)) + "'";
}

std::string lineText(size_t line) { return "line " + std::to_string(line); }

/// Checks an ASCII STL is complete and well formed: solids closed by `endsolid`, made of facets
/// 'facet normal n n n', 'outer loop', three 'vertex x y z', 'endloop', 'endfacet' (assimp 5.2
/// accepts a file cut anywhere, with the facets before the cut, and leaks its scene on words out
/// of place). Returns the facet count.
size_t checkAsciiStl(const std::string& path, std::string_view text) {
  size_t line = 1, solid_line = 0, facets = 0;
  bool in_solid = false;
  const auto fail = [&](size_t at, const std::string& what) {
    throw Error(path, lineText(at),
                what + " (" + std::to_string(facets) + " complete facets before it)",
                "an ASCII STL is 'solid NAME', facets of 'facet normal ... outer loop', three "
                "'vertex x y z', 'endloop', 'endfacet', then 'endsolid NAME'");
  };
  const auto truncated = [&]() {
    throw Error(path, lineText(line),
                "truncated ASCII STL: the file ends inside the solid of " + lineText(solid_line) +
                    ", without 'endsolid' (" + std::to_string(facets) +
                    " complete facets before the cut)",
                kTruncatedHint);
  };
  size_t k = 0;
  const auto nextWord = [&]() {
    while (k < text.size() && isBlank(text[k])) line += text[k++] == '\n' ? 1 : 0;
    size_t end = k;
    while (end < text.size() && !isBlank(text[end])) ++end;
    const std::string_view word = text.substr(k, end - k);
    k = end;
    return word;
  };
  // The next word must be `expected` ("" at the end of a solid's facets: 'facet' or 'endsolid').
  const auto expectWord = [&](std::string_view expected, size_t facet_line) {
    const std::string_view word = nextWord();
    if (word.empty()) truncated();
    if (word != expected) {
      fail(line, "'" + std::string(expected) + "' expected in the facet of " +
                     lineText(facet_line) + ", not '" + excerpt(word) + "'");
    }
  };
  const auto expectNumbers = [&](const char* after) {
    for (int i = 0; i < 3; ++i) {
      const std::string_view word = nextWord();
      if (word.empty()) truncated();
      const std::string_view digits = startsWith(word, "+") ? word.substr(1) : word;
      double value = 0.0;
      const auto [end, error] =
          std::from_chars(digits.data(), digits.data() + digits.size(), value);
      if (digits.empty() || error != std::errc() || end != digits.data() + digits.size()) {
        fail(line, std::string("'") + after + "' is not followed by three numbers ('" +
                       excerpt(word) + "')");
      }
    }
  };
  while (true) {
    const std::string_view word = nextWord();
    if (word.empty()) break;
    if (word == "solid" || word == "endsolid") {
      while (k < text.size() && text[k] != '\n') ++k;  // the solid's name
      if (word == "solid" && in_solid)
        fail(solid_line,
             "the solid has no 'endsolid' before the next 'solid' (" + lineText(line) + ")");
      if (word == "endsolid" && !in_solid) fail(line, "'endsolid' without 'solid'");
      in_solid = word == "solid";
      solid_line = line;
    } else if (!in_solid) {
      fail(line, "'" + excerpt(word) + "' outside a solid");
    } else if (word == "facet") {
      const size_t facet_line = line;
      expectWord("normal", facet_line);
      expectNumbers("facet normal");
      expectWord("outer", facet_line);
      expectWord("loop", facet_line);
      for (int v = 0; v < 3; ++v) {
        expectWord("vertex", facet_line);
        expectNumbers("vertex");
      }
      expectWord("endloop", facet_line);
      expectWord("endfacet", facet_line);
      ++facets;
    } else {
      fail(line, "'facet' or 'endsolid' expected, not '" + excerpt(word) + "'");
    }
  }
  if (in_solid) truncated();
  return facets;
}

/// Checks `bytes` are a complete STL, binary (84 + 50 n bytes for the n triangles its header
/// announces, whatever the header's text: many begin with "solid") or ASCII. Returns the
/// triangle count.
size_t checkStl(const std::string& path, std::string_view bytes) {
  if (isBinaryStl(bytes)) {
    const uint32_t triangles = binaryStlHeader(bytes).triangles;
    if (triangles == 0)
      throw Error(path, {}, "the binary STL has no facets (its header announces 0 triangles)");
    return triangles;
  }
  if (startsWith(skipBlank(bytes), "solid") && firstBinaryByte(bytes) == std::string_view::npos) {
    return checkAsciiStl(path, bytes);
  }
  const std::string found = recognisedFormat(bytes);
  if (!found.empty()) throw Error(path, {}, "not an STL file: it holds " + found, kFormatsHint);
  if (bytes.size() < 84) {
    throw Error(path, {},
                "not an STL file: " + std::to_string(bytes.size()) +
                    " bytes are too few for a binary STL (84 at least) and it does not begin with "
                    "'solid' as an ASCII STL does");
  }
  const BinaryStlHeader header = binaryStlHeader(bytes);
  const std::string announced = "the header announces " + std::to_string(header.triangles) +
                                " triangles (" + std::to_string(header.expected_bytes) + " bytes)";
  if (bytes.size() < header.expected_bytes) {
    throw Error(path, {},
                "truncated binary STL: " + announced + ", the file holds " +
                    std::to_string((bytes.size() - 84) / 50) + " (" + std::to_string(bytes.size()) +
                    " bytes)",
                kTruncatedHint);
  }
  throw Error(path, {},
              "corrupt binary STL: " + announced + " but the file has " +
                  std::to_string(bytes.size()) + " bytes");
}

/// What assimp 5.2's COLLADA reader trusts without checking, as found in a document: the
/// nesting of elements and <node>s and the <instance_node> references it recurses through
/// without a limit (cycles included), and the accessors whose counts, strides and offsets it
/// indexes their arrays with without bounds. (The index lists are checked while scanning.)
struct ColladaScan {
  struct Node {
    std::string id, name;
    size_t offset = 0;  // in the text, for the line number
    std::vector<size_t> children;
    std::vector<std::string> instances;  // the targets of its <instance_node url="#...">
  };
  struct Array {
    bool names = false;  // a Name_array or IDREF_array (else a float_array)
    int64_t count = 0;
  };
  struct Accessor {
    std::string array;                                      // its source="#..." without the '#'
    int64_t count = 0, stride = 1, offset = 0, params = 0;  // params: the values of an item
    size_t at = 0;
  };
  struct Input {
    std::string semantic, source;
    size_t at = 0;
  };
  std::vector<Node> nodes;
  std::unordered_map<std::string, Array> arrays;
  std::unordered_map<std::string, Accessor> accessors;  // by the id of their <source>
  std::vector<Input> inputs;
};

/// The XML nesting depth allowed: assimp reads nested nodes recursively (about 3 KB of stack a
/// level); COLLADA scenes need a few levels.
constexpr size_t kMaxXmlDepth = 128;
/// The node count a COLLADA scene graph may expand to through its <instance_node> references
/// (assimp copies every instance).
constexpr size_t kMaxColladaNodes = 100000;

size_t lineAt(std::string_view text, size_t offset) {
  return 1 + static_cast<size_t>(std::count(text.begin(), text.begin() + offset, '\n'));
}

/// A count, stride or offset attribute as assimp reads it (decimal, or hexadecimal after 0x),
/// 0 when absent, -1 when it is not a number of 0 to 2^31 - 1.
int64_t xmlCount(std::string_view value) {
  value = skipBlank(value);
  if (value.empty()) return 0;
  const bool hex = startsWith(value, "0x") || startsWith(value, "0X");
  if (hex) value.remove_prefix(2);
  int64_t number = 0;
  size_t digits = 0;
  for (; digits < value.size(); ++digits) {
    const char c = value[digits];
    const int digit = c >= '0' && c <= '9'          ? c - '0'
                      : hex && c >= 'a' && c <= 'f' ? c - 'a' + 10
                      : hex && c >= 'A' && c <= 'F' ? c - 'A' + 10
                                                    : -1;
    if (digit < 0) break;
    number = number * (hex ? 16 : 10) + digit;
    if (number > INT32_MAX) return -1;
  }
  return digits == 0 || !skipBlank(value.substr(digits)).empty() ? -1 : number;
}

/// Checks the text of a <p> index list (`text` from `begin` to `end`) holds integers and white
/// space alone: assimp 5.2 reads it without advancing past any other character, growing its
/// index list until memory runs out.
void checkColladaIndices(const std::string& path, std::string_view text, size_t begin, size_t end) {
  const size_t bad = text.substr(0, end).find_first_not_of("0123456789+- \t\r\n\f", begin);
  if (bad == std::string_view::npos) return;
  throw Error(path, lineText(lineAt(text, bad)),
              "the <p> index list holds '" + excerpt(text.substr(bad, 1)) +
                  "': indices are integers separated by white space");
}

/// A <triangles>, <polylist> or <polygons> element and the <p> index lists it holds.
struct ColladaPrimitives {
  std::string_view name;
  int64_t count = 0;
  size_t lists = 0;
  size_t at = 0;
};

bool isPrimitiveList(std::string_view name) {
  return name == "triangles" || name == "polylist" || name == "polygons";
}

/// Checks the <p> lists of primitives agree with their count: assimp 5.2 (Debian's build, its
/// asserts on) aborts the process when they do not. <triangles> and <polylist> hold all their
/// primitives in one <p>, <polygons> one <p> a polygon.
void checkColladaPrimitives(const std::string& path, std::string_view text,
                            const ColladaPrimitives& primitives) {
  const bool polygons = primitives.name == "polygons";
  const bool valid =
      primitives.count >= 0 && (polygons ? primitives.lists == size_t(primitives.count)
                                         : primitives.count == 0 || primitives.lists == 1);
  if (valid) return;
  throw Error(path, lineText(lineAt(text, primitives.at)),
              "the <" + std::string(primitives.name) + " count=\"" +
                  (primitives.count < 0 ? "(not a number)" : std::to_string(primitives.count)) +
                  "\"> holds " + std::to_string(primitives.lists) + " <p> index lists" +
                  (polygons ? ", not one a polygon" : ", not one"));
}

/// The name and attributes of a start tag at the beginning of `rest` ("<name a="1" b='2'>" or
/// ".../>"). Returns the tag's length, or npos for an unterminated tag.
size_t readStartTag(std::string_view rest, std::string_view& name, bool& closed,
                    std::vector<std::pair<std::string_view, std::string_view>>& attributes) {
  size_t n = 1;
  while (n < rest.size() && !isBlank(rest[n]) && rest[n] != '>' && rest[n] != '/') ++n;
  name = rest.substr(1, n - 1);
  attributes.clear();
  closed = false;
  while (n < rest.size()) {  // attributes, up to '>' or '/>'
    if (isBlank(rest[n])) {
      ++n;
    } else if (rest[n] == '>' || startsWith(rest.substr(n), "/>")) {
      closed = rest[n] == '/';
      return n + (closed ? 2 : 1);
    } else {
      const size_t equals = rest.find('=', n);
      const size_t quote = rest.find_first_of("\"'", equals);
      const size_t end =
          quote == std::string_view::npos ? quote : rest.find(rest[quote], quote + 1);
      if (end == std::string_view::npos) break;
      const std::string_view key = rest.substr(n, equals - n);
      attributes.emplace_back(key.substr(0, key.find_first_of(" \t\r\n")),
                              rest.substr(quote + 1, end - quote - 1));
      n = end + 1;
    }
  }
  return std::string_view::npos;
}

/// The state of scanCollada() between tags.
struct ColladaScanner {
  const std::string& path;
  std::string_view text;
  ColladaScan out;
  std::vector<std::string_view> open;         // the names of the open elements
  std::vector<size_t> node_stack;             // the open <node>s, indices into out.nodes
  std::vector<std::string> source_stack;      // the ids of the open <source>s
  ColladaScan::Accessor* accessor = nullptr;  // the open <accessor>
  std::vector<ColladaPrimitives> primitives;  // the open <triangles>, <polylist>, <polygons>
  std::vector<std::pair<std::string_view, std::string_view>> attributes;

  std::string attribute(std::string_view key) const {
    for (const auto& [name, value] : attributes) {
      if (name == key) return std::string(value);
    }
    return std::string();
  }
  static std::string target(std::string url) { return url.substr(url.rfind('#') + 1); }

  void endElement() {
    if (open.empty()) return;
    if (open.back() == "node") node_stack.pop_back();
    if (open.back() == "source") source_stack.pop_back();
    if (open.back() == "accessor") accessor = nullptr;
    if (isPrimitiveList(open.back())) {
      checkColladaPrimitives(path, text, primitives.back());
      primitives.pop_back();
    }
    open.pop_back();
  }

  /// The start tag `name` at offset k (its attributes read), `closed` if it ends in "/>".
  void startElement(std::string_view name, bool closed, size_t k) {
    if (name == "node") {
      if (!node_stack.empty()) out.nodes[node_stack.back()].children.push_back(out.nodes.size());
      out.nodes.push_back({attribute("id"), attribute("name"), k, {}, {}});
    } else if (name == "instance_node" && !node_stack.empty()) {
      out.nodes[node_stack.back()].instances.push_back(target(attribute("url")));
    } else if (name == "float_array" || name == "Name_array" || name == "IDREF_array") {
      out.arrays[attribute("id")] = {name != "float_array", xmlCount(attribute("count"))};
    } else if (name == "accessor" && !source_stack.empty()) {
      const std::string stride = attribute("stride"), offset = attribute("offset");
      accessor = &(out.accessors[source_stack.back()] = {
                       target(attribute("source")), xmlCount(attribute("count")),
                       stride.empty() ? 1 : xmlCount(stride), offset.empty() ? 0 : xmlCount(offset),
                       0, k});
    } else if (name == "param" && accessor != nullptr) {
      accessor->params += attribute("type") == "float4x4" ? 16 : 1;
    } else if (name == "input") {
      out.inputs.push_back({attribute("semantic"), target(attribute("source")), k});
    } else if (name == "p" && !primitives.empty()) {
      ++primitives.back().lists;
    } else if (isPrimitiveList(name)) {
      primitives.push_back({name, xmlCount(attribute("count")), 0, k});
      if (closed) {
        checkColladaPrimitives(path, text, primitives.back());
        primitives.pop_back();
      }
    }
    if (closed) return;
    open.push_back(name);
    if (name == "node") node_stack.push_back(out.nodes.size() - 1);
    if (name == "source") source_stack.push_back(attribute("id"));
    if (open.size() > kMaxXmlDepth) {
      throw Error(path, lineText(lineAt(text, k)),
                  "the XML nests deeper than " + std::to_string(kMaxXmlDepth) + " elements",
                  "COLLADA scenes need a few levels; assimp reads the scene recursively");
    }
  }
};

/// Scans the elements of a COLLADA document. Stops quietly at malformed XML: assimp's XML
/// parser reports it.
ColladaScan scanCollada(const std::string& path, std::string_view text) {
  ColladaScanner scan{path, text, {}, {}, {}, {}, nullptr, {}, {}};
  size_t k = 0, text_from = 0;  // text_from: where the text before the next tag begins
  while ((k = text.find('<', k)) != std::string_view::npos) {
    const std::string_view rest = text.substr(k);
    const bool in_indices = !scan.open.empty() && scan.open.back() == "p";
    if (in_indices) checkColladaIndices(path, text, text_from, k);
    if (startsWith(rest, "<?") || startsWith(rest, "<!")) {
      const size_t length = markupLength(rest);
      if (length == std::string_view::npos) break;
      if (in_indices && startsWith(rest, "<![CDATA[")) {
        checkColladaIndices(path, text, k + 9, k + length - 3);
      }
      text_from = k += length;
      continue;
    }
    if (startsWith(rest, "</")) {
      scan.endElement();
      k = text.find('>', k);
      if (k == std::string_view::npos) break;
      text_from = ++k;
      continue;
    }
    std::string_view name;
    bool closed = false;
    const size_t n = readStartTag(rest, name, closed, scan.attributes);
    if (n == std::string_view::npos) break;
    scan.startElement(name, closed, k);
    text_from = k += n;
  }
  return std::move(scan.out);
}

/// Checks the node graph of a COLLADA document is finite and of a bounded size: assimp 5.2
/// follows an <instance_node> cycle until its stack overflows and copies every instance.
void checkColladaNodes(const std::string& path, std::string_view text,
                       const std::vector<ColladaScan::Node>& nodes) {
  // An instance names its node by id, or else by name: assimp tries both.
  std::unordered_map<std::string, std::vector<size_t>> named;
  for (size_t b = 0; b < nodes.size(); ++b) {
    for (const std::string* key : {&nodes[b].id, &nodes[b].name}) {
      if (!key->empty()) named[*key].push_back(b);
    }
  }
  std::vector<std::vector<size_t>> edges(nodes.size());
  for (size_t a = 0; a < nodes.size(); ++a) {
    edges[a] = nodes[a].children;
    for (const std::string& target : nodes[a].instances) {
      const auto found = named.find(target);
      if (found != named.end()) {
        edges[a].insert(edges[a].end(), found->second.begin(), found->second.end());
      }
    }
  }
  const auto fail = [&](size_t node, const std::string& what) {
    const std::string& name = nodes[node].id.empty() ? nodes[node].name : nodes[node].id;
    throw Error(path, lineText(lineAt(text, nodes[node].offset)),
                "the COLLADA node '" + name + "' " + what,
                "COLLADA nodes instance other nodes without cycles");
  };
  // Depth-first, iterative: the expanded size of every node (1 + those it holds), or a cycle.
  constexpr size_t kOpen = ~size_t{0};
  std::vector<size_t> size(nodes.size(), 0);  // 0: not visited; kOpen: on the stack
  for (size_t root = 0; root < nodes.size(); ++root) {
    if (size[root] != 0) continue;
    std::vector<std::pair<size_t, size_t>> stack{{root, 0}};  // node, next edge
    size[root] = kOpen;
    while (!stack.empty()) {
      auto& [node, next] = stack.back();
      if (next < edges[node].size()) {
        const size_t child = edges[node][next++];
        if (size[child] == kOpen) fail(child, "instances itself (a cycle of <instance_node>)");
        if (size[child] == 0) {
          size[child] = kOpen;
          stack.emplace_back(child, 0);
        }
        continue;
      }
      size_t total = 1;
      for (const size_t child : edges[node]) {
        total = std::min(total + size[child], kMaxColladaNodes + 1);
      }
      if (total > kMaxColladaNodes) {
        fail(node, "expands to more than " + std::to_string(kMaxColladaNodes) +
                       " nodes through <instance_node>");
      }
      size[node] = total;
      stack.pop_back();
    }
  }
}

/// What an <input> of a COLLADA document reads: names (skin joints, morph targets), numbers
/// (what assimp 5.2 reads as floats: vertex data, skin weights and bind matrices, animation
/// key times, values and tangents), or either (INTERPOLATION, which is a Name_array of
/// LINEAR, BEZIER, ...; semantics assimp does not read).
enum class Semantic { kNames, kNumbers, kAny };

Semantic semanticKind(const std::string& semantic) {
  static const char* const kNames[] = {"JOINT", "MORPH_TARGET"};
  static const char* const kNumbers[] = {
      "POSITION",   "NORMAL",   "TEXCOORD",    "COLOR",       "TANGENT",
      "TEXTANGENT", "BINORMAL", "TEXBINORMAL", "WEIGHT",      "INV_BIND_MATRIX",
      "INPUT",      "OUTPUT",   "IN_TANGENT",  "OUT_TANGENT", "MORPH_WEIGHT"};
  for (const char* name : kNames) {
    if (semantic == name) return Semantic::kNames;
  }
  for (const char* name : kNumbers) {
    if (semantic == name) return Semantic::kNumbers;
  }
  return Semantic::kAny;
}

/// Checks every accessor of a COLLADA document stays inside its array, and that inputs read
/// numbers from number arrays and names from name arrays where their semantic needs one
/// (semanticKind()): assimp 5.2 indexes them unchecked (reading out of bounds, or through an
/// empty array).
void checkColladaAccessors(const std::string& path, std::string_view text,
                           const ColladaScan& scan) {
  for (const auto& entry : scan.accessors) {
    const std::string& source = entry.first;  // not a structured binding: the lambda captures it
    const auto& accessor = entry.second;
    const auto fail = [&](const std::string& what) {
      throw Error(path, lineText(lineAt(text, accessor.at)),
                  "the <accessor> of source '" + source + "' " + what);
    };
    if (accessor.count < 0 || accessor.stride < 0 || accessor.offset < 0) {
      fail("has a count, stride or offset that is not a number of 0 to 2147483647");
    }
    const auto array = scan.arrays.find(accessor.array);
    if (array == scan.arrays.end() || accessor.count == 0) continue;  // assimp reports those
    const int64_t needed = accessor.offset + (accessor.count - 1) * accessor.stride +
                           std::max<int64_t>(accessor.params, 1);
    if (array->second.count < needed) {
      fail("reads " + std::to_string(accessor.count) + " items of stride " +
           std::to_string(accessor.stride) + " from offset " + std::to_string(accessor.offset) +
           " (" + std::to_string(needed) + " values) of the array '" + accessor.array +
           "', which holds " +
           (array->second.count < 0 ? "an invalid count" : std::to_string(array->second.count)));
    }
  }
  for (const ColladaScan::Input& input : scan.inputs) {
    const auto accessor = scan.accessors.find(input.source);
    if (accessor == scan.accessors.end()) continue;
    const auto array = scan.arrays.find(accessor->second.array);
    if (array == scan.arrays.end()) continue;
    const Semantic kind = semanticKind(input.semantic);
    if (kind == Semantic::kAny) continue;
    const bool names = kind == Semantic::kNames;
    if (array->second.names != names) {
      throw Error(path, lineText(lineAt(text, input.at)),
                  "the <input semantic=\"" + input.semantic + "\"> reads " +
                      (names ? "names" : "numbers") + " from the source '" + input.source +
                      "', whose array '" + accessor->second.array + "' holds " +
                      (names ? "numbers" : "names"));
    }
  }
}

void checkCollada(const std::string& path, std::string_view bytes) {
  const std::optional<std::string> root = xmlRootName(bytes);
  if (root && root->empty()) {
    throw Error(path, {}, "truncated COLLADA file: it ends before its root element <COLLADA>",
                kTruncatedHint);
  }
  if (!root || *root != "COLLADA") {
    throw Error(
        path, {},
        "not a COLLADA file: " + (root ? "its XML root element is <" + *root + ">, not <COLLADA>"
                                       : whatIsThere(bytes) + ", not XML"),
        kFormatsHint);
  }
  const ColladaScan scan = scanCollada(path, bytes);
  checkColladaNodes(path, bytes, scan.nodes);
  checkColladaAccessors(path, bytes, scan);
}

void checkObj(const std::string& path, std::string_view bytes) {
  const size_t binary = firstBinaryByte(bytes);
  if (binary != std::string_view::npos) {
    const std::string found = recognisedFormat(bytes);
    throw Error(
        path, {},
        "not a Wavefront OBJ file: " +
            (!found.empty() ? "it holds " + found
                            : "it holds binary data (byte " + excerpt(bytes.substr(binary, 1)) +
                                  " at offset " + std::to_string(binary) + ")"),
        kFormatsHint);
  }
  size_t line = 0;
  const std::string_view statement = firstStatement(bytes, line);
  if (statement.empty() || isObjStatement(statement)) return;
  throw Error(path, lineText(line),
              "not a Wavefront OBJ file: " + whatIsThere(bytes) +
                  " where an OBJ statement (v, f, o, g, mtllib, ...) is expected",
              kFormatsHint);
}

/// The format `path`'s extension names (any letter case), checked against the file's content.
/// Returns the STL triangle count for STL files (0 otherwise).
const FormatInfo& checkFormat(const std::string& path, std::string_view bytes, size_t& triangles) {
  std::string extension = fs::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const FormatInfo& format : kFormats) {
    if (extension != std::string(".") + format.extension) continue;
    triangles = 0;
    switch (format.format) {
      case MeshFormat::kStl:
        triangles = checkStl(path, bytes);
        break;
      case MeshFormat::kCollada:
        checkCollada(path, bytes);
        break;
      case MeshFormat::kObj:
        checkObj(path, bytes);
        break;
    }
    return format;
  }
  const std::string found = recognisedFormat(bytes);
  throw Error(path, {},
              (extension.empty() ? std::string("the mesh file has no extension")
                                 : "the mesh format '" + extension + "' is not one cyclik reads") +
                  (found.empty() ? std::string() : " (it holds " + found + ")"),
              kFormatsHint);
}

/// The name assimp's in-memory file system gives `bytes`: its extension selects the reader.
std::string memoryFileName(const FormatInfo& format) {
  return std::string(AI_MEMORYIO_MAGIC_FILENAME) + "." + format.extension;
}

/// Reads `bytes` with assimp's reader of `format` alone (the others unregistered, so no other
/// reader ever sees the file whatever its content) and no file access beyond `bytes` (an OBJ's
/// material library is not opened: materials are not needed).
const aiScene* readScene(Assimp::Importer& importer, std::string_view bytes,
                         const FormatInfo& format, unsigned flags) {
  const size_t keep = importer.GetImporterIndex(format.extension);
  std::vector<Assimp::BaseImporter*> others;
  for (size_t k = 0; k < importer.GetImporterCount(); ++k) {
    if (k != keep) others.push_back(importer.GetImporter(k));
  }
  for (Assimp::BaseImporter* other : others) {
    importer.UnregisterLoader(other);
    std::unique_ptr<Assimp::BaseImporter> owned(other);  // the importer no longer deletes it
  }
  if (importer.GetImporterCount() != 1) return nullptr;
  importer.SetIOHandler(new Assimp::MemoryIOSystem(reinterpret_cast<const uint8_t*>(bytes.data()),
                                                   bytes.size(), nullptr));
  return importer.ReadFile(memoryFileName(format), flags);
}

/// assimp's error message, with the name of the in-memory file replaced by the file's name.
std::string assimpError(const Assimp::Importer& importer, const FormatInfo& format,
                        const std::string& path) {
  std::string reason = importer.GetErrorString();
  const std::string magic = memoryFileName(format);
  const std::string name = fs::path(path).filename().string();
  for (size_t at = reason.find(magic); at != std::string::npos; at = reason.find(magic, at)) {
    reason.replace(at, magic.size(), name);
    at += name.size();
  }
  return reason;
}

struct Triangles {
  std::vector<fcl::Vector3d> vertices;
  std::vector<fcl::Triangle> triangles;
  bool finite = true;
};

/// Appends the triangles of `node` and its children, with the node transforms accumulated
/// from the root (included) and then the scale.
void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
             const Vector3d& scale, Triangles& out) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh* const mesh = scene.mMeshes[node.mMeshes[k]];
    if (mesh == nullptr) continue;
    const size_t first = out.vertices.size();
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = transform * mesh->mVertices[v];
      const fcl::Vector3d x(scale.x() * p.x, scale.y() * p.y, scale.z() * p.z);
      if (!x.allFinite()) out.finite = false;
      out.vertices.push_back(x);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines (polygons are triangulated)
      bool valid = true;
      for (unsigned i = 0; i < 3; ++i) valid = valid && face.mIndices[i] < mesh->mNumVertices;
      if (!valid) continue;
      // A mirroring scale (an odd number of negative factors) turns the triangles inside out:
      // their winding is reversed so that their normals point out again.
      const bool mirrored = scale.x() * scale.y() * scale.z() < 0.0;
      out.triangles.emplace_back(first + face.mIndices[0],
                                 first + face.mIndices[mirrored ? 2 : 1],
                                 first + face.mIndices[mirrored ? 1 : 2]);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    if (node.mChildren[c] != nullptr) collect(scene, *node.mChildren[c], transform, scale, out);
  }
}

}  // namespace

std::shared_ptr<MeshGeometry> loadMesh(const std::string& path, const Vector3d& scale) {
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(scale[k]) || scale[k] == 0.0) {
      throw Error(path, {}, "the mesh scale is zero or not finite",
                  "scale is three non-zero factors, e.g. 0.001 0.001 0.001 for millimetres "
                  "(a negative one mirrors the mesh)");
    }
  }
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path, {}, "the mesh file does not exist");
  if (!fs::is_regular_file(path, ec)) throw Error(path, {}, "the mesh is not a regular file");
  const std::string bytes = readTextFile(path);
  if (bytes.empty()) throw Error(path, {}, "the mesh file is empty (0 bytes)");
  size_t stl_triangles = 0;
  const FormatInfo* format = nullptr;
  try {
    format = &checkFormat(path, bytes, stl_triangles);
  } catch (const Error& e) {  // what is wrong with the content, as assimp's reasons are told
    throw Error(e.file(), e.element(), "cannot read the mesh: " + e.message(), e.hint());
  }

  Assimp::Importer importer;
  // Collada: keep the file's axes (no Y_UP/Z_UP rotation), honour <unit meter>.
  importer.SetPropertyInteger(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, 1);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  importer.SetPropertyInteger(
      AI_CONFIG_PP_RVC_FLAGS,
      aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS | aiComponent_COLORS |
          aiComponent_TEXCOORDS | aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS |
          aiComponent_TEXTURES | aiComponent_LIGHTS | aiComponent_CAMERAS | aiComponent_MATERIALS);
  // The structure is validated before the other steps, which trust its indices.
  const aiScene* const scene = readScene(importer, bytes, *format,
                                         aiProcess_ValidateDataStructure | aiProcess_Triangulate |
                                             aiProcess_JoinIdenticalVertices |
                                             aiProcess_SortByPType | aiProcess_RemoveComponent);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    const std::string reason = assimpError(importer, *format, path);
    throw Error(path, {}, "cannot read the mesh" + (reason.empty() ? std::string() : ": " + reason),
                std::string("the file is corrupt or not ") + format->name);
  }
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    throw Error(path, {}, "the mesh file is incomplete (assimp read no complete scene)");
  }
  Triangles mesh;
  collect(*scene, *scene->mRootNode, aiMatrix4x4(), scale, mesh);
  if (mesh.triangles.empty()) {
    throw Error(path, {}, "the mesh has no triangles",
                "a collision mesh needs a surface; points and lines are dropped");
  }
  if (format->format == MeshFormat::kStl && mesh.triangles.size() != stl_triangles) {
    throw Error(path, {},
                "assimp read " + std::to_string(mesh.triangles.size()) + " triangles of the " +
                    std::to_string(stl_triangles) + " facets the STL holds");
  }
  if (!mesh.finite) throw Error(path, {}, "the mesh has non-finite vertex coordinates");

  auto model = std::make_shared<MeshGeometry>();
  if (model->beginModel(static_cast<int>(mesh.triangles.size()),
                        static_cast<int>(mesh.vertices.size())) != fcl::BVH_OK ||
      model->addSubModel(mesh.vertices, mesh.triangles) != fcl::BVH_OK ||
      model->endModel() != fcl::BVH_OK) {
    throw Error(path, {}, "FCL could not build the mesh's bounding-volume hierarchy");
  }
  model->computeLocalAABB();
  return model;
}

}  // namespace cyclik
