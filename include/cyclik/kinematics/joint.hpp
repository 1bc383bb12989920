#pragma once

#include <memory>
#include <string>
#include <variant>

#include "cyclik/kinematics/types.hpp"

namespace cyclik {

/// What a joint value measures: an angle (rad) or a length (m). It sets the scaling rho_i of the
/// paper's Eq. 18 (pi for angles, 2W for lengths).
enum class ValueUnit { kAngle, kLength };

/// A user-defined differentiable joint (the paper, Sect. 5: "any differentiable type of joint").
///
/// The joint moves a frame M relative to its joint frame J as a function of one value s.
/// Implementations are immutable and may be shared between models and threads.
class CustomJoint {
 public:
  virtual ~CustomJoint() = default;

  /// A short name of the joint type, used in messages ("helical", "curved_track").
  virtual std::string typeName() const = 0;

  /// X_JM(s): the pose of the moving frame M in the joint frame J.
  virtual Isometry3d transform(double s) const = 0;

  /// The derivative of transform(s) as a twist of M expressed in M, [omega_M; v_M]:
  /// dX_JM/ds = X_JM(s) * hat(motion(s)). v_M is the velocity of the origin of M.
  virtual Twist motion(double s) const = 0;

  /// What s measures.
  virtual ValueUnit unit() const = 0;
};

/// A helical (screw) joint: rotation by s about `axis` through the joint origin together with a
/// translation of `pitch * s` along it (pitch in m/rad). s is an angle.
class HelicalJoint final : public CustomJoint {
 public:
  /// @throws cyclik::Error if the axis is zero or a number is not finite.
  HelicalJoint(const Vector3d& axis, double pitch);

  std::string typeName() const override { return "helical"; }
  Isometry3d transform(double s) const override;
  Twist motion(double s) const override;
  ValueUnit unit() const override { return ValueUnit::kAngle; }

  const Vector3d& axis() const { return axis_; }
  double pitch() const { return pitch_; }

 private:
  Vector3d axis_;
  double pitch_;
};

/// A carriage on a curved track: a circular arc of radius r in the xy-plane of the joint frame,
/// starting at the joint origin heading along +x and bending toward +y (centre at (0, r, 0)).
/// s is the arc length (m) travelled. If `follows_track`, the carriage turns with the track
/// (its x-axis stays tangent, as on a curved gantry); otherwise it keeps the joint frame's
/// orientation.
class CurvedTrackJoint final : public CustomJoint {
 public:
  /// @throws cyclik::Error if the radius is not positive and finite.
  explicit CurvedTrackJoint(double radius, bool follows_track = true);

  std::string typeName() const override { return "curved_track"; }
  Isometry3d transform(double s) const override;
  Twist motion(double s) const override;
  ValueUnit unit() const override { return ValueUnit::kLength; }

  double radius() const { return radius_; }
  bool followsTrack() const { return follows_track_; }

 private:
  double radius_;
  bool follows_track_;
};

/// Rotation by theta (rad) about a unit axis through the joint origin.
struct RevoluteMotion {
  Vector3d axis;
};

/// Translation by theta (m) along a unit axis.
struct PrismaticMotion {
  Vector3d axis;
};

/// Motion given by a CustomJoint.
struct CustomMotion {
  std::shared_ptr<const CustomJoint> joint;
};

/// How an actuator moves. Built-in motions dispatch without virtual calls.
using JointMotion = std::variant<RevoluteMotion, PrismaticMotion, CustomMotion>;

/// X_JM(theta) of a motion.
Isometry3d motionTransform(const JointMotion& motion, double theta);

/// The twist of M in M per unit of theta (see CustomJoint::motion).
Twist motionTwist(const JointMotion& motion, double theta);

/// The unit of a motion's value.
ValueUnit motionUnit(const JointMotion& motion);

/// "revolute", "prismatic" or the custom type name.
std::string motionName(const JointMotion& motion);

}  // namespace cyclik
