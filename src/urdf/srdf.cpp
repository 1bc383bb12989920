#include "cyclik/urdf/srdf.hpp"

#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "cyclik/kinematics/error.hpp"
#include "cyclik/kinematics/format.hpp"
#include "urdf_document.hpp"

namespace cyclik {

const SrdfGroup* SrdfModel::findGroup(const std::string& name) const {
  for (const SrdfGroup& group : groups) {
    if (group.name == name) return &group;
  }
  return nullptr;
}

namespace {

using internal::joinNames;

// ----------------------------------------------------------------------------------------------
// Reading the document

/// "<tag> on line N".
std::string elementAt(const std::string& tag, int line) {
  return "<" + tag + "> on line " + std::to_string(line);
}
std::string elementOf(const TiXmlElement& e) { return elementAt(e.ValueStr(), e.Row()); }
/// "<group name="arm"> on line N".
std::string groupElement(const std::string& name, int line) {
  return elementAt("group name=\"" + name + "\"", line);
}

class SrdfReader {
 public:
  SrdfReader(const std::string& text, const std::string& source) : text_(text), source_(source) {}

  SrdfModel read() {
    TiXmlDocument doc;
    internal::parseXml(text_, source_, doc);
    const TiXmlElement* const robot = doc.FirstChildElement();
    if (robot == nullptr) throw Error(source_, "document", "the document has no element");
    if (robot->ValueStr() != "robot") {
      throw Error(source_, elementOf(*robot),
                  "an SRDF's root element is <robot>, not <" + robot->ValueStr() + ">");
    }
    if (const TiXmlElement* second = robot->NextSiblingElement()) {
      throw Error(source_, elementOf(*second),
                  "a second root element after <robot> (line " + std::to_string(robot->Row()) + ")",
                  "an SRDF describes one robot: one <robot> element holds everything");
    }
    model_.source = source_;
    model_.robot_name = require(*robot, "name");
    for (const TiXmlElement* e = robot->FirstChildElement(); e != nullptr;
         e = e->NextSiblingElement()) {
      const std::string& tag = e->ValueStr();
      if (tag == "group") {
        readGroup(*e);
      } else if (tag == "group_state") {
        readGroupState(*e);
      } else if (tag == "end_effector") {
        model_.end_effectors.push_back({require(*e, "name"), require(*e, "parent_link"),
                                        require(*e, "group"), optional(*e, "parent_group"),
                                        e->Row()});
      } else if (tag == "virtual_joint") {
        readVirtualJoint(*e);
      } else if (tag == "passive_joint") {
        model_.passive_joints.push_back(require(*e, "name"));
      } else if (tag == "disable_collisions") {
        model_.disable_collisions.push_back(
            {require(*e, "link1"), require(*e, "link2"), optional(*e, "reason"), e->Row()});
      }
      // Other elements (link_sphere_approximation, joint_property, ...): ignored, as srdfdom
      // ignores what it does not read.
    }
    checkSubgroups();
    warnUnknownGroups();
    return std::move(model_);
  }

 private:
  const std::string& text_;
  const std::string& source_;
  SrdfModel model_;
  std::map<std::string, int> group_lines_;
  /// The subgroup references: (group index, subgroup name, line).
  struct SubgroupRef {
    size_t group;
    std::string name;
    int line;
  };
  std::vector<SubgroupRef> subgroup_refs_;

  std::string require(const TiXmlElement& e, const char* attribute) const {
    const char* const value = e.Attribute(attribute);
    if (value == nullptr) {
      throw Error(
          source_, elementOf(e),
          "the attribute " + std::string(attribute) + " is missing from <" + e.ValueStr() + ">");
    }
    return value;
  }
  static std::string optional(const TiXmlElement& e, const char* attribute) {
    const char* const value = e.Attribute(attribute);
    return value != nullptr ? value : "";
  }

