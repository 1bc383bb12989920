// The geometry of a reachability map: the tool orientations, the chain's conservative reach
// bound and the rejection of poses it proves out of reach, the grid.

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <variant>

#include "cyclik/batch/reach_job.hpp"
#include "cyclik/kinematics/error.hpp"

namespace cyclik::batch {
namespace {

/// The largest distance the moving frame's origin of actuator `a` moves from its joint origin.
double stroke(const KinematicModel& model, const Actuator& a) {
  if (std::holds_alternative<RevoluteMotion>(a.motion)) return 0.0;
  if (std::holds_alternative<PrismaticMotion>(a.motion)) {
    const JointLimits& limits = model.variable(a.variable).limits;
    return std::max(std::abs(a.multiplier * limits.lower + a.offset),
                    std::abs(a.multiplier * limits.upper + a.offset));
  }
  throw Error("", a.name,
              "is a custom joint: the reach bound of a map covers revolute and prismatic joints");
}

}  // namespace

std::vector<Eigen::Quaterniond> reachOrientations(int directions, int rolls) {
  if (directions < 1) {
    throw std::invalid_argument("reach map: directions = " + std::to_string(directions) +
                                ": at least 1 tool direction is needed");
  }
  if (rolls < 1) {
    throw std::invalid_argument("reach map: rolls = " + std::to_string(rolls) +
                                ": at least 1 roll per direction is needed");
  }
  const double golden_angle = M_PI * (3.0 - std::sqrt(5.0));
  std::vector<Eigen::Quaterniond> out;
  out.reserve(static_cast<size_t>(directions) * static_cast<size_t>(rolls));
  for (int i = 0; i < directions; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / directions;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden_angle * i;
    const Vector3d d(r * std::cos(phi), r * std::sin(phi), z);
    const Vector3d reference = std::abs(d.x()) > 0.9 ? Vector3d::UnitY() : Vector3d::UnitX();
    const Vector3d x = (reference - reference.dot(d) * d).normalized();
    Matrix3d R;
    R.col(0) = x;
    R.col(1) = d.cross(x);
    R.col(2) = d;
    for (int k = 0; k < rolls; ++k) {
      const Matrix3d Rk = R * Eigen::AngleAxisd(2.0 * M_PI * k / rolls, Vector3d::UnitZ());
      Eigen::Quaterniond q(Rk);
      q.normalize();
      if (q.w() < 0) q.coeffs() = -q.coeffs();
      out.push_back(q);
    }
  }
  return out;
}

ReachBound computeReachBound(const KinematicModel& model) {
  const std::vector<Actuator>& actuators = model.actuators();
  const int n = static_cast<int>(actuators.size());
  ReachBound bound;
  bound.centre = actuators.front().X_PJ.translation();
  // radius[k]: bound on |origin(M_k) - centre|.
  std::vector<double> radius(static_cast<size_t>(n));
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const Actuator& a = actuators[static_cast<size_t>(k)];
    if (k > 0) sum += a.X_PJ.translation().norm();
    sum += stroke(model, a);
    radius[static_cast<size_t>(k)] = sum;
  }
  bound.last_radius = radius.back();
  bound.tip_radius = bound.last_radius + model.X_ME().translation().norm();
  bound.X_EM = model.X_ME().inverse();
  const Actuator& last = actuators.back();
  if (n >= 2 && std::holds_alternative<RevoluteMotion>(last.motion)) {
    bound.last_revolute = true;
    bound.last_axis = std::get<RevoluteMotion>(last.motion).axis.normalized();
    // origin(M_{n-2}) in J_{n-1} (= M_{n-1} at the joint's zero): X_PJ^-1 * 0.
    bound.previous_in_last = -(last.X_PJ.linear().transpose() * last.X_PJ.translation());
    bound.previous_radius = radius[static_cast<size_t>(n - 2)];
  }
  return bound;
}

bool poseMayBeReachable(const ReachBound& bound, const Isometry3d& X_BG,
                        double position_tolerance, double orientation_tolerance) {
  // Where the goal puts the last actuator's moving frame; a solution within the tolerances puts
  // it within `margin` of there.
  const Isometry3d X_BM = X_BG * bound.X_EM;
  const double slack = 1e-9 * (1.0 + bound.tip_radius);
  const double margin =
      position_tolerance + bound.X_EM.translation().norm() * orientation_tolerance + slack;
  if ((X_BM.translation() - bound.centre).norm() > bound.last_radius + margin) return false;
  if (!bound.last_revolute) return true;
  // The previous actuator's origin turns with the last joint on a circle about its axis.
  const Vector3d& a = bound.last_axis;
  const Vector3d& c = bound.previous_in_last;
  const Vector3d along = a.dot(c) * a;
  const double r = (c - along).norm();
  const Vector3d centre = X_BM * along;
  const Vector3d axis = X_BM.linear() * a;
  const Vector3d v = bound.centre - centre;
  const double h = v.dot(axis);
  const double rho = (v - h * axis).norm();
  const double distance = std::sqrt(h * h + (rho - r) * (rho - r));
  return distance <= bound.previous_radius + margin + c.norm() * orientation_tolerance;
}

namespace {

/// n as a voxel count, refused beyond 2^31 before it could overflow the integer.
std::int64_t voxels(double n, char axis) {
  if (!(n < 2147483648.0)) {
    throw std::invalid_argument(std::string("reach map: ") + axis +
                                " holds more than 2^31 voxels: a coarser resolution or smaller "
                                "bounds");
  }
  return static_cast<std::int64_t>(n);
}

}  // namespace

ReachGrid reachGrid(const ReachMapSpec& spec, const ReachBound& bound) {
  ReachGrid grid;
  grid.resolution = spec.resolution;
  if (spec.bounds_given) {
    grid.origin = spec.lower;
    for (int axis = 0; axis < 3; ++axis) {
      grid.size[static_cast<size_t>(axis)] =
          voxels(std::floor((spec.upper[axis] - spec.lower[axis]) / spec.resolution + 1e-9) + 1,
                 "xyz"[axis]);
    }
  } else {
    const std::int64_t m = voxels(std::ceil(bound.tip_radius / spec.resolution), 'x');
    grid.origin = bound.centre - Vector3d::Constant(static_cast<double>(m) * spec.resolution);
    grid.size = {{2 * m + 1, 2 * m + 1, 2 * m + 1}};
  }
  const double total = static_cast<double>(grid.size[0]) * static_cast<double>(grid.size[1]) *
                       static_cast<double>(grid.size[2]);
  if (total > 2147483648.0) {
    throw std::invalid_argument("reach map: a grid of " + std::to_string(grid.size[0]) + " x " +
                                std::to_string(grid.size[1]) + " x " +
                                std::to_string(grid.size[2]) +
                                " voxels is beyond 2^31: a coarser resolution or smaller bounds");
  }
  return grid;
}

}  // namespace cyclik::batch
