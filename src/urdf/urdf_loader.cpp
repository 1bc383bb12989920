#include "cyclik/urdf/urdf_loader.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <locale>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "cyclik/kinematics/error.hpp"
#include "urdf_document.hpp"
#include "urdfdom_log.hpp"
#include "xml_depth.hpp"

namespace cyclik {

namespace {

// ----------------------------------------------------------------------------------------------
// Message helpers

using internal::jointElement;
using internal::joinNames;
using internal::linkElement;

std::string lineOf(const TiXmlNode& node) { return "line " + std::to_string(node.Row()); }

const char* jointTypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

const char* const kJointTypesHint =
    "URDF joint types are revolute, continuous, prismatic, fixed, floating and planar";

// ----------------------------------------------------------------------------------------------
// Diagnosis of a URDF that urdfdom rejected, on the TinyXML document

enum class TokenKind { kNumber, kNotANumber, kNonFinite };

/// Classifies a token the way urdfdom reads numbers (a whole-token decimal number in the classic
/// locale), telling non-finite values (nan, inf, overflow) apart from text that is no number.
TokenKind classifyToken(const std::string& token) {
  const char* first = token.data();
  const char* const last = first + token.size();
  if (first != last && *first == '+') {
    ++first;  // from_chars does not take a '+', urdfdom's stream does
    if (first != last && (*first == '-' || *first == '+')) return TokenKind::kNotANumber;
  }
  double value = 0.0;
  const std::from_chars_result result = std::from_chars(first, last, value);
  if (result.ptr != last) return TokenKind::kNotANumber;
  if (result.ec == std::errc::result_out_of_range) {
    // Overflow is rejected by urdfdom, underflow (to 0 or a denormal) is not.
    std::istringstream in(token);
    in.imbue(std::locale::classic());
    in >> value;
    return in.fail() ? TokenKind::kNonFinite : TokenKind::kNumber;
  }
  if (result.ec != std::errc()) return TokenKind::kNotANumber;
  return std::isfinite(value) ? TokenKind::kNumber : TokenKind::kNonFinite;
}

/// Checks that attribute `attribute` of `element`, if present, holds `count` finite numbers.
/// @throws Error naming `owner` (e.g. "joint 'j'"), the element and the attribute.
void checkNumbers(const std::string& source, const std::string& owner, const TiXmlElement& element,
                  const char* attribute, size_t count) {
  const char* const text = element.Attribute(attribute);
  if (text == nullptr) return;
  const std::string where = owner + " <" + element.Value() + " " + attribute + "=\"" + text + "\">";
  std::istringstream tokens{std::string(text)};
  std::string token;
  size_t found = 0;
  while (tokens >> token) {
    ++found;
    switch (classifyToken(token)) {
      case TokenKind::kNotANumber:
        throw Error(source, where, inQuotes(token) + " is not a number (" + lineOf(element) + ")");
      case TokenKind::kNonFinite:
        throw Error(source, where,
                    "non-finite number " + inQuotes(token) + " (" + lineOf(element) + ")",
                    "URDF numbers must be finite; nan, inf and overflowing values are not allowed");
      case TokenKind::kNumber:
        break;
    }
  }
  if (found != count) {
    throw Error(source, where,
                "has " + std::to_string(found) + (found == 1 ? " number, " : " numbers, ") +
                    std::to_string(count) + " expected (" + lineOf(element) + ")");
  }
}

/// urdfdom 3.0 accepts version "x.y" with x = 1 and y = 0 only (strtol on each part).
bool isVersion10(const std::string& version) {
  const size_t dot = version.find('.');
  if (dot == std::string::npos || version.find('.', dot + 1) != std::string::npos) return false;
  auto integer = [](const std::string& part, long& value) {
    if (part.empty()) return false;
    char* end = nullptr;
    value = std::strtol(part.c_str(), &end, 10);
    return end != part.c_str() && *end == '\0';
  };
  long major = -1;
  long minor = -1;
  return integer(version.substr(0, dot), major) && integer(version.substr(dot + 1), minor) &&
         major == 1 && minor == 0;
}

bool isJointType(const std::string& type) {
  static const std::set<std::string> kTypes = {"revolute", "continuous", "prismatic",
                                               "fixed",    "floating",   "planar"};
  return kTypes.count(type) > 0;
}

/// The <robot> element, after the checks of its own attributes urdfdom applies.
const TiXmlElement& checkRobotElement(const TiXmlDocument& doc, const std::string& source) {
  const TiXmlElement* const robot = doc.FirstChildElement("robot");
  if (robot == nullptr) {
    const TiXmlElement* const root = doc.RootElement();
    throw Error(source, root != nullptr ? "<" + std::string(root->Value()) + ">" : "document",
                "the document has no <robot> element",
                "a URDF document's root element is <robot name=\"...\">");
  }
  if (robot->Attribute("name") == nullptr) {
    throw Error(source, "<robot>",
                "the <robot> element has no name attribute (" + lineOf(*robot) + ")");
  }
  if (const char* const version = robot->Attribute("version")) {
    if (!isVersion10(version)) {
      throw Error(source, "<robot version=\"" + std::string(version) + "\">",
                  "URDF version " + inQuotes(version) + " is not supported",
                  "urdfdom 3.0 reads version=\"1.0\" only; drop the attribute or set it to 1.0");
    }
  }
  return *robot;
}

/// The line of each <link>, by name: every link named, none twice, at least one.
std::map<std::string, int> linkLines(const TiXmlElement& robot, const std::string& source) {
  std::map<std::string, int> link_rows;
  for (const TiXmlElement* link = robot.FirstChildElement("link"); link != nullptr;
       link = link->NextSiblingElement("link")) {
    const char* const name = link->Attribute("name");
    if (name == nullptr) {
      throw Error(source, "<link> on " + lineOf(*link), "the link has no name attribute");
    }
    const auto inserted = link_rows.emplace(name, link->Row());
    if (!inserted.second) {
      throw Error(source, linkElement(name),
                  "the link is defined twice, on lines " + std::to_string(inserted.first->second) +
                      " and " + std::to_string(link->Row()));
    }
  }
  if (link_rows.empty()) throw Error(source, "<robot>", "the robot has no <link> element");
  return link_rows;
}

/// The checks of a joint's <limit> (required on revolute and prismatic joints, with effort
/// and velocity) and <mimic> (naming its leader) urdfdom applies.
void checkLimitAndMimic(const TiXmlElement& joint, const std::string& type,
                        const std::string& element, const std::string& source) {
  const TiXmlElement* const limit = joint.FirstChildElement("limit");
  if (limit == nullptr && (type == "revolute" || type == "prismatic")) {
    throw Error(source, element,
                "the " + type + " joint has no <limit> element (" + lineOf(joint) + ")",
                "urdfdom requires <limit effort=\"...\" velocity=\"...\"> on revolute and "
                "prismatic joints; lower and upper default to 0");
  }
  if (limit != nullptr) {
    for (const char* attribute : {"lower", "upper", "effort", "velocity"}) {
      checkNumbers(source, element, *limit, attribute, 1);
    }
    for (const char* attribute : {"effort", "velocity"}) {
      if (limit->Attribute(attribute) == nullptr) {
        throw Error(source, element + " <limit>",
                    "the <limit> has no " + std::string(attribute) + " attribute (" +
                        lineOf(*limit) + ")",
                    "urdfdom requires effort and velocity in every <limit>");
      }
    }
  }
  if (const TiXmlElement* mimic = joint.FirstChildElement("mimic")) {
    if (mimic->Attribute("joint") == nullptr) {
      throw Error(source, element + " <mimic>",
                  "the <mimic> names no joint (" + lineOf(*mimic) + ")",
                  "write <mimic joint=\"leader\" multiplier=\"1\" offset=\"0\"/>");
    }
    checkNumbers(source, element, *mimic, "multiplier", 1);
    checkNumbers(source, element, *mimic, "offset", 1);
  }
}

/// One <joint> as the link tree sees it, after the checks urdfdom applies to it, in its order:
/// a name, a known type, numbers in <origin> and <axis>, <limit> and <mimic>, parent and child.
internal::TreeJoint treeJointOf(const TiXmlElement& joint, const std::string& source) {
  const char* const name = joint.Attribute("name");
  if (name == nullptr) {
    throw Error(source, "<joint> on " + lineOf(joint), "the joint has no name attribute");
  }
  const std::string element = jointElement(name);
  const char* const type_attribute = joint.Attribute("type");
  if (type_attribute == nullptr) {
    throw Error(source, element, "the joint has no type attribute (" + lineOf(joint) + ")",
                kJointTypesHint);
  }
  const std::string type = type_attribute;
  if (!isJointType(type)) {
    throw Error(source, element,
                "unknown joint type " + inQuotes(type) + " (" + lineOf(joint) + ")",
                kJointTypesHint);
  }
  if (const TiXmlElement* origin = joint.FirstChildElement("origin")) {
    checkNumbers(source, element, *origin, "xyz", 3);
    checkNumbers(source, element, *origin, "rpy", 3);
  }
  if (const TiXmlElement* axis = joint.FirstChildElement("axis")) {
    checkNumbers(source, element, *axis, "xyz", 3);
  }
  checkLimitAndMimic(joint, type, element, source);
  internal::TreeJoint xml{name, {}, {}};
  for (const char* tag : {"parent", "child"}) {
    const TiXmlElement* const link = joint.FirstChildElement(tag);
    const char* const link_name = link != nullptr ? link->Attribute("link") : nullptr;
    if (link_name == nullptr) {
      throw Error(
          source, element,
          "the joint has no <" + std::string(tag) + " link=\"...\"> (" + lineOf(joint) + ")");
    }
    (std::string(tag) == "parent" ? xml.parent : xml.child) = link_name;
  }
  return xml;
}

/// The joints, in the order urdfdom checks them: each one checked by treeJointOf(), none twice.
std::vector<internal::TreeJoint> treeJoints(const TiXmlElement& robot, const std::string& source) {
  std::vector<internal::TreeJoint> joints;
  std::map<std::string, int> joint_rows;
  for (const TiXmlElement* joint = robot.FirstChildElement("joint"); joint != nullptr;
       joint = joint->NextSiblingElement("joint")) {
    internal::TreeJoint xml = treeJointOf(*joint, source);
    const auto inserted = joint_rows.emplace(xml.name, joint->Row());
    if (!inserted.second) {
      throw Error(source, jointElement(xml.name),
                  "the joint is defined twice, on lines " + std::to_string(inserted.first->second) +
                      " and " + std::to_string(joint->Row()));
    }
    joints.push_back(std::move(xml));
  }
  return joints;
}

/// Refuses joints that name undefined links, joints that do not make a tree (checkLinkTree())
/// and links that make several trees.
void checkTreeOfLinks(const std::vector<internal::TreeJoint>& joints,
                      const std::map<std::string, int>& link_rows, const std::string& source) {
  std::set<std::string> children;
  for (const internal::TreeJoint& joint : joints) {
    for (const std::string* link : {&joint.parent, &joint.child}) {
      if (link_rows.count(*link) == 0) {
        throw Error(source, jointElement(joint.name),
                    std::string(link == &joint.parent ? "parent" : "child") + " link " +
                        inQuotes(*link) + " is not defined",
                    "every link a joint names needs a <link name=\"" + *link + "\"/>");
      }
    }
    children.insert(joint.child);
  }
  internal::checkLinkTree(joints, source);
  std::vector<std::string> roots;
  for (const auto& link : link_rows) {
    if (children.count(link.first) == 0) roots.push_back(link.first);
  }
  if (roots.size() > 1) {  // none: checkLinkTree() found the cycle
    throw Error(source, "<robot>", "the URDF has several root links: " + joinNames(roots),
                "a URDF is a tree with one root link; connect the others to it with joints");
  }
}

/// Finds why urdfdom rejected a well-formed XML document and throws it as an Error naming the
/// element. Falls back to urdfdom's own messages when no check here explains the failure.
[[noreturn]] void diagnoseRejectedUrdf(const TiXmlDocument& doc, const std::string& source,
                                       const std::string& urdfdom_messages) {
  const TiXmlElement& robot = checkRobotElement(doc, source);
  const std::map<std::string, int> link_rows = linkLines(robot, source);
  checkTreeOfLinks(treeJoints(robot, source), link_rows, source);
  throw Error(source, "<robot>", "urdfdom could not parse the URDF",
              urdfdom_messages.empty() ? std::string() : "urdfdom says: " + urdfdom_messages);
}

// ----------------------------------------------------------------------------------------------
// The chain

void checkFinite(const std::string& source, const std::string& element, const char* what,
                 std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) {
      throw Error(source, element, std::string("non-finite number in ") + what,
                  "URDF numbers must be finite");
    }
  }
}

