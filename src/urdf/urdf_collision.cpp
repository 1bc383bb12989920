#include "cyclik/urdf/urdf_collision.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <set>
#include <string>
#include <system_error>
#include <utility>

#include "cyclik/kinematics/error.hpp"
#include "cyclik/urdf/urdf_loader.hpp"
#include "urdf_document.hpp"

namespace cyclik {

namespace fs = std::filesystem;

namespace {

using internal::jointElement;
using internal::linkElement;

// ----------------------------------------------------------------------------------------------
// Resource URIs

bool startsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

/// The canonical form of an existing directory, or of `dir` made absolute if it does not exist.
fs::path canonicalRoot(const std::string& dir) {
  std::error_code ec;
  fs::path root = fs::weakly_canonical(fs::absolute(dir, ec), ec);
  if (ec) return fs::absolute(dir).lexically_normal();
  return root;
}

/// True if the canonical `path` lies inside the canonical directory `root` (component-wise, so
/// that /data/robots2 is not inside /data/robots).
bool isInside(const fs::path& path, const fs::path& root) {
  auto p = path.begin();
  for (auto r = root.begin(); r != root.end(); ++r, ++p) {
    if (r->empty()) continue;  // a trailing separator
    if (p == path.end() || *p != *r) return false;
  }
  return true;
}

bool isRegularFile(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}

}  // namespace

namespace {

/// package://<package>/<path>: the first package directory holding the file, which must stay
/// inside that directory.
std::string resolvePackageUri(const std::string& uri, const std::vector<std::string>& package_dirs,
                              const std::string& source, const std::string& element) {
  const std::string what = "mesh URI " + inQuotes(uri);
  const std::string rest = uri.substr(10);
  const size_t slash = rest.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == rest.size()) {
    throw Error(source, element, what + " is not of the form package://<package>/<path>");
  }
  const std::string package = rest.substr(0, slash);
  const std::string relative = rest.substr(slash + 1);
  if (package_dirs.empty()) {
    throw Error(source, element,
                what + " names a ROS package but no package directories were given",
                "set UrdfGeometryOptions::package_dirs to the directories that hold package " +
                    inQuotes(package) + " (ROS_PACKAGE_PATH is not read)");
  }
  std::string tried;
  for (const std::string& dir : package_dirs) {
    const fs::path path = fs::path(dir) / package / relative;
    if (isRegularFile(path)) {
      const fs::path resolved = fs::canonical(path);
      const fs::path root = canonicalRoot(dir);
      if (!isInside(resolved, root)) {
        throw Error(source, element,
                    what + " resolves to " + inQuotes(resolved.string()) +
                        ", outside the package directory " + inQuotes(root.string()),
                    "'..' and symbolic links must not lead out of the package directories");
      }
      return resolved.string();
    }
    tried += (tried.empty() ? "" : ", ") + inQuotes(path.string());
  }
  throw Error(source, element, "mesh file not found: " + what + " is in no package directory",
              "tried " + tried);
}

/// file:// or a plain path, relative ones against base_dir; an existing regular file.
fs::path resolvePathUri(const std::string& uri, const std::string& base_dir,
                        const std::string& source, const std::string& element) {
  const std::string what = "mesh URI " + inQuotes(uri);
  fs::path candidate;
  if (startsWith(uri, "file://")) {
    std::string rest = uri.substr(7);
    if (startsWith(rest, "localhost/")) rest = rest.substr(9);
    if (rest.empty()) throw Error(source, element, what + " has no path");
    candidate = fs::path(rest);
  } else if (uri.find("://") != std::string::npos) {
    throw Error(source, element,
                what + " has an unsupported scheme '" + uri.substr(0, uri.find("://")) + "'",
                "mesh URIs are package://, file:// or a path relative to the URDF");
  } else {
    candidate = fs::path(uri);
  }
  if (candidate.is_relative()) {
    if (base_dir.empty()) {
      throw Error(source, element, what + " is relative and there is no base directory",
                  "give the directory relative URIs are resolved against");
    }
    candidate = fs::path(base_dir) / candidate;
  }
  if (!isRegularFile(candidate)) {
    std::error_code ec;
    throw Error(source, element,
                std::string(fs::exists(candidate, ec) ? "the mesh is not a regular file: "
                                                      : "mesh file not found: ") +
                    inQuotes(candidate.lexically_normal().string()) + " (" + what + ")");
  }
  return fs::canonical(candidate);
}

}  // namespace

