#include "cyclik/planners/goal_sampler.hpp"

#include <ompl/util/Console.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "cyclik/collision/collision_data.hpp"
#include "cyclik/collision/collision_free_ik.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/planners/joint_state_space.hpp"
#include "cyclik/planners/state_validity_checker.hpp"
#include "object_pool.hpp"

namespace cyclik::planners {

// ---------------------------------------------------------------------------------------------
// CartesianGoal

CartesianGoal CartesianGoal::pose(const Isometry3d& X_BG) {
  CartesianGoal g;
  g.targets.push_back(IkTarget::pose(X_BG));
  return g;
}

CartesianGoal CartesianGoal::position(const Vector3d& p_BG) {
  CartesianGoal g;
  g.targets.push_back(IkTarget::position(p_BG));
  return g;
}

CartesianGoal CartesianGoal::poseWithTolerance(const Isometry3d& X_BG, const Vector6d& tolerance) {
  CartesianGoal g;
  IkTarget t = IkTarget::pose(X_BG);
  g.tolerance = tolerance;
  for (int i = 0; i < 6; ++i) {
    if (std::isinf(tolerance[i]) && tolerance[i] > 0) {
      t.weights[i] = 0.0;       // free axis
      g.tolerance[i] = 1.0;     // not checked (weight 0); a finite value for the IK
    }
  }
  g.targets.push_back(t);
  return g;
}

CartesianGoal CartesianGoal::anyOf(const std::vector<Isometry3d>& poses) {
  CartesianGoal g;
  for (const Isometry3d& X : poses) g.targets.push_back(IkTarget::pose(X));
  return g;
}

void CartesianGoal::validate() const {
  if (targets.empty()) throw std::invalid_argument("CartesianGoal: no target");
  for (size_t k = 0; k < targets.size(); ++k) {
    validateTarget(targets[k], ("CartesianGoal: target " + std::to_string(k)).c_str());
  }
  for (int i = 0; i < 6; ++i) {
    if (!(tolerance[i] > 0.0)) {
      throw std::invalid_argument("CartesianGoal: tolerance[" + std::to_string(i) + "] = " +
                                  std::to_string(tolerance[i]) + " is not positive");
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The default solver

namespace {

class CcdGoalIkSolver : public GoalIkSolver {
 public:
  CcdGoalIkSolver(std::shared_ptr<const CollisionModel> model, const CollisionWorld& world,
                  const IkOptions& options, const CollisionScope& scope)
      : model_(std::move(model)),
        data_(*model_, world),
        workspace_(model_->kinematics()),
        options_(options),
        scope_(scope) {}

  Outcome solve(const IkTarget& target, const Vector6d& tolerance,
                const Eigen::Ref<const VectorXd>& q_start, int max_attempts, double timeout,
                std::uint64_t rng_seed, VectorXd& q) override {
    // The IK's norms from the goal's per-axis tolerance: a part whose norm is within its
    // smallest per-axis value has every component within its own.
    options_.orientation_tolerance = tolerance.head<3>().minCoeff();
    options_.position_tolerance = tolerance.tail<3>().minCoeff();
    options_.max_attempts = max_attempts;
    options_.timeout = timeout;
    options_.rng_seed = rng_seed;
    options_.preference = IkPreference::kFirst;
    CollisionFreeIkStats stats;
    solveCollisionFree(*model_, data_, workspace_, target, q_start, options_, result_, scope_,
                       &stats);
    q = result_.q;
    return {result_.success(), std::max(1, stats.attempts), stats.rejected};
  }

  std::string name() const override { return "cyclik CCD"; }

 private:
  std::shared_ptr<const CollisionModel> model_;
  CollisionData data_;
  IkWorkspace workspace_;
  IkOptions options_;
  CollisionScope scope_;
  IkResult result_;
};

void checkOptions(const GoalSamplerOptions& o) {
  if (o.max_goals < 1) throw std::invalid_argument("GoalSamplerOptions: max_goals must be >= 1");
  if (o.max_attempts < 1) {
    throw std::invalid_argument("GoalSamplerOptions: max_attempts must be >= 1");
  }
  if (o.attempts_per_sample < 1) {
    throw std::invalid_argument("GoalSamplerOptions: attempts_per_sample must be >= 1");
  }
  if (!(o.sample_timeout > 0.0) || !std::isfinite(o.sample_timeout)) {
    throw std::invalid_argument("GoalSamplerOptions: sample_timeout must be positive and finite");
  }
  if (!(o.min_distance >= 0.0) || !std::isfinite(o.min_distance)) {
    throw std::invalid_argument("GoalSamplerOptions: min_distance must be >= 0 and finite");
  }
  if (o.q_start.size() > 0 && !o.q_start.allFinite()) {
    throw std::invalid_argument("GoalSamplerOptions: q_start is not finite");
  }
}

const JointStateSpace& jointSpaceOf(const ompl::base::SpaceInformationPtr& si) {
  if (!si) throw std::invalid_argument("Cartesian goal: no SpaceInformation");
  const JointStateSpace* joints = findJointStateSpace(*si->getStateSpace());
  if (joints == nullptr) {
    throw std::invalid_argument("Cartesian goal: the state space '" +
                                si->getStateSpace()->getName() +
                                "' is not a cyclik::planners::JointStateSpace or a wrapper of one");
  }
  return *joints;
}

std::unique_ptr<GoalIkSolver> defaultSolver(const ompl::base::SpaceInformationPtr& si,
                                            const IkOptions& solve) {
  const auto* checker =
      dynamic_cast<const StateValidityChecker*>(si->getStateValidityChecker().get());
  if (checker == nullptr) {
    throw std::invalid_argument(
        "Cartesian goal: without a GoalIkSolver the SpaceInformation's validity checker must be "
        "a cyclik::planners::StateValidityChecker (set it before making the goal)");
  }
  return makeCcdGoalIkSolver(checker->sharedCollisionModel(), checker->world(), solve,
                             checker->options().scope);
}

/// The goal with infinite tolerances turned into free axes (weight 0, a finite tolerance).
CartesianGoal normalized(CartesianGoal goal) {
  for (int i = 0; i < 6; ++i) {
    if (std::isinf(goal.tolerance[i]) && goal.tolerance[i] > 0) {
      for (IkTarget& t : goal.targets) t.weights[i] = 0.0;
      goal.tolerance[i] = 1.0;
    }
  }
  return goal;
}

/// The threshold d < threshold of GoalRegion::isSatisfied() that means d <= 1.
double unitThreshold() { return std::nextafter(1.0, 2.0); }

}  // namespace

std::unique_ptr<GoalIkSolver> makeCcdGoalIkSolver(std::shared_ptr<const CollisionModel> model,
                                                  const CollisionWorld& world,
                                                  const IkOptions& solve,
                                                  const CollisionScope& scope) {
  if (!model) throw std::invalid_argument("makeCcdGoalIkSolver: no collision model");
  return std::make_unique<CcdGoalIkSolver>(std::move(model), world, solve, scope);
}

// ---------------------------------------------------------------------------------------------
// The core

}  // namespace cyclik::planners

namespace cyclik::internal {

using planners::CartesianGoal;
using planners::GoalIkSolver;
using planners::GoalSamplerOptions;
using planners::GoalSamplerStats;

using planners::findJointStateSpace;
using planners::jointValues;
using planners::defaultSolver;
using planners::jointSpaceOf;
using planners::normalized;
using planners::checkOptions;

/// The sampling core of both goal classes: targets, tolerance, budget, found states, the IK
/// solver. Not thread-safe itself (each goal class serializes its use); distance() is.
class CartesianGoalCore {
 public:
  CartesianGoalCore(const ompl::base::SpaceInformationPtr& si, const CartesianGoal& goal,
                    const GoalSamplerOptions& options, std::unique_ptr<GoalIkSolver> solver);
  ~CartesianGoalCore();
  CartesianGoalCore(const CartesianGoalCore&) = delete;
  CartesianGoalCore& operator=(const CartesianGoalCore&) = delete;

  /// One sample's search: a new goal configuration (checked: FK within tolerance, limits,
  /// validity, distinct from the ones found) into q, or false when none was found within the
  /// sample's budget or the run's budget is spent.
  bool findNew(VectorXd& q);
  /// True when max_goals were found or max_attempts spent.
  bool exhausted() const;
  /// Number of findNew() calls in this run.
  long searches() const { return searches_; }
  /// Forgets the states found, the budget spent and reseeds: a new run.
  void reset();
  /// Replaces the seed (options().rng_seed); takes effect at the next reset().
  void setSeed(std::uint64_t rng_seed) { options_.rng_seed = rng_seed; }

  /// max over goal-frame axes of |error| / tolerance for the best target (<= 1: reached).
  /// Thread-safe.
  double distance(const double* q) const;
  /// Independent check of a configuration (FK against the targets, limits, validity checker).
  bool accepts(const Eigen::Ref<const VectorXd>& q);

  const std::vector<VectorXd>& found() const { return found_; }
  /// Writes q into a state of the SpaceInformation's space (wrappers unwrapped).
  void write(const Eigen::Ref<const VectorXd>& q, ompl::base::State* state) const;
  /// Writes a configuration that fails satisfiesBounds()/isValid(): what a sampler hands out
  /// when it has no goal state, so OMPL skips it (nextGoal() rechecks every sample).
  void writeInvalid(ompl::base::State* state) const;

  const CartesianGoal& goal() const { return goal_; }
  const GoalSamplerOptions& options() const { return options_; }
  GoalSamplerStats stats() const;
  const GoalIkSolver& solver() const { return *solver_; }

 private:
  ompl::base::SpaceInformationPtr si_;
  const ompl::base::StateSpace* space_;
  KinematicModel model_;
  CartesianGoal goal_;
  GoalSamplerOptions options_;
  std::unique_ptr<GoalIkSolver> solver_;
  Rng rng_;
  KinematicData data_;
  ompl::base::State* scratch_;
  std::vector<VectorXd> found_;
  VectorXd start_, q_try_;
  long attempts_ = 0;
  long calls_ = 0;
  long searches_ = 0;
  std::atomic<long> ik_calls_{0}, ik_attempts_{0}, ik_successes_{0}, ik_rejected_{0}, rejected_{0},
      goals_{0}, ik_nanoseconds_{0};
  ObjectPool<KinematicData> pool_;
};

CartesianGoalCore::CartesianGoalCore(const ompl::base::SpaceInformationPtr& si,
                                     const CartesianGoal& goal, const GoalSamplerOptions& options,
                                     std::unique_ptr<GoalIkSolver> solver)
    : si_(si),
      space_(si ? si->getStateSpace().get() : nullptr),
      model_(jointSpaceOf(si).model()),
      goal_(normalized(goal)),
      options_(options),
      solver_(std::move(solver)),
      rng_(options.rng_seed),
      data_(model_),
      scratch_(nullptr),
      start_(model_.nq()),
      q_try_(model_.nq()),
      pool_([this] { return std::make_unique<KinematicData>(model_); }) {
  goal.validate();
  checkOptions(options_);
  if (options_.q_start.size() > 0 && options_.q_start.size() != model_.nq()) {
    throw std::invalid_argument("GoalSamplerOptions: q_start has " +
                                std::to_string(options_.q_start.size()) + " values, the model " +
                                std::to_string(model_.nq()));
  }
  if (!solver_) solver_ = defaultSolver(si_, options_.solve);
  scratch_ = si_->allocState();
}

CartesianGoalCore::~CartesianGoalCore() {
  if (scratch_ != nullptr) si_->freeState(scratch_);
}

bool CartesianGoalCore::exhausted() const {
  return static_cast<int>(found_.size()) >= options_.max_goals ||
         attempts_ >= options_.max_attempts;
}

void CartesianGoalCore::reset() {
  found_.clear();
  attempts_ = 0;
  calls_ = 0;
  searches_ = 0;
  rng_.seed(options_.rng_seed);
  ik_calls_ = 0;
  ik_attempts_ = 0;
  ik_successes_ = 0;
  ik_rejected_ = 0;
  ik_nanoseconds_ = 0;
  rejected_ = 0;
  goals_ = 0;
}

bool CartesianGoalCore::accepts(const Eigen::Ref<const VectorXd>& q) {
  if (q.size() != model_.nq() || !q.allFinite()) return false;
  if (!withinLimits(model_, q, 0.0)) return false;
  forwardKinematics(model_, data_, q);
  bool reached = false;
  for (const IkTarget& t : goal_.targets) {
    if (withinTolerance(data_.X_BE, t, goal_.tolerance)) {
      reached = true;
      break;
    }
  }
  if (!reached) return false;
  write(q, scratch_);
  return si_->satisfiesBounds(scratch_) && si_->isValid(scratch_);
}

bool CartesianGoalCore::findNew(VectorXd& q) {
  if (exhausted()) return false;
  ++searches_;
  long budget = std::min<long>(options_.attempts_per_sample, options_.max_attempts - attempts_);
  while (budget > 0) {
    const IkTarget& target = goal_.targets[static_cast<size_t>(calls_) % goal_.targets.size()];
    if (calls_ == 0 && options_.q_start.size() > 0) {
      start_ = options_.q_start;
      for (int i = 0; i < model_.nq(); ++i) {  // into the limits, as solveIk() would
        if (model_.variable(i).bounded()) {
          start_[i] = std::clamp(start_[i], model_.lowerLimits()[i], model_.upperLimits()[i]);
        }
      }
    } else {
      randomConfiguration(model_, rng_, start_);
    }
    ++calls_;
    const std::uint64_t seed = rng_();
    const auto t0 = std::chrono::steady_clock::now();
    const GoalIkSolver::Outcome outcome =
        solver_->solve(target, goal_.tolerance, start_, static_cast<int>(budget),
                       options_.sample_timeout, seed, q_try_);
    ik_nanoseconds_.fetch_add(static_cast<long>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                    std::chrono::steady_clock::now() - t0)
                                                    .count()),
                              std::memory_order_relaxed);
    const long used = std::max(1, outcome.attempts);
    attempts_ += used;
    budget -= used;
    ik_calls_.fetch_add(1, std::memory_order_relaxed);
    ik_attempts_.fetch_add(used, std::memory_order_relaxed);
    ik_rejected_.fetch_add(outcome.rejected, std::memory_order_relaxed);
    if (!outcome.success) break;  // the sample's budget (or time) is spent
    ik_successes_.fetch_add(1, std::memory_order_relaxed);
    bool distinct = true;
    for (const VectorXd& f : found_) {
      if (configurationDistance(model_, f, q_try_) <= options_.min_distance) {
        distinct = false;
        break;
      }
    }
    if (!distinct || !accepts(q_try_)) {
      rejected_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    found_.push_back(q_try_);
    goals_.fetch_add(1, std::memory_order_relaxed);
    q = q_try_;
    return true;
  }
  return false;
}

double CartesianGoalCore::distance(const double* x) const {
  const Eigen::Map<const VectorXd> q(x, model_.nq());
  if (!q.allFinite()) return std::numeric_limits<double>::infinity();
  auto data = pool_.acquire();
  forwardKinematics(model_, *data, q);
  double best = std::numeric_limits<double>::infinity();
  for (const IkTarget& t : goal_.targets) {
    const Vector6d e = goalFrameError(data->X_BE, t);
    double r = 0.0;
    for (int i = 0; i < 6; ++i) r = std::max(r, std::abs(e[i]) / goal_.tolerance[i]);
    best = std::min(best, r);
  }
  return best;
}

void CartesianGoalCore::write(const Eigen::Ref<const VectorXd>& q,
                              ompl::base::State* state) const {
  Eigen::Map<VectorXd>(jointValues(*space_, state), model_.nq()) = q;
}

void CartesianGoalCore::writeInvalid(ompl::base::State* state) const {
  Eigen::Map<VectorXd> x(jointValues(*space_, state), model_.nq());
  for (int i = 0; i < model_.nq(); ++i) {
    if (model_.variable(i).bounded()) {
      x.setZero();
      for (int j = 0; j < model_.nq(); ++j) {
        if (model_.variable(j).bounded()) {
          x[j] = std::clamp(0.0, model_.lowerLimits()[j], model_.upperLimits()[j]);
        }
      }
      x[i] = model_.upperLimits()[i] + 1.0;  // outside the bounds: satisfiesBounds() fails
      return;
    }
  }
  x.setConstant(std::numeric_limits<double>::quiet_NaN());  // all continuous: not finite
}

GoalSamplerStats CartesianGoalCore::stats() const {
  GoalSamplerStats s;
  s.ik_calls = ik_calls_.load(std::memory_order_relaxed);
  s.ik_attempts = ik_attempts_.load(std::memory_order_relaxed);
  s.ik_successes = ik_successes_.load(std::memory_order_relaxed);
  s.ik_rejected = ik_rejected_.load(std::memory_order_relaxed);
  s.rejected = rejected_.load(std::memory_order_relaxed);
  s.goals = goals_.load(std::memory_order_relaxed);
  s.ik_seconds = 1e-9 * static_cast<double>(ik_nanoseconds_.load(std::memory_order_relaxed));
  return s;
}

}  // namespace cyclik::internal

namespace cyclik::planners {

class CartesianGoalRegion::Core : public internal::CartesianGoalCore {
  using CartesianGoalCore::CartesianGoalCore;
};

class LazyCartesianGoal::Core : public internal::CartesianGoalCore {
  using CartesianGoalCore::CartesianGoalCore;
};

// ---------------------------------------------------------------------------------------------
// CartesianGoalRegion

CartesianGoalRegion::CartesianGoalRegion(const ompl::base::SpaceInformationPtr& si,
                                         const CartesianGoal& goal,
                                         const GoalSamplerOptions& options,
                                         std::unique_ptr<GoalIkSolver> solver)
    : GoalSampleableRegion(si),
      core_(std::make_unique<Core>(si, goal, options, std::move(solver))) {
  setThreshold(unitThreshold());
}

CartesianGoalRegion::~CartesianGoalRegion() = default;

void CartesianGoalRegion::sampleGoal(ompl::base::State* state) const {
  std::lock_guard<std::mutex> lock(mutex_);
  try {
    VectorXd q;
    const std::vector<VectorXd>& found = core_->found();
    // Until a state exists, searches follow one another in this call: a placeholder written
    // after each failed search would be skipped by nextGoal() with a warning, one a search.
    // Once the run's searches found none, no more are made.
    if (!found.empty() || searching()) {
      do {
        if (core_->findNew(q)) {
          core_->write(q, state);
          return;
        }
      } while (found.empty() && searching());
    }
    if (!found.empty()) {
      core_->write(found[next_++ % found.size()], state);
      return;
    }
  } catch (const std::exception& e) {
    OMPL_ERROR("cyclik CartesianGoalRegion::sampleGoal: %s", e.what());
  } catch (...) {
    OMPL_ERROR("cyclik CartesianGoalRegion::sampleGoal: unknown exception");
  }
  core_->writeInvalid(state);
}

bool CartesianGoalRegion::searching() const {
  return core_->searches() < core_->options().max_goals && !core_->exhausted();
}

unsigned int CartesianGoalRegion::maxSampleCount() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (core_->found().empty() && !searching()) return 0;  // the one placeholder written
  return static_cast<unsigned int>(core_->options().max_goals);
}

bool CartesianGoalRegion::couldSample() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return !core_->found().empty() || searching();
}

double CartesianGoalRegion::distanceGoal(const ompl::base::State* state) const {
  try {
    return core_->distance(jointValues(*si_->getStateSpace(), state));
  } catch (...) {
    return std::numeric_limits<double>::infinity();
  }
}

void CartesianGoalRegion::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  core_->reset();
  next_ = 0;
}