/// X_PJ of a URDF joint: the joint frame in its parent link's frame.
Isometry3d jointPlacement(const std::string& source, const urdf::Joint& joint) {
  const urdf::Pose& pose = joint.parent_to_joint_origin_transform;
  const std::string element = jointElement(joint.name);
  checkFinite(source, element, "<origin xyz>", {pose.position.x, pose.position.y, pose.position.z});
  checkFinite(source, element, "<origin rpy>",
              {pose.rotation.x, pose.rotation.y, pose.rotation.z, pose.rotation.w});
  // urdf::Rotation stores x, y, z, w; Eigen's constructor takes w first.
  Eigen::Quaterniond rotation(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  if (rotation.norm() < 1e-9) {
    throw Error(source, element, "the <origin> rotation is not a rotation (zero quaternion)");
  }
  rotation.normalize();
  Isometry3d X_PJ = Isometry3d::Identity();
  X_PJ.linear() = rotation.toRotationMatrix();
  X_PJ.translation() = Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X_PJ;
}

/// The limits of a revolute or prismatic joint on the chain (see loadUrdfModel() for the rule on
/// limits at or beyond +-FLT_MAX).
JointLimits chainLimits(const std::string& source, const urdf::Joint& joint) {
  const std::string element = jointElement(joint.name);
  if (!joint.limits) {
    throw Error(source, element,
                "the " + std::string(jointTypeName(joint.type)) + " joint has no <limit>");
  }
  const double lower = joint.limits->lower;
  const double upper = joint.limits->upper;
  checkFinite(source, element, "<limit lower>", {lower});
  checkFinite(source, element, "<limit upper>", {upper});
  const std::string limit =
      "<limit lower=\"" + formatNumber(lower) + "\" upper=\"" + formatNumber(upper) + "\">";
  if (lower > upper) {
    throw Error(source, element,
                "<limit lower=\"" + formatNumber(lower) + "\"> is above upper=\"" +
                    formatNumber(upper) + "\"",
                "lower must not exceed upper");
  }
  constexpr double kNoLimit = std::numeric_limits<float>::max();
  const int unlimited_sides = (lower <= -kNoLimit ? 1 : 0) + (upper >= kNoLimit ? 1 : 0);
  if (std::abs(lower) < kNoLimit && std::abs(upper) < kNoLimit) return {lower, upper};
  if (joint.type == urdf::Joint::REVOLUTE && unlimited_sides == 2) return JointLimits::unbounded();
  const std::string hint =
      "limits at or beyond +-" + formatNumber(kNoLimit) +
      " (FLT_MAX) stand for no limit: a revolute joint with both is unbounded, like a continuous "
      "one; give finite limits otherwise";
  if (joint.type == urdf::Joint::PRISMATIC) {
    throw Error(source, element,
                "the prismatic joint's " + limit +
                    " reaches beyond +-FLT_MAX, and a prismatic joint cannot be unbounded",
                hint);
  }
  throw Error(source, element,
              limit + (unlimited_sides == 1 ? " is without limit on one side only"
                                            : " lies beyond +-FLT_MAX on the same side"),
              hint);
}

/// Follows the <mimic> leaders of `joint` on the chain to the joint that drives it: each must be
/// defined and on the chain, they must not come back to a joint of the way (a mimic cycle), and
/// the composed map must stay finite.
void checkMimicChain(const urdf::ModelInterface& urdf, const std::string& source,
                     const urdf::Joint& joint, const std::set<std::string>& chain_joints,
                     const std::string& chain_name) {
  std::vector<std::string> names{joint.name};
  double multiplier = 1.0;
  double offset = 0.0;
  for (const urdf::Joint* current = &joint; current->mimic;) {
    const urdf::JointMimic& mimic = *current->mimic;
    const std::string element = jointElement(current->name);
    checkFinite(source, element, "<mimic multiplier>", {mimic.multiplier});
    checkFinite(source, element, "<mimic offset>", {mimic.offset});
    const std::string leader_name = mimic.joint_name;
    if (std::find(names.begin(), names.end(), leader_name) != names.end()) {
      std::string cycle;
      for (const std::string& name : names) cycle += inQuotes(name) + " -> ";
      throw Error(source, jointElement(joint.name), "mimic cycle " + cycle + inQuotes(leader_name),
                  "a mimic chain must end at a joint without <mimic>");
    }
    if (chain_joints.count(leader_name) == 0) {
      const std::string leader = "mimics joint " + inQuotes(leader_name);
      if (!urdf.getJoint(leader_name)) {
        throw Error(source, element, leader + ", which is not defined in the URDF",
                    "check the name in <mimic joint=\"...\">");
      }
      throw Error(source, element, leader + ", which is not in the chain " + chain_name,
                  "a mimic joint's leader must be on the chain; choose another base or "
                  "tip link");
    }
    // theta_joint = multiplier * theta_current + offset, theta_current = m theta_leader + o.
    offset += multiplier * mimic.offset;
    multiplier *= mimic.multiplier;
    names.push_back(leader_name);
    internal::checkComposedMimic(source, names, multiplier, offset);
    const urdf::JointConstSharedPtr leader = urdf.getJoint(leader_name);
    if (leader->type == urdf::Joint::FIXED) break;  // the model builder refuses it by name
    current = leader.get();
  }
}

urdf::LinkConstSharedPtr findLink(const urdf::ModelInterface& urdf, const std::string& source,
                                  const std::string& name, const char* role) {
  urdf::LinkConstSharedPtr link = urdf.getLink(name);
  if (link) return link;
  std::vector<std::string> names;
  for (const auto& entry : urdf.links_) names.push_back(entry.first);
  throw Error(
      source, linkElement(name),
      std::string("the ") + role + " link is not a link of robot " + inQuotes(urdf.getName()),
      "its links are " + joinNames(names));
}

/// The leaf links at or below `base`, sorted by name.
std::vector<std::string> leavesBelow(const urdf::Link& base) {
  std::vector<std::string> leaves;
  std::vector<const urdf::Link*> stack{&base};
  while (!stack.empty()) {
    const urdf::Link* const link = stack.back();
    stack.pop_back();
    if (link->child_links.empty()) leaves.push_back(link->name);
    for (const urdf::LinkSharedPtr& child : link->child_links) stack.push_back(child.get());
  }
  std::sort(leaves.begin(), leaves.end());
  return leaves;
}

/// Refuses a robot length that is negative, NaN or infinite (0 asks for the estimate).
void checkChainLength(const UrdfChain& chain, const std::string& source) {
  if (!(std::isfinite(chain.length) && chain.length >= 0.0)) {
    throw Error(source, "UrdfChain::length",
                "the robot length " + formatNumber(chain.length) + " is not positive and finite",
                "give the length W in metres, or 0 to estimate it from the model");
  }
}

/// The chain's base link (the root if none is given) and tip link (the one leaf below the base
/// if none is given), distinct.
std::pair<urdf::LinkConstSharedPtr, urdf::LinkConstSharedPtr> findBaseAndTip(
    const urdf::ModelInterface& urdf, const UrdfChain& chain, const std::string& source) {
  const urdf::LinkConstSharedPtr base =
      chain.base_link.empty() ? urdf.getRoot() : findLink(urdf, source, chain.base_link, "base");
  if (!base) throw Error(source, "<robot>", "the URDF has no root link");
  urdf::LinkConstSharedPtr tip;
  if (chain.tip_link.empty()) {
    const std::vector<std::string> leaves = leavesBelow(*base);
    if (leaves.size() != 1 || leaves.front() == base->name) {
      throw Error(source, linkElement(base->name),
                  leaves.size() > 1
                      ? "no tip link given and the base link has several leaf links below it: " +
                            joinNames(leaves, 20)
                      : std::string("no tip link given and the base link has no link below it"),
                  "set UrdfChain::tip_link");
    }
    tip = urdf.getLink(leaves.front());
  } else {
    tip = findLink(urdf, source, chain.tip_link, "tip");
  }
  if (tip->name == base->name) {
    throw Error(source, linkElement(tip->name), "the tip link is the base link",
                "choose a tip link below the base link");
  }
  return {base, tip};
}

/// The links from `from` up to the root, `from` first; `joints_up` receives the joints between
/// them, the parent joint of `from` first.
std::vector<std::string> pathToRoot(const urdf::ModelInterface& urdf, const std::string& source,
                                    const urdf::LinkConstSharedPtr& from,
                                    std::vector<urdf::JointConstSharedPtr>& joints_up) {
  std::vector<std::string> names{from->name};
  joints_up.clear();
  for (urdf::LinkConstSharedPtr link = from; link->parent_joint;) {
    const urdf::JointConstSharedPtr joint = link->parent_joint;  // a tree: parseUrdf()
    joints_up.push_back(joint);
    link = urdf.getLink(joint->parent_link_name);
    if (!link) {
      throw Error(source, jointElement(joint->name),
                  "parent link " + inQuotes(joint->parent_link_name) + " is not defined");
    }
    names.push_back(link->name);
  }
  return names;
}

/// The joints of the chain from base to tip, in order: up from the base to the nearest common
/// ancestor of base and tip (each traversed backwards), then down to the tip (the tip below
/// the base: no joint up).
struct ChainPath {
  std::vector<urdf::JointConstSharedPtr> up;    ///< from the base up to the common ancestor
  std::vector<urdf::JointConstSharedPtr> down;  ///< from the common ancestor down to the tip
};

ChainPath pathBetween(const urdf::ModelInterface& urdf, const std::string& source,
                      const urdf::LinkConstSharedPtr& base, const urdf::LinkConstSharedPtr& tip) {
  std::vector<urdf::JointConstSharedPtr> tip_up;
  std::vector<urdf::JointConstSharedPtr> base_up;
  const std::vector<std::string> tip_path = pathToRoot(urdf, source, tip, tip_up);
  const std::vector<std::string> base_path = pathToRoot(urdf, source, base, base_up);
  size_t up_count = base_path.size();  // joints from the base up to the common ancestor
  size_t down_count = 0;               // joints from the common ancestor down to the tip
  for (size_t i = 0; i < base_path.size(); ++i) {
    const auto found = std::find(tip_path.begin(), tip_path.end(), base_path[i]);
    if (found != tip_path.end()) {
      up_count = i;
      down_count = static_cast<size_t>(found - tip_path.begin());
      break;
    }
  }
  if (up_count == base_path.size()) {
    throw Error(
        source, linkElement(tip->name),
        "the tip link and the base link " + inQuotes(base->name) + " have no common ancestor",
        "a URDF is a tree with one root link");
  }
  ChainPath path;
  path.up.assign(base_up.begin(), base_up.begin() + static_cast<long>(up_count));
  path.down.assign(tip_up.begin(), tip_up.begin() + static_cast<long>(down_count));
  std::reverse(path.down.begin(), path.down.end());
  return path;
}

/// What addChainJoint() needs to know of the whole chain.
struct ChainContext {
  const urdf::ModelInterface& urdf;
  const std::string& source;
  std::set<std::string> joint_names;  ///< the joints on the chain, for checkMimicChain()
  std::string name;                   ///< "base -> tip", for messages
};

/// Adds `joint` to the chain, `reversed` if it is traversed from child to parent: X_CP =
/// (X_PJ X_JC(theta))^-1 = X_JC(theta)^-1 X_PJ^-1, the motion about -axis by theta (moving frame
/// "<joint>/reversed", the joint frame as fixed in the parent) followed by the fixed X_PJ^-1 to
/// the parent link.
void addChainJoint(KinematicModelBuilder& builder, const ChainContext& chain,
                   const urdf::JointConstSharedPtr& joint, bool reversed) {
  const std::string& source = chain.source;
  const std::string element = jointElement(joint->name);
  const Isometry3d X_PJ = reversed ? Isometry3d::Identity() : jointPlacement(source, *joint);
  const std::string frame = reversed ? reversedJointFrame(joint->name) : joint->child_link_name;
  const auto addParentLink = [&] {
    if (reversed) {
      builder.addFixed(joint->name + "/origin", jointPlacement(source, *joint).inverse(),
                       joint->parent_link_name);
    }
  };
  switch (joint->type) {
    case urdf::Joint::FIXED:
      if (reversed) {
        builder.addFixed(joint->name, jointPlacement(source, *joint).inverse(),
                         joint->parent_link_name);
      } else {
        builder.addFixed(joint->name, X_PJ, joint->child_link_name);
      }
      break;
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
    case urdf::Joint::PRISMATIC: {
      const Vector3d axis = reversed ? Vector3d(-internal::unitAxis(source, *joint))
                                     : internal::unitAxis(source, *joint);
      const JointMotion motion = joint->type == urdf::Joint::PRISMATIC
                                     ? JointMotion{PrismaticMotion{axis}}
                                     : JointMotion{RevoluteMotion{axis}};
      if (joint->mimic) {
        const urdf::JointMimic& mimic = *joint->mimic;
        checkMimicChain(chain.urdf, source, *joint, chain.joint_names, chain.name);
        builder.addMimicJoint(joint->name, X_PJ, motion, mimic.joint_name, mimic.multiplier,
                              mimic.offset, frame);
        addParentLink();
        break;
      }
      // A continuous joint's <limit> is ignored.
      const JointLimits limits = joint->type == urdf::Joint::CONTINUOUS
                                     ? JointLimits::unbounded()
                                     : chainLimits(source, *joint);
      builder.addJoint(joint->name, X_PJ, motion, limits, frame);
      addParentLink();
      break;
    }
    default:
      throw Error(source, element,
                  "a " + std::string(jointTypeName(joint->type)) +
                      " joint cannot be on the chain " + chain.name,
                  "chains have revolute, continuous, prismatic and fixed joints only; choose a "
                  "base and tip link that leave it out");
  }
}

KinematicModel buildChain(const urdf::ModelInterface& urdf, const UrdfChain& chain,
                          const std::string& source) {
  checkChainLength(chain, source);
  const auto [base, tip] = findBaseAndTip(urdf, chain, source);
  const ChainPath path = pathBetween(urdf, source, base, tip);
  ChainContext context{urdf, source, {}, base->name + " -> " + tip->name};
  for (const auto& joint : path.up) context.joint_names.insert(joint->name);
  for (const auto& joint : path.down) context.joint_names.insert(joint->name);
  KinematicModelBuilder builder(base->name, urdf.getName());
  for (const auto& joint : path.up) addChainJoint(builder, context, joint, true);
  for (const auto& joint : path.down) addChainJoint(builder, context, joint, false);
  if (chain.length > 0.0) builder.setLength(chain.length);
  return builder.build();
}

}  // namespace