  void readGroup(const TiXmlElement& e) {
    SrdfGroup group;
    group.name = require(e, "name");
    group.line = e.Row();
    const auto inserted = group_lines_.emplace(group.name, group.line);
    if (!inserted.second) {
      throw Error(source_, groupElement(group.name, group.line),
                  "a second group named " + inQuotes(group.name) + " (the first is on line " +
                      std::to_string(inserted.first->second) + ")",
                  "group names are unique in an SRDF");
    }
    for (const TiXmlElement* m = e.FirstChildElement(); m != nullptr; m = m->NextSiblingElement()) {
      const std::string& tag = m->ValueStr();
      if (tag == "chain") {
        group.chains.push_back({require(*m, "base_link"), require(*m, "tip_link"), m->Row()});
      } else if (tag == "joint") {
        group.joints.push_back(require(*m, "name"));
      } else if (tag == "link") {
        group.links.push_back(require(*m, "name"));
      } else if (tag == "group") {
        group.subgroups.push_back(require(*m, "name"));
        subgroup_refs_.push_back({model_.groups.size(), group.subgroups.back(), m->Row()});
      } else if (tag == "passive_joint") {
        model_.warnings.push_back(source_ + ": " + elementOf(*m) + " inside " +
                                  groupElement(group.name, group.line) +
                                  " is ignored, as MoveIt ignores it (passive joints are declared "
                                  "at the top level of <robot>)");
      } else {
        throw Error(source_, elementOf(*m),
                    "<" + tag + "> is not an element of a group (in " +
                        groupElement(group.name, group.line) + ")",
                    "a <group> holds <chain base_link= tip_link=>, <joint name=>, <link name=> "
                    "and <group name=> elements");
      }
    }
    model_.groups.push_back(std::move(group));
  }

  void readGroupState(const TiXmlElement& e) {
    SrdfGroupState state;
    state.name = require(e, "name");
    state.group = require(e, "group");
    state.line = e.Row();
    for (const TiXmlElement* j = e.FirstChildElement("joint"); j != nullptr;
         j = j->NextSiblingElement("joint")) {
      state.values.push_back({require(*j, "name"), numbers(*j, require(*j, "value"))});
    }
    model_.group_states.push_back(std::move(state));
  }

  /// The space-separated finite numbers of a value attribute (at least one).
  std::vector<double> numbers(const TiXmlElement& e, const std::string& text) const {
    std::vector<double> values;
    size_t i = 0;
    for (;;) {
      while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      if (i == text.size()) break;
      size_t end = i;
      while (end < text.size() && !std::isspace(static_cast<unsigned char>(text[end]))) ++end;
      const size_t begin = text[i] == '+' ? i + 1 : i;  // from_chars takes no '+'
      double value = 0.0;
      const auto [ptr, ec] = std::from_chars(text.data() + begin, text.data() + end, value);
      if (ec != std::errc() || ptr != text.data() + end || !std::isfinite(value)) {
        throw Error(source_, elementOf(e),
                    "value " + inQuotes(text) + " is not a list of finite numbers");
      }
      values.push_back(value);
      i = end;
    }
    if (values.empty()) throw Error(source_, elementOf(e), "the attribute value is empty");
    return values;
  }

  void readVirtualJoint(const TiXmlElement& e) {
    SrdfVirtualJoint joint{require(e, "name"), require(e, "type"), require(e, "parent_frame"),
                           require(e, "child_link"), e.Row()};
    if (joint.type != "fixed" && joint.type != "floating" && joint.type != "planar") {
      throw Error(source_, elementOf(e),
                  "the virtual joint type " + inQuotes(joint.type) + " is not known",
                  "a virtual joint is fixed, floating or planar");
    }
    model_.virtual_joints.push_back(std::move(joint));
  }