std::string resolveResourceUri(const std::string& uri, const std::string& base_dir,
                               const std::vector<std::string>& package_dirs,
                               const std::string& source, const std::string& element) {
  if (uri.empty()) throw Error(source, element, "the mesh URI is empty");
  if (startsWith(uri, "package://")) return resolvePackageUri(uri, package_dirs, source, element);
  const fs::path resolved = resolvePathUri(uri, base_dir, source, element);
  std::vector<fs::path> roots;
  for (const std::string& dir : package_dirs) {
    if (!dir.empty()) roots.push_back(canonicalRoot(dir));
  }
  if (!base_dir.empty()) roots.push_back(canonicalRoot(base_dir));
  for (const fs::path& root : roots) {
    if (isInside(resolved, root)) return resolved.string();
  }
  throw Error(source, element,
              "mesh URI " + inQuotes(uri) + " resolves to " + inQuotes(resolved.string()) +
                  ", outside the allowed directories",
              "a mesh must lie inside the URDF's (or scene file's) directory or one of the "
              "package directories given (UrdfGeometryOptions::package_dirs)");
}

namespace {

// ----------------------------------------------------------------------------------------------
// urdfdom's console_bridge messages: internal::UrdfdomLog (urdfdom_log.hpp), shared with the
// model loader.

// ----------------------------------------------------------------------------------------------
// Geometry elements

struct Loader {
  Loader(const urdf::ModelInterface& urdf_model, const TiXmlDocument& xml_doc,
         const KinematicModel& kinematic_model, const UrdfGeometryOptions& geometry_options,
         const std::string& source_name, const std::string& directory, const std::string& messages,
         const char* element_kind)
      : urdf(urdf_model),
        doc(xml_doc),
        model(kinematic_model),
        options(geometry_options),
        source(source_name),
        base_dir(directory),
        urdfdom_messages(messages),
        kind(element_kind) {}

  const urdf::ModelInterface& urdf;
  const TiXmlDocument& doc;
  const KinematicModel& model;
  const UrdfGeometryOptions& options;
  const std::string& source;
  const std::string& base_dir;
  const std::string& urdfdom_messages;
  const char* kind;  // "collision" or "visual"

  std::map<std::string, int> actuator_by_joint;
  std::map<std::string, int> frame_by_link;
  mutable std::map<std::string, double> held;  // joints off the chain at their values
  mutable std::vector<std::string> warnings;     // what was held instead of followed
  std::set<std::string> above_tip_;              // the links from the tip up to the root

  std::string elementName(const std::string& link, int index) const {
    return linkElement(link) + ", <" + kind + "> number " + std::to_string(index + 1);
  }

  const TiXmlElement* linkXml(const std::string& name) const {
    const TiXmlElement* robot = doc.FirstChildElement("robot");
    for (const TiXmlElement* link = robot != nullptr ? robot->FirstChildElement("link") : nullptr;
         link != nullptr; link = link->NextSiblingElement("link")) {
      const char* n = link->Attribute("name");
      if (n != nullptr && name == n) return link;
    }
    return nullptr;
  }

  static int countChildren(const TiXmlElement* parent, const char* tag) {
    int count = 0;
    for (const TiXmlElement* e = parent != nullptr ? parent->FirstChildElement(tag) : nullptr;
         e != nullptr; e = e->NextSiblingElement(tag)) {
      ++count;
    }
    return count;
  }