void CartesianGoalRegion::clear(std::uint64_t rng_seed) {
  std::lock_guard<std::mutex> lock(mutex_);
  core_->setSeed(rng_seed);
  core_->reset();
  next_ = 0;
}

std::vector<VectorXd> CartesianGoalRegion::goalConfigurations() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return core_->found();
}

GoalSamplerStats CartesianGoalRegion::stats() const { return core_->stats(); }

const CartesianGoal& CartesianGoalRegion::cartesianGoal() const { return core_->goal(); }

// ---------------------------------------------------------------------------------------------
// LazyCartesianGoal

LazyCartesianGoal::LazyCartesianGoal(const ompl::base::SpaceInformationPtr& si,
                                     const CartesianGoal& goal, const GoalSamplerOptions& options,
                                     std::unique_ptr<GoalIkSolver> solver)
    : GoalLazySamples(
          si,
          [this](const ompl::base::GoalLazySamples* /*goal*/, ompl::base::State* state) {
            return sampleOnce(state);
          },
          /*autoStart=*/false, options.min_distance),
      core_(std::make_unique<Core>(si, goal, options, std::move(solver))) {
  setThreshold(unitThreshold());
  if (si_->isSetup()) startSampling();
}

LazyCartesianGoal::~LazyCartesianGoal() {
  stopSampling();  // before core_ goes
}