// ----------------------------------------------------------------------------------------------
// Shared with the geometry loader (urdf_document.hpp)

void internal::checkLinkTree(const std::vector<TreeJoint>& joints, const std::string& source) {
  std::map<std::string, const TreeJoint*> parent_joint;  // by child link
  for (const TreeJoint& joint : joints) {
    if (joint.parent == joint.child) {
      throw Error(source, jointElement(joint.name),
                  "the joint's parent and child are the same link " + inQuotes(joint.child),
                  "a joint connects a parent link to another, child link");
    }
    const auto inserted = parent_joint.emplace(joint.child, &joint);
    if (!inserted.second) {
      throw Error(source, linkElement(joint.child),
                  "the link is the child of two joints, " + inQuotes(inserted.first->second->name) +
                      " and " + inQuotes(joint.name),
                  "a URDF is a tree: every link has at most one parent joint");
    }
  }
  // Each link has one parent joint at most: the way up from a link ends at a root, or comes back
  // to a link on it.
  std::set<std::string> reach_a_root;
  for (const auto& entry : parent_joint) {
    std::vector<std::string> way;          // links, from entry.first up
    std::map<std::string, size_t> on_way;  // their indices in `way`
    for (std::string link = entry.first; reach_a_root.count(link) == 0;) {
      const auto again = on_way.find(link);
      if (again != on_way.end()) {
        std::vector<std::string> cycle;
        for (size_t l = again->second; l < way.size(); ++l) {
          cycle.push_back(parent_joint.at(way[l])->name);
        }
        throw Error(source, jointElement(cycle.front()),
                    "the joints " + joinNames(cycle) + " form a cycle: link " + inQuotes(link) +
                        " is its own ancestor",
                    "a URDF is a tree with one root link");
      }
      on_way.emplace(link, way.size());
      way.push_back(link);
      const auto up = parent_joint.find(link);
      if (up == parent_joint.end()) break;  // a root
      link = up->second->parent;
    }
    reach_a_root.insert(way.begin(), way.end());
  }
}

