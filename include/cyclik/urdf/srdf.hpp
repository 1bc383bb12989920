#pragma once

/// MoveIt's SRDF (Semantic Robot Description Format) as srdfdom and MoveIt read it: the planning
/// groups, their named states, end effectors, virtual and passive joints and the
/// `disable_collisions` pairs, as plain data (SrdfModel), and a group resolved against its URDF
/// into the joints, variables and links MoveIt's RobotModel gives it (PlanningGroup).
///
/// What is read (other top-level elements, e.g. `<link_sphere_approximation>`, are ignored, as
/// srdfdom ignores what it does not know):
///
///     <robot name="panda">
///       <group name="panda_arm"> <chain base_link="panda_link0" tip_link="panda_link8"/> </group>
///       <group name="hand"> <link name="panda_hand"/> <joint name="panda_finger_joint1"/> </group>
///       <group name="arm_hand"> <group name="panda_arm"/> <group name="hand"/> </group>
///       <group_state name="ready" group="panda_arm"> <joint name="j1" value="0"/> </group_state>
///       <end_effector name="hand" parent_link="panda_link8" group="hand"
///       parent_group="panda_arm"/> <virtual_joint name="v" type="floating" parent_frame="world"
///       child_link="panda_link0"/> <passive_joint name="panda_finger_joint2"/> <disable_collisions
///       link1="panda_link0" link2="panda_link1" reason="Adjacent"/>
///     </robot>
///
/// Inside a `<group>` only `<chain>`, `<joint>`, `<link>` and `<group>` are read; any other
/// element there is refused (a misspelt `<chian>` would otherwise leave the group without its
/// joints), except `<passive_joint>`, which MoveIt ignores inside a group (the stock Panda SRDF
/// has one): it is ignored with a warning (SrdfModel::warnings).

#include <optional>
#include <string>
#include <vector>

namespace cyclik {

/// A `<chain base_link= tip_link=>` of a group.
struct SrdfChain {
  std::string base_link;
  std::string tip_link;
  int line = 0;  ///< the element's line in the file
};

/// A `<group name=>`: its members in file order, each kind in its own list.
struct SrdfGroup {
  std::string name;
  std::vector<SrdfChain> chains;
  std::vector<std::string> joints;     ///< `<joint name=>`
  std::vector<std::string> links;      ///< `<link name=>`
  std::vector<std::string> subgroups;  ///< `<group name=>` inside the group
  int line = 0;
};

/// One `<joint name= value=>` of a group state: one number per variable of the joint (one for
/// revolute and prismatic joints; srdfdom reads a space-separated list).
struct SrdfJointValue {
  std::string joint;
  std::vector<double> value;
};

/// A `<group_state name= group=>`: named joint values of a group (e.g. "ready").
struct SrdfGroupState {
  std::string name;
  std::string group;
  std::vector<SrdfJointValue> values;  ///< in file order
  int line = 0;
};

/// An `<end_effector name= parent_link= group= parent_group=>`: the group `group` (e.g. the
/// hand) attached at `parent_link`, optionally of the group `parent_group` (the arm).
struct SrdfEndEffector {
  std::string name;
  std::string parent_link;
  std::string group;
  std::string parent_group;  ///< empty if the SRDF names none
  int line = 0;
};

/// A `<virtual_joint name= type= parent_frame= child_link=>`: how the robot's root link is
/// attached to a frame outside the URDF (the world). `type` is "fixed", "floating" or "planar".
struct SrdfVirtualJoint {
  std::string name;
  std::string type;
  std::string parent_frame;
  std::string child_link;
  int line = 0;
};

/// A `<disable_collisions link1= link2= reason=>` pair.
struct SrdfDisabledCollision {
  std::string link1;
  std::string link2;
  std::string reason;  ///< as written ("Adjacent", "Never", "Default", ...); may be empty
  int line = 0;
};

/// An SRDF document. Lists are in file order.
struct SrdfModel {
  std::string source;      ///< the file (or the source name given to parseSrdf())
  std::string robot_name;  ///< `<robot name=>`
  std::vector<SrdfGroup> groups;
  std::vector<SrdfGroupState> group_states;
  std::vector<SrdfEndEffector> end_effectors;
  std::vector<SrdfVirtualJoint> virtual_joints;
  std::vector<std::string> passive_joints;  ///< `<passive_joint name=>` at the top level
  std::vector<SrdfDisabledCollision> disable_collisions;
  /// What MoveIt also ignores, each naming the file and line: a `<passive_joint>` inside a
  /// group, a group state or end effector of a group the SRDF does not define.
  std::vector<std::string> warnings;

