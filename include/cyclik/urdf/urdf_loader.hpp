#pragma once

#include <string>

#include "cyclik/kinematics/kinematic_model.hpp"

namespace cyclik {

/// What to load from a URDF.
struct UrdfChain {
  std::string base_link;  ///< the chain's base frame; empty: the URDF root link
  std::string tip_link;   ///< the chain's tip frame; empty: the only leaf below the base
  double length = 0.0;    ///< robot length W (m) to use instead of the estimate; 0: estimate
};

/// Loads the base-to-tip chain of a URDF file with urdfdom.
///
/// Fixed joints are folded; continuous joints become unbounded variables; `<mimic>` joints
/// become actuators driven by their leader's variable (theta = multiplier * q_leader + offset),
/// transitively for a mimic of a mimic. A coupling that URDF cannot state directly (Fanuc's
/// J2/J3) is written as an extra coincident joint that mimics the driving joint.
///
/// @throws cyclik::Error naming the file and the element for: a missing or unreadable file,
/// XML or URDF syntax errors, an unknown base or tip link, a tip not below the base, a mimic of a
/// joint not in the chain, a mimic cycle, non-finite numbers, lower > upper, a zero axis, and
/// joint types other than revolute, continuous, prismatic and fixed on the chain.
KinematicModel loadUrdfModel(const std::string& path, const UrdfChain& chain = {});

/// The same from a URDF document in memory; `source_name` stands for the file in messages.
KinematicModel loadUrdfModelFromString(const std::string& xml, const UrdfChain& chain = {},
                                       const std::string& source_name = "<string>");

}  // namespace cyclik
