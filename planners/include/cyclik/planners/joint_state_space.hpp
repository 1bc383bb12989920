#pragma once

/// The joint space of a KinematicModel as an OMPL state space: one real per IK variable q_i, in
/// the model's order and units (rad, m), stored contiguously, so that it also serves as the ambient
/// space of OMPL's constrained spaces (ProjectedStateSpace, AtlasStateSpace,
/// TangentBundleStateSpace need a RealVectorStateSpace with stride-1 values).

#include <ompl/base/StateSpace.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <memory>

#include "cyclik/kinematics/kinematic_model.hpp"
#include "cyclik/kinematics/types.hpp"

namespace cyclik::planners {

/// A RealVectorStateSpace over the variables of a model. Bounded variables get their limits as
/// bounds. Continuous (unbounded revolute) variables get the bounds [-pi, pi] for sampling and
/// wrap around: distance(), interpolate() and equalStates() use the shortest angular difference,
/// enforceBounds() maps them into [-pi, pi), and satisfiesBounds() accepts any finite value for
/// them (the same angle, e.g. a state an Atlas chart produced at 3.2 rad).
///
/// distance() is the Euclidean norm of the joint difference (continuous components taken
/// modulo 2 pi), in the model's units.
///
/// Motion-check resolution: OMPL checks a motion at states no further apart than
/// getLongestValidSegmentLength(). The default (1 % of the maximum extent) would let a 6-axis
/// arm with +-170 degree joints move its tool by some 0.2-0.4 m between two checks, enough to
/// pass through a thin obstacle. Instead the constructor sets the longest valid segment so that
/// no point of the robot moves more than maxDisplacement() (default 0.01 m) between two checked
/// states: a revolute step dq_i moves a point at most |dq_i| W (W = model.length(), an upper
/// bound of the reach from the first joint, or the reach set with setReach(): the robot's
/// geometry may reach beyond the chain's tip, e.g. a hand and fingers below an arm group's tip),
/// a prismatic one |dq_i|, so the displacement is at
/// most sum_i s_i |dq_i| <= |s| |dq| (Cauchy-Schwarz) with s_i = W or 1, and the segment length
/// is maxDisplacement() / |s|. This is a bound, not an estimate: a step never moves the robot
/// further, and obstacles thicker than maxDisplacement() are never jumped.
class JointStateSpace : public ompl::base::RealVectorStateSpace {
 public:
  /// @throws std::invalid_argument if the model has no variables.
  explicit JointStateSpace(const KinematicModel& model);

  /// The model (a copy owned by the space).
  const KinematicModel& model() const { return model_; }
  /// Number of variables (the dimension).
  int nq() const { return model_.nq(); }
  /// True if variable i is continuous (wraps around).
  bool isContinuous(int i) const { return continuous_[static_cast<size_t>(i)] != 0; }

  /// Sets the largest displacement (m) of any robot point between two states a motion check
  /// looks at (see the class comment); it sets the longest valid segment fraction.
  /// @throws std::invalid_argument if not positive and finite.
  void setMaxDisplacement(double metres);
  double maxDisplacement() const { return max_displacement_; }
  /// Sets W (m), the largest distance of a point the variables move from any joint of the
  /// chain (see the class comment; default model().length()); it sets the longest valid
  /// segment fraction. @throws std::invalid_argument if not positive and finite.
  void setReach(double metres);
  double reach() const { return reach_; }

  /// The values of a state of this space as a vector view (nq values).
  static Eigen::Map<const VectorXd> configuration(const ompl::base::State* state, int nq) {
    return {state->as<StateType>()->values, nq};
  }
  static Eigen::Map<VectorXd> configuration(ompl::base::State* state, int nq) {
    return {state->as<StateType>()->values, nq};
  }
  /// Copies q into a state of this space. @throws std::invalid_argument for a wrong size.
  void setConfiguration(ompl::base::State* state, const Eigen::Ref<const VectorXd>& q) const;

  /// The straight joint-space motion interpolate() moves along from `from` to `to`, as the
  /// values of its end with continuous variables unwrapped: qb_i = from_i + the shortest angular
  /// difference to to_i (bounded variables: to_i). Writes nq values each into qa and qb.
  void unwrappedMotion(const ompl::base::State* from, const ompl::base::State* to, double* qa,
                       double* qb) const;
  void enforceBounds(ompl::base::State* state) const override;
  bool satisfiesBounds(const ompl::base::State* state) const override;
  double distance(const ompl::base::State* a, const ompl::base::State* b) const override;
  bool equalStates(const ompl::base::State* a, const ompl::base::State* b) const override;
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   ompl::base::State* state) const override;
  double getMaximumExtent() const override;
  void setup() override;

 private:
  void updateSegmentFraction();

  KinematicModel model_;
  std::vector<char> continuous_;
  double max_displacement_ = 0.01;
  double reach_ = 0.0;  // W; set from the model in the constructor
};

/// The JointStateSpace under `space`: the space itself, or the one a WrapperStateSpace (e.g. a
/// ConstrainedStateSpace) wraps, through any number of wrappers; nullptr if there is none.
const JointStateSpace* findJointStateSpace(const ompl::base::StateSpace& space);

/// The joint values (contiguous doubles) of a state of `space`: a JointStateSpace state, or a
/// state of wrappers around one (ConstrainedStateSpace::StateType is unwrapped with getState()).
/// @pre findJointStateSpace(space) is not nullptr.
const double* jointValues(const ompl::base::StateSpace& space, const ompl::base::State* state);
double* jointValues(const ompl::base::StateSpace& space, ompl::base::State* state);

}  // namespace cyclik::planners
