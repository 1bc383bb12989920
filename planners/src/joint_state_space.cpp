#include "cyclik/planners/joint_state_space.hpp"

#include <ompl/base/spaces/WrapperStateSpace.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace cyclik::planners {
namespace {

/// a - b for a continuous variable: the shortest angular difference, in [-pi, pi).
double angularDifference(double a, double b) {
  double d = std::fmod(a - b + kPi, 2.0 * kPi);
  if (d < 0.0) d += 2.0 * kPi;
  return d - kPi;
}

double wrapAngle(double a) {
  double w = std::fmod(a + kPi, 2.0 * kPi);
  if (w < 0.0) w += 2.0 * kPi;
  return w - kPi;
}

}  // namespace

JointStateSpace::JointStateSpace(const KinematicModel& model)
    : RealVectorStateSpace(static_cast<unsigned int>(model.nq())), model_(model) {
  if (model.nq() <= 0) throw std::invalid_argument("JointStateSpace: the model has no variables");
  setName("cyclik_joints_" + model.name());
  continuous_.assign(static_cast<size_t>(model.nq()), 0);
  ompl::base::RealVectorBounds bounds(static_cast<unsigned int>(model.nq()));
  for (int i = 0; i < model.nq(); ++i) {
    const Variable& v = model.variable(i);
    const auto u = static_cast<size_t>(i);
    if (v.bounded()) {
      bounds.low[u] = v.limits.lower;
      bounds.high[u] = v.limits.upper;
    } else {
      continuous_[u] = 1;
      bounds.low[u] = -kPi;
      bounds.high[u] = kPi;
    }
    setDimensionName(static_cast<unsigned int>(i), v.name);
  }
  setBounds(bounds);
  reach_ = model.length();
  updateSegmentFraction();
}

void JointStateSpace::setReach(double metres) {
  if (!(metres > 0.0) || !std::isfinite(metres)) {
    throw std::invalid_argument("JointStateSpace::setReach: " + std::to_string(metres) +
                                " m is not positive and finite");
  }
  reach_ = metres;
  updateSegmentFraction();
}

void JointStateSpace::setMaxDisplacement(double metres) {
  if (!(metres > 0.0) || !std::isfinite(metres)) {
    throw std::invalid_argument("JointStateSpace::setMaxDisplacement: " + std::to_string(metres) +
                                " m is not positive and finite");
  }
  max_displacement_ = metres;
  updateSegmentFraction();
}

void JointStateSpace::updateSegmentFraction() {
  // s_i = W for revolute (and custom) variables, 1 for prismatic ones; see the class comment.
  double s2 = 0.0;
  const double W = reach_;
  for (int i = 0; i < model_.nq(); ++i) {
    const double s = model_.variable(i).type == VariableType::kPrismatic ? 1.0 : W;
    s2 += s * s;
  }
  const double segment = max_displacement_ / std::sqrt(s2);
  setLongestValidSegmentFraction(std::min(1.0, segment / getMaximumExtent()));
}

void JointStateSpace::setConfiguration(ompl::base::State* state,
                                       const Eigen::Ref<const VectorXd>& q) const {
  if (q.size() != model_.nq()) {
    throw std::invalid_argument("JointStateSpace::setConfiguration: q has " +
                                std::to_string(q.size()) + " values, the model " +
                                std::to_string(model_.nq()));
  }
  configuration(state, model_.nq()) = q;
}

void JointStateSpace::enforceBounds(ompl::base::State* state) const {
  double* x = state->as<StateType>()->values;
  for (unsigned int i = 0; i < dimension_; ++i) {
    if (continuous_[i] != 0) {
      x[i] = wrapAngle(x[i]);
    } else if (x[i] > bounds_.high[i]) {
      x[i] = bounds_.high[i];
    } else if (x[i] < bounds_.low[i]) {
      x[i] = bounds_.low[i];
    }
  }
}