Vector3d internal::unitAxis(const std::string& source, const urdf::Joint& joint) {
  const std::string element = jointElement(joint.name);
  const Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
  checkFinite(source, element, "<axis xyz>", {axis.x(), axis.y(), axis.z()});
  const double largest = axis.cwiseAbs().maxCoeff();
  if (largest == 0.0) {
    throw Error(source, element,
                "the axis is zero (<axis xyz=\"" + formatNumber(axis.x()) + " " +
                    formatNumber(axis.y()) + " " + formatNumber(axis.z()) + "\">)",
                "give the " + std::string(jointTypeName(joint.type)) +
                    " joint a non-zero <axis xyz>; a missing <axis> means (1, 0, 0)");
  }
  return (axis / largest).normalized();
}

void internal::checkComposedMimic(const std::string& source, const std::vector<std::string>& joints,
                                  double multiplier, double offset) {
  const bool multiplier_finite = std::isfinite(multiplier);
  if (multiplier_finite && std::isfinite(offset)) return;
  std::string leaders;
  for (size_t i = 1; i < joints.size(); ++i) leaders += (i > 1 ? " -> " : "") + inQuotes(joints[i]);
  throw Error(source, jointElement(joints.front()),
              "mimics " + leaders + " with a composed " +
                  (multiplier_finite ? "offset " + formatNumber(offset)
                                     : "multiplier " + formatNumber(multiplier)) +
                  " that is not finite",
              "each <mimic> is finite, but theta = multiplier * q + offset composed along the "
              "chain of mimics overflows");
}

