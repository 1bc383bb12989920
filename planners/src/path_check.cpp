#include "cyclik/planners/path_check.hpp"

#include <ompl/base/ScopedState.h>

#include <algorithm>

#include "cyclik/collision/collision.hpp"
#include "cyclik/kinematics/kinematics.hpp"

namespace cyclik::planners {

PathChecker::PathChecker(const CollisionModel& model, const CollisionWorld& world,
                         const PathCheckOptions& options)
    : model_(model), options_(options), data_(model, world), kinematics_(model.kinematics()) {}

std::string PathChecker::checkToJoints(const std::vector<VectorXd>& path, const VectorXd& start,
                                       const VectorXd& q_goal,
                                       const std::shared_ptr<JointStateSpace>& space) {
  if (std::string why = checkStart(path, start); !why.empty()) return why;
  if ((path.back() - q_goal).cwiseAbs().maxCoeff() > options_.joint_goal_tolerance) {
    return "does not end at the goal";
  }
  return checkStates(path, space);
}

std::string PathChecker::checkToPose(const std::vector<VectorXd>& path, const VectorXd& start,
                                     const Isometry3d& X_BG,
                                     const std::shared_ptr<JointStateSpace>& space) {
  if (std::string why = checkStart(path, start); !why.empty()) return why;
  forwardKinematics(model_.kinematics(), kinematics_, path.back());
  const double position = (kinematics_.X_BE.translation() - X_BG.translation()).norm();
  const double angle =
      Eigen::AngleAxisd(kinematics_.X_BE.linear().transpose() * X_BG.linear()).angle();
  if (position > options_.position_tolerance || angle > options_.orientation_tolerance) {
    return "ends " + std::to_string(position) + " m, " + std::to_string(angle) +
           " rad from the goal pose";
  }
  return checkStates(path, space);
}

std::string PathChecker::checkStart(const std::vector<VectorXd>& path, const VectorXd& start) const {
  if (path.empty()) return "empty path";
  if (path.front().size() != start.size() ||
      (path.front() - start).cwiseAbs().maxCoeff() > options_.start_tolerance) {
    return "does not start at the start";
  }
  return {};
}

std::string PathChecker::checkStates(const std::vector<VectorXd>& path,
                                     const std::shared_ptr<JointStateSpace>& space) {
  const KinematicModel& km = model_.kinematics();
  const double slack = options_.limit_tolerance;
  ompl::base::ScopedState<> a(space), b(space);
  for (size_t i = 0; i < path.size(); ++i) {
    const VectorXd& q = path[i];
    if ((q.array() < km.lowerLimits().array() - slack).any() ||
        (q.array() > km.upperLimits().array() + slack).any()) {
      return "state " + std::to_string(i) + " outside the limits";
    }
    if (isInCollision(model_, data_, q)) {
      return "state " + std::to_string(i) + " in collision (" + pairs(q) + ")";
    }
    if (i == 0) continue;
    // The motion from the previous state at `refinement` times the planner's resolution (the
    // segment count its motion validator uses for this pair), linear in joint space (no
    // continuous joints).
    space->setConfiguration(a.get(), path[i - 1]);
    space->setConfiguration(b.get(), q);
    const unsigned n =
        std::max(1u, options_.refinement) * std::max(1u, space->validSegmentCount(a.get(), b.get()));
    for (unsigned k = 1; k < n; ++k) {
      const VectorXd qk = path[i - 1] + (q - path[i - 1]) * (static_cast<double>(k) / n);
      if (isInCollision(model_, data_, qk)) {
        return "motion " + std::to_string(i - 1) + "-" + std::to_string(i) + " in collision at " +
               std::to_string(k) + "/" + std::to_string(n) + " (" + pairs(qk) + ")";
      }
    }
  }
  return {};
}

std::string PathChecker::pairs(const VectorXd& q) {
  std::string text;
  for (const CollisionPair& p : collidingPairs(model_, data_, q)) {
    if (!text.empty()) text += ", ";
    text += model_.link(p.link).name + "-" +
            (p.world ? data_.obstacleName(p.other) : model_.link(p.other).name);
  }
  return text;
}

}  // namespace cyclik::planners