bool JointStateSpace::satisfiesBounds(const ompl::base::State* state) const {
  const double* x = state->as<StateType>()->values;
  for (unsigned int i = 0; i < dimension_; ++i) {
    if (!std::isfinite(x[i])) return false;
    if (continuous_[i] != 0) continue;
    if (x[i] - std::numeric_limits<double>::epsilon() > bounds_.high[i] ||
        x[i] + std::numeric_limits<double>::epsilon() < bounds_.low[i]) {
      return false;
    }
  }
  return true;
}

double JointStateSpace::distance(const ompl::base::State* a, const ompl::base::State* b) const {
  const double* x = a->as<StateType>()->values;
  const double* y = b->as<StateType>()->values;
  double d2 = 0.0;
  for (unsigned int i = 0; i < dimension_; ++i) {
    const double d = continuous_[i] != 0 ? angularDifference(x[i], y[i]) : x[i] - y[i];
    d2 += d * d;
  }
  return std::sqrt(d2);
}

bool JointStateSpace::equalStates(const ompl::base::State* a, const ompl::base::State* b) const {
  const double* x = a->as<StateType>()->values;
  const double* y = b->as<StateType>()->values;
  for (unsigned int i = 0; i < dimension_; ++i) {
    const double d = continuous_[i] != 0 ? angularDifference(x[i], y[i]) : x[i] - y[i];
    if (std::abs(d) > std::numeric_limits<double>::epsilon() * 2.0) return false;
  }
  return true;
}

void JointStateSpace::unwrappedMotion(const ompl::base::State* from, const ompl::base::State* to,
                                      double* qa, double* qb) const {
  const double* x = from->as<StateType>()->values;
  const double* y = to->as<StateType>()->values;
  for (unsigned int i = 0; i < dimension_; ++i) {
    qa[i] = x[i];
    qb[i] = continuous_[i] != 0 ? x[i] + angularDifference(y[i], x[i]) : y[i];
  }
}

void JointStateSpace::interpolate(const ompl::base::State* from, const ompl::base::State* to,
                                  double t, ompl::base::State* state) const {
  const double* x = from->as<StateType>()->values;
  const double* y = to->as<StateType>()->values;
  double* out = state->as<StateType>()->values;
  for (unsigned int i = 0; i < dimension_; ++i) {
    if (continuous_[i] != 0) {
      out[i] = wrapAngle(x[i] + t * angularDifference(y[i], x[i]));
    } else {
      out[i] = x[i] + t * (y[i] - x[i]);
    }
  }
}

double JointStateSpace::getMaximumExtent() const {
  double e2 = 0.0;
  for (unsigned int i = 0; i < dimension_; ++i) {
    // A continuous variable is at most pi away from any other value.
    const double e = continuous_[i] != 0 ? kPi : bounds_.high[i] - bounds_.low[i];
    e2 += e * e;
  }
  return std::sqrt(e2);
}

void JointStateSpace::setup() { RealVectorStateSpace::setup(); }

const JointStateSpace* findJointStateSpace(const ompl::base::StateSpace& space) {
  const ompl::base::StateSpace* s = &space;
  for (int depth = 0; depth < 16 && s != nullptr; ++depth) {
    if (const auto* joint = dynamic_cast<const JointStateSpace*>(s)) return joint;
    const auto* wrapper = dynamic_cast<const ompl::base::WrapperStateSpace*>(s);
    if (wrapper == nullptr) return nullptr;
    s = wrapper->getSpace().get();
  }
  return nullptr;
}

const double* jointValues(const ompl::base::StateSpace& space, const ompl::base::State* state) {
  const ompl::base::StateSpace* s = &space;
  while (const auto* wrapper = dynamic_cast<const ompl::base::WrapperStateSpace*>(s)) {
    state = state->as<ompl::base::WrapperStateSpace::StateType>()->getState();
    s = wrapper->getSpace().get();
  }
  return state->as<ompl::base::RealVectorStateSpace::StateType>()->values;
}

double* jointValues(const ompl::base::StateSpace& space, ompl::base::State* state) {
  return const_cast<double*>(jointValues(space, static_cast<const ompl::base::State*>(state)));
}

}  // namespace cyclik::planners