  /// Every subgroup is defined, and no group contains itself through subgroups.
  void checkSubgroups() const {
    for (const SubgroupRef& ref : subgroup_refs_) {
      if (group_lines_.count(ref.name) == 0) {
        const SrdfGroup& group = model_.groups[ref.group];
        throw Error(source_, elementAt("group name=\"" + ref.name + "\"", ref.line),
                    "the subgroup " + inQuotes(ref.name) + " of " +
                        groupElement(group.name, group.line) + " is not a group of the SRDF",
                    "its groups: " + joinNames(groupNames()));
      }
    }
    // Depth-first over the subgroup graph without recursion: 0 unvisited, 1 on the way, 2 done.
    std::map<std::string, const SrdfGroup*> by_name;
    for (const SrdfGroup& group : model_.groups) by_name[group.name] = &group;
    std::map<std::string, int> state;
    for (const SrdfGroup& start : model_.groups) {
      if (state[start.name] != 0) continue;
      std::vector<std::pair<const SrdfGroup*, size_t>> path{{&start, 0}};
      state[start.name] = 1;
      while (!path.empty()) {
        auto& [group, next] = path.back();
        if (next == group->subgroups.size()) {
          state[group->name] = 2;
          path.pop_back();
          continue;
        }
        const std::string& sub = group->subgroups[next++];
        if (state[sub] == 1) {
          std::string cycle;
          bool on = false;
          for (const auto& step : path) {
            on = on || step.first->name == sub;
            if (on) cycle += step.first->name + " -> ";
          }
          const SrdfGroup& first = *by_name.at(sub);
          throw Error(source_, groupElement(first.name, first.line),
                      "the group " + inQuotes(sub) + " contains itself through its subgroups (" +
                          cycle + sub + ")");
        }
        if (state[sub] == 0) {
          state[sub] = 1;
          path.emplace_back(by_name.at(sub), 0);
        }
      }
    }
  }

  /// Group states and end effectors of groups the SRDF does not define: MoveIt ignores them
  /// with an error in its log; here a warning.
  void warnUnknownGroups() {
    const auto warn = [&](const std::string& element, int line, const std::string& what,
                          const std::string& group) {
      if (group.empty() || group_lines_.count(group) > 0) return;
      model_.warnings.push_back(source_ + ": " + elementAt(element, line) + ": " + what + " " +
                                inQuotes(group) + " is not a group of the SRDF");
    };
    for (const SrdfGroupState& s : model_.group_states) {
      warn("group_state name=\"" + s.name + "\"", s.line, "its group", s.group);
    }
    for (const SrdfEndEffector& e : model_.end_effectors) {
      warn("end_effector name=\"" + e.name + "\"", e.line, "its group", e.group);
      warn("end_effector name=\"" + e.name + "\"", e.line, "its parent_group", e.parent_group);
    }
  }

  std::vector<std::string> groupNames() const {
    std::vector<std::string> names;
    for (const SrdfGroup& group : model_.groups) names.push_back(group.name);
    return names;
  }
};

// ----------------------------------------------------------------------------------------------
// Resolving groups against the URDF

/// The URDF's link tree: every joint by name, with its place in the depth-first order.
class UrdfTree {
 public:
  UrdfTree(const std::string& xml, const std::string& source) {
    TiXmlDocument doc;
    std::string messages;  // what urdfdom logged while loading anyway: the loaders report it
    urdf_ = internal::parseUrdf(xml, source, doc, messages);
    root_ = urdf_->getRoot()->name;
    // Depth-first from the root, children in urdfdom's order, without recursion.
    std::vector<const urdf::Link*> stack{urdf_->getRoot().get()};
    while (!stack.empty()) {
      const urdf::Link* const link = stack.back();
      stack.pop_back();
      for (auto joint = link->child_joints.rbegin(); joint != link->child_joints.rend(); ++joint) {
        stack.push_back(urdf_->getLink((*joint)->child_link_name).get());
      }
      if (link->parent_joint) {
        order_.emplace(link->parent_joint->name, static_cast<int>(order_.size()));
      }
    }
  }

