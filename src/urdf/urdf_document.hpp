#pragma once

// What the URDF model and geometry loaders and the SRDF reader share (defined in urdf_loader.cpp):
// reading a document into a checked urdfdom model, and the checks both apply to what they read
// from it.

#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <string>
#include <vector>

#include "cyclik/kinematics/format.hpp"
#include "cyclik/kinematics/types.hpp"

namespace cyclik::internal {

/// Parses `xml` into `doc` after checkXmlDepth() (TinyXML could overflow the stack).
/// @throws cyclik::Error naming `source` and the line and column of an XML syntax error, or
/// "document" for an empty document.
void parseXml(const std::string& xml, const std::string& source, TiXmlDocument& doc);

/// "'a', 'b', 'c'" with at most `max_names` names ("'a', 'b', ... (12 in all)").
std::string joinNames(const std::vector<std::string>& names, size_t max_names = 12);

/// The urdfdom model of a URDF document, after every check of its text and its link tree: the
/// nesting depth (checkXmlDepth), the XML syntax (TinyXML's line and column), urdfdom's rules
/// (diagnosed on the XML when urdfdom refuses the document) and checkLinkTree(). `doc` receives
/// the TinyXML document, `messages` the errors urdfdom logged (it logs some and loads anyway).
/// @throws cyclik::Error naming `source` and the element.
urdf::ModelInterfaceSharedPtr parseUrdf(const std::string& xml, const std::string& source,
                                        TiXmlDocument& doc, std::string& messages);

/// A joint as the link tree sees it.
struct TreeJoint {
  std::string name, parent, child;
};

/// Refuses joints that do not make a tree of links: a joint whose parent link is its child, a
/// link that is the child of two joints, joints that form a cycle. (urdfdom accepts all three as
/// long as one link is left without a parent, and traversals of its model then never end.)
/// @throws cyclik::Error naming `source` and the joint or link.
void checkLinkTree(const std::vector<TreeJoint>& joints, const std::string& source);

/// The unit vector along a joint's `<axis xyz>`, however large or small its numbers (scaled by
/// the largest before the norm is taken, so that 1e200 or 1e-200 do not overflow or vanish).
/// @throws cyclik::Error naming the joint for an axis that is not finite or is zero.
Vector3d unitAxis(const std::string& source, const urdf::Joint& joint);

/// Refuses a chain of `<mimic>` joints whose composed map (theta = multiplier * q + offset of
/// `joints.front()` in terms of its last leader `joints.back()`) is not finite, or whose
/// multiplier vanishes although no single one is zero: each product overflowed or underflowed.
/// @throws cyclik::Error naming the joints.
void checkComposedMimic(const std::string& source, const std::vector<std::string>& joints,
                        double multiplier, double offset);

/// The element names of messages: joint 'name', link 'name'.
inline std::string jointElement(const std::string& name) { return "joint " + inQuotes(name); }
inline std::string linkElement(const std::string& name) { return "link " + inQuotes(name); }

}  // namespace cyclik::internal
