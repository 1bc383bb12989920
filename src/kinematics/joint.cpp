#include "cyclik/kinematics/joint.hpp"

#include <cmath>

#include "cyclik/kinematics/error.hpp"

namespace cyclik {
namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

}  // namespace

HelicalJoint::HelicalJoint(const Vector3d& axis, double pitch) : axis_(axis), pitch_(pitch) {
  if (!axis.allFinite() || !std::isfinite(pitch)) {
    throw Error({}, "helical joint", "axis and pitch must be finite");
  }
  if (axis.norm() < 1e-12) throw Error({}, "helical joint", "the axis is zero");
  axis_.normalize();
}

Isometry3d HelicalJoint::transform(double s) const {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(s, axis_).toRotationMatrix();
  X.translation() = (pitch_ * s) * axis_;
  return X;
}

Twist HelicalJoint::motion(double /*s*/) const {
  Twist S;
  S << axis_, pitch_ * axis_;
  return S;
}

CurvedTrackJoint::CurvedTrackJoint(double radius, bool follows_track)
    : radius_(radius), follows_track_(follows_track) {
  if (!std::isfinite(radius) || radius <= 0.0) {
    throw Error({}, "curved-track joint", "the radius must be positive and finite");
  }
}

Isometry3d CurvedTrackJoint::transform(double s) const {
  const double phi = s / radius_;
  Isometry3d X = Isometry3d::Identity();
  X.translation() << radius_ * std::sin(phi), radius_ * (1.0 - std::cos(phi)), 0.0;
  if (follows_track_) X.linear() = Eigen::AngleAxisd(phi, Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

Twist CurvedTrackJoint::motion(double s) const {
  Twist S;
  if (follows_track_) {
    // In the carriage frame the track tangent is +x and the carriage turns about +z.
    S << 0.0, 0.0, 1.0 / radius_, 1.0, 0.0, 0.0;
  } else {
    const double phi = s / radius_;
    S << 0.0, 0.0, 0.0, std::cos(phi), std::sin(phi), 0.0;
  }
  return S;
}

Isometry3d motionTransform(const JointMotion& motion, double theta) {
  return std::visit(
      Overloaded{[theta](const RevoluteMotion& m) {
                   Isometry3d X = Isometry3d::Identity();
                   X.linear() = Eigen::AngleAxisd(theta, m.axis).toRotationMatrix();
                   return X;
                 },
                 [theta](const PrismaticMotion& m) {
                   Isometry3d X = Isometry3d::Identity();
                   X.translation() = theta * m.axis;
                   return X;
                 },
                 [theta](const CustomMotion& m) { return m.joint->transform(theta); }},
      motion);
}

Twist motionTwist(const JointMotion& motion, double theta) {
  return std::visit(Overloaded{[](const RevoluteMotion& m) {
                                 Twist S;
                                 S << m.axis, Vector3d::Zero();
                                 return S;
                               },
                               [](const PrismaticMotion& m) {
                                 Twist S;
                                 S << Vector3d::Zero(), m.axis;
                                 return S;
                               },
                               [theta](const CustomMotion& m) { return m.joint->motion(theta); }},
                    motion);
}

ValueUnit motionUnit(const JointMotion& motion) {
  return std::visit(Overloaded{[](const RevoluteMotion&) { return ValueUnit::kAngle; },
                               [](const PrismaticMotion&) { return ValueUnit::kLength; },
                               [](const CustomMotion& m) { return m.joint->unit(); }},
                    motion);
}

std::string motionName(const JointMotion& motion) {
  return std::visit(Overloaded{[](const RevoluteMotion&) { return std::string("revolute"); },
                               [](const PrismaticMotion&) { return std::string("prismatic"); },
                               [](const CustomMotion& m) { return m.joint->typeName(); }},
                    motion);
}

}  // namespace cyclik