  /// Why urdfdom could not read a `<collision>` or `<visual>` element, or empty if nothing here
  /// explains it.
  static std::string geometryProblem(const TiXmlElement& element, std::string& hint) {
    const TiXmlElement* const geometry = element.FirstChildElement("geometry");
    if (geometry == nullptr) return "the element has no <geometry>";
    const TiXmlElement* const shape = geometry->FirstChildElement();
    if (shape == nullptr) return "the <geometry> is empty";
    const std::string type = shape->Value();
    const auto missing = [&](const char* attribute) {
      return "the <" + type + "> has no " + attribute + " attribute (line " +
             std::to_string(shape->Row()) + ")";
    };
    if (type == "box") {
      if (shape->Attribute("size") == nullptr) return missing("size");
    } else if (type == "cylinder") {
      if (shape->Attribute("radius") == nullptr) return missing("radius");
      if (shape->Attribute("length") == nullptr) return missing("length");
    } else if (type == "sphere") {
      if (shape->Attribute("radius") == nullptr) return missing("radius");
    } else if (type == "mesh") {
      if (shape->Attribute("filename") == nullptr) return missing("filename");
    } else {
      hint = "URDF geometries are box, cylinder, sphere and mesh";
      return "unsupported geometry <" + type + "> (line " + std::to_string(shape->Row()) + ")";
    }
    return {};
  }

  /// urdfdom kept fewer elements of the link than the XML has: find out why and throw.
  [[noreturn]] void diagnoseDropped(const std::string& link) const {
    const TiXmlElement* const xml = linkXml(link);
    for (const char* tag : {kind, kind == std::string("collision") ? "visual" : "collision"}) {
      int index = 0;
      for (const TiXmlElement* e = xml != nullptr ? xml->FirstChildElement(tag) : nullptr;
           e != nullptr; e = e->NextSiblingElement(tag), ++index) {
        std::string hint;
        const std::string problem = geometryProblem(*e, hint);
        if (problem.empty()) continue;
        if (tag == std::string(kind)) {
          throw Error(source,
                      linkElement(link) + ", <" + tag + "> number " + std::to_string(index + 1),
                      problem, hint);
        }
        throw Error(source,
                    linkElement(link) + ", <" + tag + "> number " + std::to_string(index + 1),
                    problem + "; urdfdom then dropped the link's <" + kind + "> elements", hint);
      }
    }
    throw Error(source, linkElement(link),
                std::string("urdfdom could not read every <") + kind + "> element of the link",
                urdfdom_messages.empty() ? std::string() : "urdfdom says: " + urdfdom_messages);
  }

  void checkPositive(const std::string& element, const char* what, double value) const {
    if (!std::isfinite(value) || value <= 0.0) {
      throw Error(
          source, element,
          std::string("the ") + what + " " + formatNumber(value) + " is not positive and finite",
          "sizes, radii, lengths and mesh scales must be positive");
    }
  }

  /// A mesh scale factor: finite and not zero (negative ones mirror the mesh).
  void checkNonZero(const std::string& element, const char* what, double value) const {
    if (!std::isfinite(value) || value == 0.0) {
      throw Error(source, element,
                  std::string("the ") + what + " " + formatNumber(value) + " is zero or not finite",
                  "mesh scales are non-zero factors (a negative one mirrors the mesh)");
    }
  }

  Isometry3d pose(const urdf::Pose& p, const std::string& element) const {
    const double values[] = {p.position.x, p.position.y, p.position.z, p.rotation.x,
                             p.rotation.y, p.rotation.z, p.rotation.w};
    for (double v : values) {
      if (!std::isfinite(v)) {
        throw Error(source, element, "non-finite number in <origin>",
                    "URDF numbers must be finite");
      }
    }
    Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
    if (q.norm() < 1e-9) throw Error(source, element, "the <origin> rotation is not a rotation");
    q.normalize();
    Isometry3d X = Isometry3d::Identity();
    X.linear() = q.toRotationMatrix();
    X.translation() = Vector3d(p.position.x, p.position.y, p.position.z);
    return X;
  }