  const std::string& root() const { return root_; }
  bool hasLink(const std::string& name) const { return urdf_->getLink(name) != nullptr; }
  /// The joint named `name`, or nullptr.
  const urdf::Joint* joint(const std::string& name) const { return urdf_->getJoint(name).get(); }
  /// The parent joint of a link (nullptr for the root). @pre hasLink(name)
  const urdf::Joint* parentJoint(const std::string& link) const {
    return urdf_->getLink(link)->parent_joint.get();
  }
  int order(const std::string& joint) const { return order_.at(joint); }
  /// True if `ancestor` is `link` or above it.
  bool isAncestorOrSelf(const std::string& ancestor, const std::string& link) const {
    std::string current = link;
    while (current != ancestor) {
      const urdf::Joint* const parent = parentJoint(current);
      if (parent == nullptr) return false;
      current = parent->parent_link_name;
    }
    return true;
  }
  /// The child links of `link`, in urdfdom's order.
  std::vector<std::string> children(const std::string& link) const {
    std::vector<std::string> names;
    for (const auto& joint : urdf_->getLink(link)->child_joints) {
      names.push_back(joint->child_link_name);
    }
    return names;
  }

 private:
  urdf::ModelInterfaceSharedPtr urdf_;
  std::string root_;
  std::map<std::string, int> order_;
};

class GroupResolver {
 public:
  GroupResolver(const SrdfModel& srdf, const UrdfTree& tree) : srdf_(srdf), tree_(tree) {}

  PlanningGroup resolve(const std::string& name) {
    const SrdfGroup* const group = srdf_.findGroup(name);
    if (group == nullptr) {
      std::vector<std::string> names;
      for (const SrdfGroup& g : srdf_.groups) names.push_back(g.name);
      throw Error(srdf_.source, "group " + inQuotes(name),
                  "the SRDF has no group " + inQuotes(name),
                  names.empty() ? "it defines no group" : "its groups: " + joinNames(names, 40));
    }
    std::set<std::string> joint_set;
    addJoints(*group, joint_set);

    PlanningGroup result;
    result.name = group->name;
    result.subgroups = group->subgroups;
    result.joints.assign(joint_set.begin(), joint_set.end());
    std::sort(result.joints.begin(), result.joints.end(),
              [&](const std::string& a, const std::string& b) {
                return tree_.order(a) < tree_.order(b);
              });
    for (const std::string& name_of_joint : result.joints) {
      const urdf::Joint& joint = *tree_.joint(name_of_joint);
      result.links.push_back(joint.child_link_name);
      if (joint.type != urdf::Joint::FIXED && joint.type != urdf::Joint::UNKNOWN && !joint.mimic) {
        result.variables.push_back(name_of_joint);
      }
    }
    if (result.variables.empty()) {
      throw Error(srdf_.source, groupElement(group->name, group->line),
                  "the group has no variables: " +
                      (result.joints.empty() ? std::string("it holds no joint of the URDF")
                                             : "its joints " + joinNames(result.joints) +
                                                   " are fixed or <mimic> joints"),
                  "a planning group needs at least one joint that moves on its own");
    }
    findChain(*group, result);
    findEndEffector(result);
    return result;
  }

 private:
  const SrdfModel& srdf_;
  const UrdfTree& tree_;
  std::vector<std::string> open_;  // the groups being resolved (subgroups of subgroups...)

  [[noreturn]] void fail(const SrdfGroup& group, const std::string& message,
                         const std::string& hint = {}) const {
    throw Error(srdf_.source, groupElement(group.name, group.line), message, hint);
  }

  void requireLink(const SrdfGroup& group, const std::string& link, const std::string& what) const {
    if (!tree_.hasLink(link)) {
      fail(group, what + " " + inQuotes(link) + " is not a link of the URDF",
           "MoveIt refuses a group that names a link or joint its URDF lacks");
    }
  }