bool LazyCartesianGoal::sampleOnce(ompl::base::State* state) {
  try {
    if (core_->exhausted()) return false;
    if (getStateCount() >= static_cast<size_t>(core_->options().max_goals)) return false;
    if (core_->findNew(q_)) {
      core_->write(q_, state);
    } else {
      core_->writeInvalid(state);
    }
    return true;
  } catch (const std::exception& e) {
    OMPL_ERROR("cyclik LazyCartesianGoal: %s (goal sampling ends)", e.what());
  } catch (...) {
    OMPL_ERROR("cyclik LazyCartesianGoal: unknown exception (goal sampling ends)");
  }
  return false;
}

double LazyCartesianGoal::distanceGoal(const ompl::base::State* state) const {
  try {
    return core_->distance(jointValues(*si_->getStateSpace(), state));
  } catch (...) {
    return std::numeric_limits<double>::infinity();
  }
}

void LazyCartesianGoal::clear() {
  stopSampling();
  GoalLazySamples::clear();
  core_->reset();
  if (si_->isSetup()) startSampling();
}

void LazyCartesianGoal::clear(std::uint64_t rng_seed) {
  stopSampling();
  core_->setSeed(rng_seed);
  clear();
}

std::vector<VectorXd> LazyCartesianGoal::goalConfigurations() const {
  std::vector<VectorXd> out;
  const size_t count = getStateCount();
  const int nq = findJointStateSpace(*si_->getStateSpace())->nq();
  for (size_t i = 0; i < count; ++i) {
    const ompl::base::State* s = getState(static_cast<unsigned int>(i));
    out.emplace_back(Eigen::Map<const VectorXd>(jointValues(*si_->getStateSpace(), s), nq));
  }
  return out;
}

GoalSamplerStats LazyCartesianGoal::stats() const { return core_->stats(); }

const CartesianGoal& LazyCartesianGoal::cartesianGoal() const { return core_->goal(); }

}  // namespace cyclik::planners