  ShapeDescription shape(const urdf::Geometry& geometry, const std::string& element) const {
    switch (geometry.type) {
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(geometry);
        checkPositive(element, "box size x", box.dim.x);
        checkPositive(element, "box size y", box.dim.y);
        checkPositive(element, "box size z", box.dim.z);
        return ShapeDescription::box(Vector3d(box.dim.x, box.dim.y, box.dim.z));
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
        checkPositive(element, "cylinder radius", cylinder.radius);
        checkPositive(element, "cylinder length", cylinder.length);
        return ShapeDescription::cylinder(cylinder.radius, cylinder.length);
      }
      case urdf::Geometry::SPHERE: {
        const auto& sphere = static_cast<const urdf::Sphere&>(geometry);
        checkPositive(element, "sphere radius", sphere.radius);
        return ShapeDescription::sphere(sphere.radius);
      }
      case urdf::Geometry::MESH: {
        const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
        const std::string where = element + " <mesh filename=\"" + mesh.filename + "\">";
        checkNonZero(where, "mesh scale x", mesh.scale.x);
        checkNonZero(where, "mesh scale y", mesh.scale.y);
        checkNonZero(where, "mesh scale z", mesh.scale.z);
        ShapeDescription s;
        s.type = ShapeType::kMesh;
        s.mesh_uri = mesh.filename;
        s.scale = Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
        s.mesh_path =
            resolveResourceUri(mesh.filename, base_dir, options.package_dirs, source, where);
        return s;
      }
    }
    throw Error(source, element, "unsupported geometry type",
                "URDF geometries are box, cylinder, sphere and mesh");
  }

  template <class Element>
  void readElements(const std::vector<std::shared_ptr<Element>>& elements,
                    LinkGeometry& out) const {
    int index = 0;
    for (const auto& e : elements) {
      const std::string element = elementName(out.link, index);
      if (!e || !e->geometry) throw Error(source, element, "the element has no geometry");
      GeometryElement g;
      g.index = index;
      g.name = e->name;
      g.X_LS = pose(e->origin, element);
      g.shape = shape(*e->geometry, element);
      out.elements.push_back(std::move(g));
      ++index;
    }
  }

  void readGeometry(const urdf::Link& link, LinkGeometry& out) const {
    const bool visual = options.visual;
    const size_t parsed = visual ? link.visual_array.size() : link.collision_array.size();
    const int written = countChildren(linkXml(link.name), kind);
    if (static_cast<int>(parsed) != written) diagnoseDropped(link.name);
    if (visual) {
      readElements(link.visual_array, out);
    } else {
      readElements(link.collision_array, out);
    }
  }

  // --------------------------------------------------------------------------------------------
  // Joints off the chain

  struct Drive {
    int actuator = -1;
    double multiplier = 1.0;
    double offset = 0.0;
    double value = 0.0;
  };

  /// How the value of `joint` follows from the chain (transitively through <mimic>); `visiting`
  /// receives the joints of the way, `joint` first, the one that drives it last.
  Drive drive(const urdf::Joint& joint, std::vector<std::string>& visiting) const {
    const bool cycle = std::find(visiting.begin(), visiting.end(), joint.name) != visiting.end();
    visiting.push_back(joint.name);
    const auto on_chain = actuator_by_joint.find(joint.name);
    if (on_chain != actuator_by_joint.end()) return Drive{on_chain->second, 1.0, 0.0, 0.0};
    if (joint.type == urdf::Joint::FIXED || joint.type == urdf::Joint::FLOATING ||
        joint.type == urdf::Joint::PLANAR) {
      return Drive{};
    }
    if (joint.mimic) {
      if (cycle) {
        throw Error(source, jointElement(joint.name), "mimic cycle through this joint",
                    "a mimic chain must end at a joint without <mimic>");
      }
      const urdf::JointConstSharedPtr leader = urdf.getJoint(joint.mimic->joint_name);
      if (!leader) {
        // Off the chain, the joint is held at its own value instead, and the caller told: the
        // chain does not need it.
        warnings.push_back(source + ": " + jointElement(joint.name) + " mimics joint " +
                           inQuotes(joint.mimic->joint_name) +
                           ", which is not defined in the URDF: it is held at its own value");
        return independentDrive(joint);
      }
      const double m = joint.mimic->multiplier;
      const double o = joint.mimic->offset;
      if (!std::isfinite(m) || !std::isfinite(o)) {
        throw Error(source, jointElement(joint.name), "non-finite number in <mimic>");
      }
      const Drive d = drive(*leader, visiting);
      return Drive{d.actuator, m * d.multiplier, m * d.offset + o, m * d.value + o};
    }
    return independentDrive(joint);
  }