  /// The group named `name`, or nullptr.
  const SrdfGroup* findGroup(const std::string& name) const;
};

/// Reads an SRDF file.
///
/// Checks what needs no URDF: the XML (nested more than 1000 elements deep is refused before
/// parsing, as for URDFs), one `<robot name=>` root element (a second root element is refused),
/// the attributes each element requires (group name; chain base_link and tip_link; joint, link
/// and subgroup name; group_state name and group, its joints' name and numeric value; end_effector
/// name, parent_link and group; virtual_joint name, type (fixed, floating, planar), parent_frame
/// and child_link; passive_joint name; disable_collisions link1 and link2), no unknown element
/// inside a `<group>` (see above), no two groups of one name, every subgroup defined, and no group
/// that contains itself through its subgroups.
/// @throws cyclik::Error naming the file, the element and its line (`<chain> on line 12`).
SrdfModel loadSrdf(const std::string& path);
/// The same from text; `source_name` stands for the file in messages and SrdfModel::source.
SrdfModel parseSrdf(const std::string& text, const std::string& source_name = "<string>");

/// A planning group resolved against its URDF, as MoveIt's RobotModel builds it
/// (moveit_core RobotModel::addJointModelGroup):
/// - `<chain base_link=B tip_link=T>`: the parent joints of the links from T up to B, B
///   excluded. If B is not an ancestor of T, the chain goes up from both to their nearest common
///   ancestor A and holds the joints of both ways, and also the parent joint of A (MoveIt
///   includes it: its walk stops at the first joint the two ways share).
/// - `<link name=L>`: the parent joint of L (none for the URDF root).
/// - `<joint name=J>`: J.
/// - `<group name=G>`: every joint of G.
struct PlanningGroup {
  std::string name;
  /// Every joint of the group, fixed and mimic joints included, in the URDF tree's order:
  /// depth-first from the root, children in urdfdom's order (as MoveIt orders its joints).
  std::vector<std::string> joints;
  /// The planning variables: the joints of `joints` that move and are neither fixed nor
  /// `<mimic>` joints (passive joints included, as in MoveIt), in the same order.
  std::vector<std::string> variables;
  /// The child links of `joints` (the links the group moves or holds), in the same order.
  std::vector<std::string> links;
  /// True if the variables lie on one serial path down the tree: each variable's child link is
  /// an ancestor of (or is) the next variable's parent link. A group that is one `<chain>` is a
  /// chain whatever its variables.
  bool is_chain = false;
  /// For a chain: the `<chain>`'s base_link for a group that is one `<chain>`, otherwise the
  /// parent link of the first variable. Empty for a group that is not a chain.
  std::string base_link;
  /// For a chain: the `<chain>`'s tip_link for a group that is one `<chain>`, otherwise the
  /// deepest link of the group below the last variable: of the group's links below (or at) its
  /// child link, those with no other of them below, and of these the nearest common ancestor
  /// (Baxter `left_arm`: left_gripper, below left_w2's child left_wrist and left_hand, through
  /// left_gripper_base, which the group does not list; the Panda's `panda_arm_hand`:
  /// panda_hand, above its two fingers). Empty for a group that is not a chain.
  std::string tip_link;
  /// The SRDF's end effector of this group: one whose parent_group is the group, else one
  /// whose parent_link is a link of the group (and whose own group is another group).
  std::optional<SrdfEndEffector> end_effector;
  /// The SRDF's `<group>` members of the group (direct, in file order); resolve each for its
  /// own chain (Baxter `both_arms`: right_arm, left_arm).
  std::vector<std::string> subgroups;
};

/// Resolves the group `group` of `srdf` against the URDF file `urdf_path` (read as
/// loadUrdfModel() reads it, with the same checks of the URDF).
/// @throws cyclik::Error naming the SRDF file, the group element and its line for: an unknown
/// group (listing the SRDF's groups), a chain, link or joint (of the group or of a subgroup)
/// that the URDF lacks (MoveIt refuses such a group too), a group without variables; and naming
/// the URDF for errors in it.
PlanningGroup resolvePlanningGroup(const SrdfModel& srdf, const std::string& urdf_path,
                                   const std::string& group);
/// The same from a URDF document in memory; `urdf_source` stands for the URDF in messages.
PlanningGroup resolvePlanningGroupFromString(const SrdfModel& srdf, const std::string& urdf_xml,
                                             const std::string& group,
                                             const std::string& urdf_source = "<string>");

/// The world frame of a robot by its SRDF.
struct SrdfWorldFrame {
  /// The virtual joint's parent_frame ("world"), or the URDF root link if there is no virtual
  /// joint (MoveIt's model frame then).
  std::string frame;
  std::string root_link;      ///< the URDF's root link (the virtual joint's child)
  std::string virtual_joint;  ///< its name; empty if the SRDF has none
  /// Its type: "fixed", "floating" or "planar"; empty if none. A floating or planar virtual
  /// joint is taken at the identity (MoveIt's default state): the root link is at the frame.
  std::string type;
};

/// The world frame of `srdf` for the URDF file `urdf_path`.
/// @throws cyclik::Error naming the SRDF file and the `<virtual_joint>` element and its line if
/// its child_link is not the URDF's root link (naming both), or if the SRDF has more than one
/// virtual joint.
SrdfWorldFrame srdfWorldFrame(const SrdfModel& srdf, const std::string& urdf_path);
/// The same from a URDF document in memory.
SrdfWorldFrame srdfWorldFrameFromString(const SrdfModel& srdf, const std::string& urdf_xml,
                                        const std::string& urdf_source = "<string>");

}  // namespace cyclik