  /// MoveIt's RobotModel::addJointModelGroup: chains, joints, links, then subgroups.
  void addJoints(const SrdfGroup& group, std::set<std::string>& joints) {
    if (std::find(open_.begin(), open_.end(), group.name) != open_.end()) {
      fail(group, "the group " + inQuotes(group.name) + " contains itself through its subgroups");
    }
    open_.push_back(group.name);
    for (const SrdfChain& chain : group.chains) {
      requireLink(group, chain.base_link,
                  "the <chain> on line " + std::to_string(chain.line) + ": its base_link");
      requireLink(group, chain.tip_link,
                  "the <chain> on line " + std::to_string(chain.line) + ": its tip_link");
      addChain(chain, joints);
    }
    for (const std::string& joint : group.joints) {
      if (tree_.joint(joint) == nullptr) {
        const bool is_virtual =
            std::any_of(srdf_.virtual_joints.begin(), srdf_.virtual_joints.end(),
                        [&](const SrdfVirtualJoint& v) { return v.name == joint; });
        fail(group, "the <joint> " + inQuotes(joint) + " is not a joint of the URDF",
             is_virtual ? "it is the SRDF's virtual joint, which cyclik holds at the identity "
                          "and cannot plan"
                        : "MoveIt refuses a group that names a link or joint its URDF lacks");
      }
      joints.insert(joint);
    }
    for (const std::string& link : group.links) {
      requireLink(group, link, "the <link>");
      if (const urdf::Joint* parent = tree_.parentJoint(link)) joints.insert(parent->name);
    }
    for (const std::string& sub : group.subgroups) {
      const SrdfGroup* const subgroup = srdf_.findGroup(sub);
      if (subgroup == nullptr) {
        fail(group, "its subgroup " + inQuotes(sub) + " is not a group of the SRDF");
      }
      addJoints(*subgroup, joints);
    }
    open_.pop_back();
  }

  /// The parent joints from the tip up to the base; through the nearest common ancestor A (and
  /// A's parent joint, as MoveIt takes it) when the base is not above the tip.
  void addChain(const SrdfChain& chain, std::set<std::string>& joints) const {
    std::vector<std::string> up_from_tip;
    std::string link = chain.tip_link;
    for (; link != chain.base_link;) {
      const urdf::Joint* const parent = tree_.parentJoint(link);
      if (parent == nullptr) break;
      up_from_tip.push_back(parent->name);
      link = parent->parent_link_name;
    }
    if (link == chain.base_link) {
      joints.insert(up_from_tip.begin(), up_from_tip.end());
      return;
    }
    std::vector<std::string> up_from_base;
    size_t shared = up_from_tip.size();  // the root is the common ancestor unless found below
    for (link = chain.base_link;;) {
      const urdf::Joint* const parent = tree_.parentJoint(link);
      if (parent == nullptr) break;
      const auto on_tip_side = std::find(up_from_tip.begin(), up_from_tip.end(), parent->name);
      if (on_tip_side != up_from_tip.end()) {
        shared = static_cast<size_t>(on_tip_side - up_from_tip.begin()) + 1;
        break;
      }
      up_from_base.push_back(parent->name);
      link = parent->parent_link_name;
    }
    joints.insert(up_from_tip.begin(), up_from_tip.begin() + static_cast<long>(shared));
    joints.insert(up_from_base.begin(), up_from_base.end());
  }