  /// A joint that follows no other: at its value in joint_values, else 0 moved into its limits.
  Drive independentDrive(const urdf::Joint& joint) const {
    Drive d;
    double lower = -std::numeric_limits<double>::infinity();
    double upper = std::numeric_limits<double>::infinity();
    if (joint.type != urdf::Joint::CONTINUOUS && joint.limits) {
      lower = joint.limits->lower;
      upper = joint.limits->upper;
    }
    if (!(lower <= upper)) {
      throw Error(source, jointElement(joint.name),
                  "<limit lower=\"" + formatNumber(lower) + "\"> is above upper=\"" +
                      formatNumber(upper) + "\" or not finite",
                  "lower must not exceed upper");
    }
    const auto given = options.joint_values.find(joint.name);
    if (given != options.joint_values.end()) {
      const double v = given->second;
      if (!std::isfinite(v) || v < lower || v > upper) {
        throw Error(source, "UrdfGeometryOptions::joint_values[" + inQuotes(joint.name) + "]",
                    "the value " + formatNumber(v) + " is outside the joint's limits [" +
                        formatNumber(lower) + ", " + formatNumber(upper) + "]");
      }
      d.value = v;
    } else {
      d.value = std::clamp(0.0, lower, upper);
    }
    held[joint.name] = d.value;
    return d;
  }

  BranchJoint branchJoint(const urdf::Joint& joint, const Isometry3d& X_PJ) const {
    BranchJoint b;
    b.name = joint.name;
    b.X_PJ = X_PJ;
    const Vector3d axis = internal::unitAxis(source, joint);
    if (joint.type == urdf::Joint::PRISMATIC) {
      b.motion = PrismaticMotion{axis};
    } else {
      b.motion = RevoluteMotion{axis};
    }
    std::vector<std::string> visiting;
    const Drive d = drive(joint, visiting);
    internal::checkComposedMimic(source, visiting, d.multiplier, d.offset);
    b.actuator = d.actuator;
    b.multiplier = d.multiplier;
    b.offset = d.offset;
    b.value = d.value;
    return b;
  }

  Isometry3d jointOrigin(const urdf::Joint& joint) const {
    return pose(joint.parent_to_joint_origin_transform, jointElement(joint.name));
  }

  std::map<std::string, Isometry3d> world_pose;  // links standing still: X_WL

  /// X_PC of a joint that stands still (above the chain's base, or above the common ancestor of
  /// a chain through one, or beside the path to it) at its value (joint_values, or 0 moved into
  /// the limits); a joint there driven by the chain is refused.
  Isometry3d fixedJointTransform(const urdf::Joint& joint) const {
    const Isometry3d X_PJ = jointOrigin(joint);
    if (joint.type != urdf::Joint::REVOLUTE && joint.type != urdf::Joint::CONTINUOUS &&
        joint.type != urdf::Joint::PRISMATIC) {
      return X_PJ;
    }
    const BranchJoint b = branchJoint(joint, X_PJ);
    if (b.actuator >= 0) {
      const bool reversed = above_tip_.count(model.baseFrame()) == 0;
      throw Error(source, jointElement(joint.name),
                  std::string("the joint stands ") +
                      (reversed ? "above the chain's common ancestor" : "above the chain's base") +
                      " (or beside it) but follows a chain joint through <mimic>",
                  "joints that do not lie below the chain's base stand still at their values");
    }
    return X_PJ * motionTransform(b.motion, b.value);
  }

  void checkJointValues(const std::set<std::string>& branch_joints) const {
    for (const auto& entry : options.joint_values) {
      const urdf::JointConstSharedPtr joint = urdf.getJoint(entry.first);
      std::string problem;
      if (!joint) {
        problem = "there is no such joint";
      } else if (actuator_by_joint.count(entry.first) > 0) {
        problem = "the joint is on the chain: its value is q";
      } else if (joint->type == urdf::Joint::FIXED || joint->type == urdf::Joint::FLOATING ||
                 joint->type == urdf::Joint::PLANAR) {
        problem = "the joint does not move (it stands at its origin)";
      } else if (branch_joints.count(entry.first) == 0) {
        problem = "the joint is not a joint of the robot's tree";
      } else if (joint->mimic && urdf.getJoint(joint->mimic->joint_name)) {
        problem = "the joint mimics " + inQuotes(joint->mimic->joint_name) + ": set that one";
      }
      if (!problem.empty()) {
        throw Error(source, "UrdfGeometryOptions::joint_values[" + inQuotes(entry.first) + "]",
                    problem, "joint_values sets joints off the chain that nothing drives");
      }
    }
  }