namespace {

/// checkLinkTree() on the joints of the XML that name a parent and a child link. urdfdom links a
/// self-parented link into its own child list and the links of a cycle into each other's, shared
/// pointers it never frees, even when it then refuses the document. Joints defined twice are
/// left to urdfdom, which refuses them before it links anything.
void checkXmlLinkTree(const TiXmlDocument& doc, const std::string& source) {
  const TiXmlElement* const robot = doc.FirstChildElement("robot");
  if (robot == nullptr) return;
  std::vector<internal::TreeJoint> joints;
  std::set<std::string> names;
  for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint != nullptr;
       joint = joint->NextSiblingElement("joint")) {
    const char* const name = joint->Attribute("name");
    const TiXmlElement* const parent = joint->FirstChildElement("parent");
    const TiXmlElement* const child = joint->FirstChildElement("child");
    if (name == nullptr || parent == nullptr || child == nullptr) continue;
    const char* const parent_link = parent->Attribute("link");
    const char* const child_link = child->Attribute("link");
    if (parent_link == nullptr || child_link == nullptr) continue;
    if (!names.insert(name).second) return;
    joints.push_back({name, parent_link, child_link});
  }
  internal::checkLinkTree(joints, source);
}

}  // namespace

std::string internal::joinNames(const std::vector<std::string>& names, size_t max_names) {
  std::string text;
  for (size_t i = 0; i < names.size() && i < max_names; ++i) {
    if (i > 0) text += ", ";
    text += inQuotes(names[i]);
  }
  if (names.size() > max_names) text += ", ... (" + std::to_string(names.size()) + " in all)";
  return text;
}