  void findChain(const SrdfGroup& group, PlanningGroup& result) const {
    if (group.chains.size() == 1 && group.joints.empty() && group.links.empty() &&
        group.subgroups.empty()) {
      result.is_chain = true;
      result.base_link = group.chains.front().base_link;
      result.tip_link = group.chains.front().tip_link;
      return;
    }
    const auto child = [&](const std::string& joint) {
      return tree_.joint(joint)->child_link_name;
    };
    const auto parent = [&](const std::string& joint) {
      return tree_.joint(joint)->parent_link_name;
    };
    for (size_t i = 0; i + 1 < result.variables.size(); ++i) {
      if (!tree_.isAncestorOrSelf(child(result.variables[i]), parent(result.variables[i + 1]))) {
        return;  // not one serial path
      }
    }
    result.is_chain = true;
    result.base_link = parent(result.variables.front());
    // The group's links below the last variable; of those with no other below them (the
    // leaves), the nearest common ancestor.
    const std::string last = child(result.variables.back());
    std::vector<std::string> below;
    for (const std::string& link : result.links) {
      if (tree_.isAncestorOrSelf(last, link)) below.push_back(link);
    }
    std::string tip;
    for (const std::string& link : below) {
      const bool leaf = std::none_of(below.begin(), below.end(), [&](const std::string& other) {
        return other != link && tree_.isAncestorOrSelf(link, other);
      });
      if (!leaf) continue;
      if (tip.empty()) {
        tip = link;
      } else {
        while (!tree_.isAncestorOrSelf(tip, link)) tip = tree_.parentJoint(tip)->parent_link_name;
      }
    }
    result.tip_link = tip;
  }

  void findEndEffector(PlanningGroup& result) const {
    for (const SrdfEndEffector& e : srdf_.end_effectors) {
      if (e.parent_group == result.name && e.group != result.name) {
        result.end_effector = e;
        return;
      }
    }
    for (const SrdfEndEffector& e : srdf_.end_effectors) {
      if (e.group != result.name && std::find(result.links.begin(), result.links.end(),
                                              e.parent_link) != result.links.end()) {
        result.end_effector = e;
        return;
      }
    }
  }
};

SrdfWorldFrame worldFrameOf(const SrdfModel& srdf, const UrdfTree& tree) {
  SrdfWorldFrame world;
  world.root_link = tree.root();
  world.frame = tree.root();
  if (srdf.virtual_joints.empty()) return world;
  if (srdf.virtual_joints.size() > 1) {
    const SrdfVirtualJoint& second = srdf.virtual_joints[1];
    throw Error(srdf.source, elementAt("virtual_joint name=\"" + second.name + "\"", second.line),
                "a second virtual joint (the first is on line " +
                    std::to_string(srdf.virtual_joints.front().line) + ")",
                "cyclik places the robot by one virtual joint, at its URDF root link");
  }
  const SrdfVirtualJoint& joint = srdf.virtual_joints.front();
  if (joint.child_link != tree.root()) {
    throw Error(srdf.source, elementAt("virtual_joint name=\"" + joint.name + "\"", joint.line),
                "its child_link " + inQuotes(joint.child_link) + " is not the URDF's root link " +
                    inQuotes(tree.root()),
                "a virtual joint attaches the URDF's root link to the world frame");
  }
  world.frame = joint.parent_frame;
  world.virtual_joint = joint.name;
  world.type = joint.type;
  return world;
}

}  // namespace

SrdfModel parseSrdf(const std::string& text, const std::string& source_name) {
  return SrdfReader(text, source_name).read();
}

SrdfModel loadSrdf(const std::string& path) { return parseSrdf(readTextFile(path), path); }

PlanningGroup resolvePlanningGroupFromString(const SrdfModel& srdf, const std::string& urdf_xml,
                                             const std::string& group,
                                             const std::string& urdf_source) {
  const UrdfTree tree(urdf_xml, urdf_source);
  return GroupResolver(srdf, tree).resolve(group);
}

PlanningGroup resolvePlanningGroup(const SrdfModel& srdf, const std::string& urdf_path,
                                   const std::string& group) {
  return resolvePlanningGroupFromString(srdf, readTextFile(urdf_path), group, urdf_path);
}

SrdfWorldFrame srdfWorldFrameFromString(const SrdfModel& srdf, const std::string& urdf_xml,
                                        const std::string& urdf_source) {
  return worldFrameOf(srdf, UrdfTree(urdf_xml, urdf_source));
}

SrdfWorldFrame srdfWorldFrame(const SrdfModel& srdf, const std::string& urdf_path) {
  return srdfWorldFrameFromString(srdf, readTextFile(urdf_path), urdf_path);
}

}  // namespace cyclik