  RobotGeometry load() {
    for (int j = 0; j < model.numActuators(); ++j) actuator_by_joint[model.actuator(j).name] = j;
    std::set<std::string> reversed_frames;
    for (int j = 0; j < model.numActuators(); ++j) {
      reversed_frames.insert(reversedJointFrame(model.actuator(j).name));
    }
    for (size_t f = 0; f < model.frames().size(); ++f) {
      const std::string& name = model.frames()[f].name;
      if (reversed_frames.count(name) > 0 && !urdf.getLink(name)) continue;
      if (!urdf.getLink(name)) {
        throw Error(source, linkElement(name),
                    "the kinematic model's frame " + inQuotes(name) + " is not a link of robot " +
                        inQuotes(urdf.getName()),
                    "load the KinematicModel from the same URDF");
      }
      frame_by_link[name] = static_cast<int>(f);
    }
    for (const auto& entry : actuator_by_joint) {
      const urdf::JointConstSharedPtr joint = urdf.getJoint(entry.first);
      const std::string& moving = model.actuator(entry.second).child_frame;
      if (!joint ||
          (joint->child_link_name != moving && reversedJointFrame(joint->name) != moving)) {
        throw Error(source, jointElement(entry.first),
                    "the kinematic model's joint does not match the URDF's",
                    "load the KinematicModel from the same URDF");
      }
    }

    std::set<std::string> excluded;
    for (const std::string& name : options.excluded_links) {
      if (!urdf.getLink(name)) {
        throw Error(source, "UrdfGeometryOptions::excluded_links[" + inQuotes(name) + "]",
                    "robot " + inQuotes(urdf.getName()) + " has no such link");
      }
      excluded.insert(name);
    }
    RobotGeometry out;
    out.source = source;
    out.robot = urdf.getName();
    out.visual = options.visual;
    std::set<std::string> branch_joints;
    const urdf::LinkConstSharedPtr base_link = urdf.getLink(model.baseFrame());
    const urdf::LinkConstSharedPtr tip_link = urdf.getLink(model.tipFrame());
    std::set<std::string>& above_tip = above_tip_;
    for (urdf::LinkConstSharedPtr l = tip_link; l;) {
      above_tip.insert(l->name);
      l = l->parent_joint ? urdf.getLink(l->parent_joint->parent_link_name) : nullptr;
    }
    // Every link of the URDF, from the root. Links above the base (or, for a chain through a
    // common ancestor, above A) and beside the path to it stand still at their joint values:
    // they are rigidly attached to the frame they are placed from, A or the base B.
    int anchor_frame = -1;
    int attach_frame = frame_by_link.at(base_link->name);
    urdf::LinkConstSharedPtr attach = base_link;
    if (above_tip.count(base_link->name) == 0) {
      while (above_tip.count(attach->name) == 0) {
        attach = urdf.getLink(attach->parent_joint->parent_link_name);
      }
      anchor_frame = frame_by_link.at(attach->name);
      attach_frame = anchor_frame;
      out.anchor_frame = anchor_frame;
      out.anchor_link = attach->name;
    }
    Isometry3d X_WA = Isometry3d::Identity();  // A (or B) in W at the joint values
    for (urdf::LinkConstSharedPtr l = attach; l->parent_joint;) {
      const urdf::Joint& joint = *l->parent_joint;
      X_WA = fixedJointTransform(joint) * X_WA;
      if (joint.type != urdf::Joint::FIXED) branch_joints.insert(joint.name);
      l = urdf.getLink(joint.parent_link_name);
    }
    const urdf::LinkConstSharedPtr start = urdf.getRoot();
    out.world_link = start->name;
    if (anchor_frame >= 0) {
      out.X_WN = X_WA;
    } else {
      out.X_WB = X_WA;
    }
    // Breadth-first from the root: parents before children.
    struct Item {
      urdf::LinkConstSharedPtr link;
      int parent;  // index into out.links
      bool above;  // stands still: X_WL in X_ML until re-expressed in A (or B)
    };
    std::deque<Item> queue{{start, -1, start != attach}};
    while (!queue.empty()) {
      const Item item = queue.front();
      queue.pop_front();
      const urdf::Link& link = *item.link;
      LinkGeometry g;
      g.link = link.name;
      const auto frame = frame_by_link.find(link.name);
      bool above = false;
      if (frame != frame_by_link.end()) {
        g.frame = frame->second;
        if (item.parent >= 0) g.parent_link = out.links[static_cast<size_t>(item.parent)].link;
      } else if (item.above) {
        // A link above A (or B) or beside the path to it: X_WL at the joint values.
        above = true;
        g.frame = attach_frame;
        if (item.parent >= 0) {
          const LinkGeometry& parent = out.links[static_cast<size_t>(item.parent)];
          g.parent_link = parent.link;
          g.X_ML = world_pose.at(parent.link) * fixedJointTransform(*link.parent_joint);
          if (link.parent_joint->type != urdf::Joint::FIXED) {
            branch_joints.insert(link.parent_joint->name);
          }
        }
        world_pose[link.name] = g.X_ML;
      } else {
        const LinkGeometry& parent = out.links.at(static_cast<size_t>(item.parent));
        const urdf::Joint& joint = *link.parent_joint;
        g.parent_link = parent.link;
        g.frame = parent.frame;
        g.branch = parent.branch;
        const Isometry3d X_PJ = parent.X_ML * jointOrigin(joint);
        if (joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS ||
            joint.type == urdf::Joint::PRISMATIC) {
          branch_joints.insert(joint.name);
          g.branch.push_back(branchJoint(joint, X_PJ));
          g.X_ML = Isometry3d::Identity();
        } else {
          // fixed; floating and planar joints stand at their origin
          g.X_ML = X_PJ;
        }
      }
      const bool children_above = above;
      readGeometry(link, g);
      if (excluded.count(link.name) > 0) {
        if (!g.elements.empty()) out.excluded_links.push_back(link.name);
        g.elements.clear();
      }
      out.links.push_back(std::move(g));
      const int index = static_cast<int>(out.links.size()) - 1;
      std::vector<urdf::LinkSharedPtr> children = link.child_links;
      std::sort(children.begin(), children.end(),
                [](const urdf::LinkSharedPtr& a, const urdf::LinkSharedPtr& b) {
                  return a->name < b->name;
                });
      for (const urdf::LinkSharedPtr& child : children) {
        queue.push_back({child, index, children_above});
      }
    }
    // Links standing still: X_AL = X_WA^-1 X_WL.
    for (LinkGeometry& g : out.links) {
      if (world_pose.count(g.link) > 0) g.X_ML = X_WA.inverse() * g.X_ML;
    }
    checkJointValues(branch_joints);
    out.held_joints = held;
    out.warnings = warnings;
    return out;
  }
};

}  // namespace

RobotGeometry loadUrdfGeometryFromString(const std::string& xml, const KinematicModel& model,
                                         const UrdfGeometryOptions& options,
                                         const std::string& source_name,
                                         const std::string& base_dir) {
  TiXmlDocument doc;
  std::string messages;
  const urdf::ModelInterfaceSharedPtr urdf = internal::parseUrdf(xml, source_name, doc, messages);
  Loader loader(*urdf, doc, model, options, source_name, base_dir, messages,
                options.visual ? "visual" : "collision");
  return loader.load();
}

RobotGeometry loadUrdfGeometry(const std::string& path, const KinematicModel& model,
                               const UrdfGeometryOptions& options) {
  const std::string text = readTextFile(path);
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  return loadUrdfGeometryFromString(text, model, options, path, absolute.parent_path().string());
}

}  // namespace cyclik