void internal::parseXml(const std::string& xml, const std::string& source, TiXmlDocument& doc) {
  checkXmlDepth(xml, source);  // TinyXML could overflow the stack
  doc.Parse(xml.c_str());
  if (doc.Error()) {
    std::string description = doc.ErrorDesc();
    if (!description.empty() && description.back() == '.') description.pop_back();
    if (doc.ErrorId() == TiXmlBase::TIXML_ERROR_DOCUMENT_EMPTY) {
      throw Error(source, "document", "the document is empty");
    }
    if (doc.ErrorRow() <= 0) throw Error(source, "document", "XML error: " + description);
    throw Error(
        source,
        "line " + std::to_string(doc.ErrorRow()) + ", column " + std::to_string(doc.ErrorCol()),
        "XML syntax error: " + description);
  }
}

urdf::ModelInterfaceSharedPtr internal::parseUrdf(const std::string& xml, const std::string& source,
                                                  TiXmlDocument& doc, std::string& messages) {
  parseXml(xml, source, doc);  // TinyXML first: urdfdom reports XML syntax errors without a position
  checkXmlLinkTree(doc, source);  // before urdfdom, which leaks the link cycles it builds
  const urdf::ModelInterfaceSharedPtr urdf = UrdfdomLog::instance().parse(xml, messages);
  if (!urdf) diagnoseRejectedUrdf(doc, source, messages);
  std::vector<TreeJoint> joints;
  for (const auto& [name, joint] : urdf->joints_) {
    joints.push_back({name, joint->parent_link_name, joint->child_link_name});
  }
  checkLinkTree(joints, source);
  return urdf;
}

std::string reversedJointFrame(const std::string& joint) { return joint + "/reversed"; }

KinematicModel loadUrdfModelFromString(const std::string& xml, const UrdfChain& chain,
                                       const std::string& source_name) {
  TiXmlDocument doc;
  std::string urdfdom_messages;
  const urdf::ModelInterfaceSharedPtr urdf =
      internal::parseUrdf(xml, source_name, doc, urdfdom_messages);
  if (!urdfdom_messages.empty()) {
    // urdfdom logs some errors and loads the model anyway (a <link> without a name, a collision
    // geometry it cannot read): pass them on as a warning.
    CONSOLE_BRIDGE_logWarn("%s: urdfdom reported errors but loaded the URDF: %s",
                           source_name.c_str(), urdfdom_messages.c_str());
  }

  try {
    return buildChain(*urdf, chain, source_name);
  } catch (const Error& e) {
    if (e.file().empty()) throw e.withFile(source_name);  // from the builder
    throw;
  }
}

KinematicModel loadUrdfModel(const std::string& path, const UrdfChain& chain) {
  const std::string text = readTextFile(path);
  return loadUrdfModelFromString(text, chain, path);
}

}  // namespace cyclik
