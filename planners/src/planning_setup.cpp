#include "cyclik/planners/planning_setup.hpp"

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/Time.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "cyclik/collision/allowed_collision_matrix.hpp"
#include "cyclik/collision/collision.hpp"
#include "cyclik/collision/collision_data.hpp"
#include "cyclik/collision/moveit_scene.hpp"
#include "cyclik/collision/robot_loader.hpp"
#include "cyclik/kinematics/error.hpp"
#include "cyclik/kinematics/format.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/kinematics/random.hpp"
#include "cyclik/planners/multi_goal_rrt_connect.hpp"

namespace cyclik::planners {
namespace {

/// The robot of the options, through loadRobot() (the one way in from files).
LoadedRobot loadModel(const std::string& urdf, const PlanningOptions& options) {
  RobotDescription d;
  d.urdf = urdf;
  d.srdf = options.srdf;
  d.group = options.group;
  d.base_link = options.chain.base_link;
  d.tip_link = options.chain.tip_link;
  d.package_dirs = options.geometry.package_dirs;
  d.joint_values = options.geometry.joint_values;
  d.excluded_links = options.geometry.excluded_links;
  d.strict_srdf = options.strict_srdf;
  d.acm_file = options.acm_file;
  d.acm_samples = options.acm_samples;
  d.acm_rng_seed = options.acm_rng_seed;
  return loadRobot(d);
}

/// The obstacles of a scene file: a MoveIt PlanningScene (.yaml, .yml) in the robot's frames,
/// else a JSON scene file.
CollisionWorld loadWorld(const std::string& path, const LoadedRobot& robot,
                         const SceneOptions& options) {
  const auto ends = [&](const std::string& suffix) {
    return path.size() >= suffix.size() &&
           path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends(".yaml") || ends(".yml")) return loadMoveItScene(path, robot.sceneOptions()).world;
  return loadScene(path, options);
}

/// `seconds` as a time budget handed to OMPL, which adds it to ompl::time::now() in
/// system_clock ticks: positive (or 0 where `zero` is allowed), finite, and no more than that
/// clock can count from now (about 7e9 s: beyond, OMPL's conversion overflows).
/// @throws std::invalid_argument naming `what` and the value otherwise.
void checkTimeBudget(double seconds, const char* what, bool zero) {
  const double room =
      std::chrono::duration<double>(ompl::time::point::max() - ompl::time::now()).count() - 1.0;
  if ((zero ? seconds >= 0.0 : seconds > 0.0) && seconds <= room) return;
  throw std::invalid_argument(std::string("PlanningSetup: ") + what + " = " +
                              formatNumber(seconds) + " s is not a time budget: it must be " +
                              (zero ? "0 or positive" : "positive") + ", finite and at most " +
                              formatNumber(std::floor(room)) + " s (what OMPL's clock can count)");
}

void checkPath(const KinematicModel& model, const std::vector<VectorXd>& path) {
  for (size_t i = 0; i < path.size(); ++i) {
    if (path[i].size() != model.nq()) {
      throw std::invalid_argument("path state " + std::to_string(i) + " has " +
                                  std::to_string(path[i].size()) + " values, the model " +
                                  std::to_string(model.nq()));
    }
  }
}

/// A RealVectorStateSampler with a given local seed (PlanningOptions::planner_rng_seed).
class SeededStateSampler : public ompl::base::RealVectorStateSampler {
 public:
  SeededStateSampler(const ompl::base::StateSpace* space, std::uint_fast32_t seed)
      : RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

/// The seed of the k-th sampler of a run: splitmix64 of (seed, k), never 0 (OMPL warns on 0).
std::uint_fast32_t samplerSeed(std::uint32_t seed, unsigned long k) {
  std::uint64_t z = (static_cast<std::uint64_t>(seed) << 32) + k + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  const auto s = static_cast<std::uint32_t>(z);
  return s == 0 ? 1u : s;
}

/// The states of a GoalState or GoalStates goal as configurations (nq values each).
std::vector<VectorXd> goalStatesOf(const ompl::base::Goal* goal, const ompl::base::StateSpace& space,
                                   int nq) {
  std::vector<VectorXd> out;
  if (const auto* one = dynamic_cast<const ompl::base::GoalState*>(goal)) {
    out.emplace_back(Eigen::Map<const VectorXd>(jointValues(space, one->getState()), nq));
  } else if (const auto* some = dynamic_cast<const ompl::base::GoalStates*>(goal)) {
    for (size_t i = 0; i < some->getStateCount(); ++i) {
      out.emplace_back(Eigen::Map<const VectorXd>(jointValues(space, some->getState(i)), nq));
    }
  }
  return out;
}

}  // namespace

PlanningSetup::PlanningSetup(const std::string& urdf_path, const std::string& scene_path,
                             const CartesianGoal& goal, const Eigen::Ref<const VectorXd>& start,
                             const PlanningOptions& options)
    : options_(options) {
  const LoadedRobot robot = loadModel(urdf_path, options);
  model_ = robot.model;
  warnings_ = robot.warnings;
  if (!scene_path.empty()) world_ = loadWorld(scene_path, robot, options.scene);
  goal.validate();
  cartesian_goal_ = goal;
  build(start);
}

PlanningSetup::PlanningSetup(std::shared_ptr<const CollisionModel> model,
                             const CollisionWorld& world, const CartesianGoal& goal,
                             const Eigen::Ref<const VectorXd>& start,
                             const PlanningOptions& options)
    : options_(options), model_(std::move(model)), world_(world) {
  if (!model_) throw std::invalid_argument("PlanningSetup: no collision model");
  goal.validate();
  cartesian_goal_ = goal;
  build(start);
}

PlanningSetup::PlanningSetup(const std::string& urdf_path, const std::string& scene_path,
                             const JointGoal& goal, const Eigen::Ref<const VectorXd>& start,
                             const PlanningOptions& options)
    : options_(options), joint_goal_(goal) {
  const LoadedRobot robot = loadModel(urdf_path, options);
  model_ = robot.model;
  warnings_ = robot.warnings;
  if (!scene_path.empty()) world_ = loadWorld(scene_path, robot, options.scene);
  build(start);
}

PlanningSetup::PlanningSetup(std::shared_ptr<const CollisionModel> model,
                             const CollisionWorld& world, const JointGoal& goal,
                             const Eigen::Ref<const VectorXd>& start,
                             const PlanningOptions& options)
    : options_(options), model_(std::move(model)), world_(world), joint_goal_(goal) {
  if (!model_) throw std::invalid_argument("PlanningSetup: no collision model");
  build(start);
}

PlanningSetup::~PlanningSetup() {
  // The planner before the problem definition and space information it uses (OMPL 1.5.2's
  // PlannerInputStates::clear() use-after-free, ompl/ompl#928), and a lazy goal's thread first.
  if (auto* lazy = dynamic_cast<LazyCartesianGoal*>(goal_.get())) lazy->stopSampling();
  if (setup_) {
    clearPlanner();
    setup_->setPlanner(nullptr);
  }
}

void PlanningSetup::clearPlanner() {
  const ompl::base::PlannerPtr& planner = setup_->getPlanner();
  if (planner && planner->isSetup()) planner->clear();
  setup_->getProblemDefinition()->clearSolutionPaths();
}

void PlanningSetup::checkConfiguration(const char* what,
                                       const Eigen::Ref<const VectorXd>& q) const {
  const KinematicModel& kinematics = model_->kinematics();
  if (q.size() != kinematics.nq()) {
    throw std::invalid_argument(std::string("PlanningSetup: ") + what + " has " +
                                std::to_string(q.size()) + " values, the model " +
                                std::to_string(kinematics.nq()));
  }
  if (!withinLimits(kinematics, q)) {
    VectorXd moved = q;
    moveIntoLimits(kinematics, moved, std::string("PlanningSetup: ") + what, 0.0);
  }
  CollisionData data(*model_, world_);
  const std::vector<CollisionPair> pairs = collidingPairs(*model_, data, q, options_.validity.scope);
  if (!pairs.empty()) {
    std::string names;
    for (const CollisionPair& p : pairs) {
      names += (names.empty() ? "" : ", ") + pairName(*model_, data, p);
    }
    throw std::invalid_argument(std::string("PlanningSetup: ") + what + " is in collision (" +
                                names + ")");
  }
}

std::shared_ptr<StateValidityChecker> PlanningSetup::makeValidityChecker() const {
  return std::make_shared<StateValidityChecker>(setup_->getSpaceInformation(), model_, world_,
                                                options_.validity, spheres_);
}

ompl::base::MotionValidatorPtr PlanningSetup::makeMotionValidator() const {
  if (options_.validity.tier == CollisionTier::kMeshes || options_.validity.min_clearance > 0.0) {
    return std::make_shared<ompl::base::DiscreteMotionValidator>(setup_->getSpaceInformation());
  }
  return std::make_shared<CertifiedMotionValidator>(setup_->getSpaceInformation(), checker_,
                                                    options_.motion);
}

void PlanningSetup::build(const Eigen::Ref<const VectorXd>& start) {
  checkTimeBudget(options_.simplify_time, "PlanningOptions::simplify_time", true);
  if (!(options_.planner_range >= 0.0) || !std::isfinite(options_.planner_range)) {
    throw std::invalid_argument("PlanningSetup: PlanningOptions::planner_range = " +
                                formatNumber(options_.planner_range) +
                                " is not finite and >= 0");
  }
  start_ = start;
  adjustments_ = moveIntoLimits(model_->kinematics(), start_, "PlanningSetup: the start",
                                options_.limit_tolerance);
  checkConfiguration("the start configuration", start_);
  if (joint_goal_) {
    if (!(joint_goal_->tolerance > 0.0) || !std::isfinite(joint_goal_->tolerance)) {
      throw std::invalid_argument("PlanningSetup: the joint goal's tolerance = " +
                                  formatNumber(joint_goal_->tolerance) +
                                  " is not positive and finite");
    }
    std::vector<LimitAdjustment> goal_moved = moveIntoLimits(
        model_->kinematics(), joint_goal_->q, "PlanningSetup: the joint goal",
        options_.limit_tolerance);
    goal_adjustments_ = std::move(goal_moved);
    checkConfiguration("the joint goal configuration", joint_goal_->q);
  }
  space_ = std::make_shared<JointStateSpace>(model_->kinematics());
  space_->setReach(robotReach(*model_));
  space_->setMaxDisplacement(options_.max_displacement);
  if (options_.planner_rng_seed) {
    sampler_count_ = std::make_shared<unsigned long>(0);
    const std::uint32_t seed = *options_.planner_rng_seed;
    space_->setStateSamplerAllocator(
        [seed, count = sampler_count_](const ompl::base::StateSpace* space) {
          return std::make_shared<SeededStateSampler>(space, samplerSeed(seed, (*count)++));
        });
  }
  setup_ = std::make_unique<ompl::geometric::SimpleSetup>(space_);
  const ompl::base::SpaceInformationPtr& si = setup_->getSpaceInformation();
  if (options_.validity.tier != CollisionTier::kMeshes) {
    spheres_ = options_.sphere_model ? options_.sphere_model
                                     : std::make_shared<const SphereModel>(*model_, options_.spheres);
  }
  checker_ = makeValidityChecker();
  setup_->setStateValidityChecker(checker_);
  motion_validator_ = makeMotionValidator();
  si->setMotionValidator(motion_validator_);
  ompl::base::ScopedState<> s(space_);
  space_->setConfiguration(s.get(), start_);
  setup_->setStartState(s);
  if (options_.goal.q_start.size() == 0 && options_.goal_ik_from_start) {
    options_.goal.q_start = start_;
  }
  auto planner = std::make_shared<MultiGoalRRTConnect>(si);
  if (options_.planner_range > 0.0) planner->setRange(options_.planner_range);
  setup_->setPlanner(planner);
  makeGoal(nullptr);
}

void PlanningSetup::makeGoal(std::unique_ptr<GoalIkSolver> solver) {
  const ompl::base::SpaceInformationPtr& si = setup_->getSpaceInformation();
  if (auto* lazy = dynamic_cast<LazyCartesianGoal*>(goal_.get())) lazy->stopSampling();
  if (joint_goal_) {
    auto goal = std::make_shared<ompl::base::GoalState>(si);
    ompl::base::ScopedState<> q(space_);
    space_->setConfiguration(q.get(), joint_goal_->q);
    goal->setState(q);
    goal->setThreshold(joint_goal_->tolerance);
    goal_ = goal;
  } else if (options_.lazy_goal) {
    goal_ = std::make_shared<LazyCartesianGoal>(si, cartesian_goal_, options_.goal,
                                                std::move(solver));
  } else {
    goal_ = std::make_shared<CartesianGoalRegion>(si, cartesian_goal_, options_.goal,
                                                  std::move(solver));
  }
  setup_->setGoal(goal_);
}

void PlanningSetup::setGoalIkSolver(std::unique_ptr<GoalIkSolver> solver) {
  if (joint_goal_) {
    throw std::invalid_argument("PlanningSetup::setGoalIkSolver: the goal is a joint goal (no IK)");
  }
  makeGoal(std::move(solver));
}

const ompl::base::GoalPtr& PlanningSetup::goal() const {
  return setup_->getProblemDefinition()->getGoal();
}

GoalSamplerStats PlanningSetup::goalStats() const {
  const ompl::base::Goal* goal = this->goal().get();
  if (const auto* lazy = dynamic_cast<const LazyCartesianGoal*>(goal)) return lazy->stats();
  if (const auto* region = dynamic_cast<const CartesianGoalRegion*>(goal)) return region->stats();
  GoalSamplerStats stats;
  stats.goals = static_cast<long>(goalStatesOf(goal, *space_, model().nq()).size());
  return stats;
}

std::vector<VectorXd> PlanningSetup::goalConfigurations() const {
  const ompl::base::Goal* goal = this->goal().get();
  if (const auto* lazy = dynamic_cast<const LazyCartesianGoal*>(goal)) {
    return lazy->goalConfigurations();
  }
  if (const auto* region = dynamic_cast<const CartesianGoalRegion*>(goal)) {
    return region->goalConfigurations();
  }
  return goalStatesOf(goal, *space_, model().nq());
}

void PlanningSetup::clear() {
  clearPlanner();
  new_run_ = true;
  ompl::base::Goal* goal = this->goal().get();
  if (auto* lazy = dynamic_cast<LazyCartesianGoal*>(goal)) {
    lazy->clear();
  } else if (auto* region = dynamic_cast<CartesianGoalRegion*>(goal)) {
    region->clear();
  }
}

void PlanningSetup::clear(std::uint64_t goal_seed) {
  clearPlanner();
  new_run_ = true;
  ompl::base::Goal* goal = this->goal().get();
  if (auto* lazy = dynamic_cast<LazyCartesianGoal*>(goal)) {
    lazy->clear(goal_seed);
  } else if (auto* region = dynamic_cast<CartesianGoalRegion*>(goal)) {
    region->clear(goal_seed);
  }
}

PlanResult PlanningSetup::plan(double time_limit) {
  checkTimeBudget(time_limit, "the time limit of plan()", false);  // not a planning failure
  PlanResult result;
  ompl::base::Goal* const goal = this->goal().get();
  auto* lazy = dynamic_cast<LazyCartesianGoal*>(goal);
  const bool cartesian = lazy != nullptr || dynamic_cast<CartesianGoalRegion*>(goal) != nullptr;
  try {
    setup_->setup();
    // The run's sampler seeds from 0, after whatever setup() made (only the first time).
    if (new_run_ && sampler_count_) *sampler_count_ = 0;
    new_run_ = false;
    if (lazy != nullptr) lazy->startSampling();  // no-op if running; the space is set up now
    result.status = setup_->solve(time_limit);
  } catch (const std::exception& e) {
    OMPL_ERROR("cyclik PlanningSetup::plan: %s", e.what());
    result.status = ompl::base::PlannerStatus::CRASH;
  }
  if (lazy != nullptr) lazy->stopSampling();
  result.planning_time = setup_->getLastPlanComputationTime();
  result.exact = result.status == ompl::base::PlannerStatus::EXACT_SOLUTION;
  result.goal = goalStats();
  if (!result.exact) {
    if (cartesian && result.goal.goals == 0 && result.goal.ik_attempts == 0 &&
        result.status != ompl::base::PlannerStatus::CRASH) {
      // Not the goal's failure: the planner stopped before it asked for a goal state.
      result.status = ompl::base::PlannerStatus::TIMEOUT;
      result.message = "the time limit of " + formatNumber(time_limit) +
                       " s is too small for one IK attempt: no goal state was sought";
    } else if (cartesian && result.goal.goals == 0 &&
               result.status != ompl::base::PlannerStatus::CRASH) {
      result.status = ompl::base::PlannerStatus::INVALID_GOAL;
      result.message = "no goal state: " + std::to_string(result.goal.ik_attempts) +
                       " IK attempts found no within-limits collision-free solution (" +
                       std::to_string(result.goal.ik_rejected) +
                       " solutions in collision rejected)";
    } else {
      result.message = std::string("no exact solution: ") + result.status.asString();
    }
    return result;
  }

  const auto t0 = std::chrono::steady_clock::now();
  ompl::geometric::PathGeometric& path = setup_->getSolutionPath();
  switch (options_.simplification) {
    case Simplification::kBounded:
      result.simplify = simplifyPath(path, options_.simplify, options_.simplify_time);
      break;
    case Simplification::kOmpl:
      setup_->simplifySolution(options_.simplify_time);
      break;
    case Simplification::kNone:
      break;
  }
  if (options_.interpolate) path.interpolate();
  // A motion validator other than OMPL's discrete one (which checks every state interpolation
  // makes) leaves the interpolated states unchecked: check them, so that no state of a returned
  // path is invalid (a contact between the states a fallback sampled, see
  // CertifiedMotionValidator).
  const auto* discrete = dynamic_cast<const ompl::base::DiscreteMotionValidator*>(
      setup_->getSpaceInformation()->getMotionValidator().get());
  if (discrete == nullptr) {
    for (size_t i = 0; i < path.getStateCount(); ++i) {
      if (checker_->isValid(path.getState(i))) continue;
      result.exact = false;
      result.message = "state " + std::to_string(i) + " of the " +
                       std::to_string(path.getStateCount()) +
                       " states of the interpolated path is invalid (a contact between the "
                       "states the motion validator looked at): no path returned";
      result.simplification_time =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return result;
    }
  }
  result.simplification_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.path_length = path.length();
  const int nq = model().nq();
  KinematicData data(model());
  Vector3d previous = Vector3d::Zero();
  for (size_t i = 0; i < path.getStateCount(); ++i) {
    const Eigen::Map<const VectorXd> q(jointValues(*space_, path.getState(i)), nq);
    result.path.emplace_back(q);
    forwardKinematics(model(), data, q);
    if (i > 0) result.tool_path_length += (data.X_BE.translation() - previous).norm();
    previous = data.X_BE.translation();
  }
  // The final tool error against the nearest target (by the goal's normalized distance); for a
  // joint goal, against the tool pose at the goal configuration.
  std::vector<IkTarget> targets = cartesian_goal_.targets;
  Vector6d tolerance = cartesian_goal_.tolerance;
  if (joint_goal_) {
    KinematicData at_goal(model());
    forwardKinematics(model(), at_goal, joint_goal_->q);
    targets = {IkTarget::pose(at_goal.X_BE)};
    tolerance.setOnes();
    ompl::base::ScopedState<> q(space_);
    space_->setConfiguration(q.get(), joint_goal_->q);
    result.joint_error = space_->distance(path.getStates().back(), q.get());
  }
  double best = std::numeric_limits<double>::infinity();
  for (const IkTarget& t : targets) {
    const Vector6d e = goalFrameError(data.X_BE, t);
    double r = 0.0;
    for (int i = 0; i < 6; ++i) r = std::max(r, std::abs(e[i]) / tolerance[i]);
    if (r < best) {
      best = r;
      result.orientation_error = e.head<3>().norm();
      result.position_error = e.tail<3>().norm();
    }
  }
  return result;
}

std::string formatPathCsv(const KinematicModel& model, const std::vector<VectorXd>& path) {
  checkPath(model, path);
  std::ostringstream out;
  out << "step";
  for (const Variable& v : model.variables()) out << ",q_" << v.name;
  out << ",x,y,z,qw,qx,qy,qz\n";
  KinematicData data(model);
  for (size_t i = 0; i < path.size(); ++i) {
    forwardKinematics(model, data, path[i]);
    out << i;
    for (int j = 0; j < model.nq(); ++j) out << ',' << formatNumber(path[i][j]);
    const Eigen::Quaterniond quat(data.X_BE.linear());
    const Vector3d& p = data.X_BE.translation();
    out << ',' << formatNumber(p.x()) << ',' << formatNumber(p.y()) << ',' << formatNumber(p.z())
        << ',' << formatNumber(quat.w()) << ',' << formatNumber(quat.x()) << ','
        << formatNumber(quat.y()) << ',' << formatNumber(quat.z()) << '\n';
  }
  return out.str();
}

std::string formatPathJson(const KinematicModel& model, const std::vector<VectorXd>& path) {
  checkPath(model, path);
  const auto quoted = [](const std::string& s) {
    std::string q = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') q += '\\';
      q += c;
    }
    return q + "\"";
  };
  std::ostringstream out;
  out << "{\n  \"robot\": " << quoted(model.name()) << ",\n  \"base_frame\": "
      << quoted(model.baseFrame()) << ",\n  \"tip_frame\": " << quoted(model.tipFrame())
      << ",\n  \"joints\": [";
  for (int j = 0; j < model.nq(); ++j) out << (j ? ", " : "") << quoted(model.variable(j).name);
  out << "],\n  \"states\": [";
  KinematicData data(model);
  for (size_t i = 0; i < path.size(); ++i) {
    forwardKinematics(model, data, path[i]);
    out << (i ? ",\n" : "\n") << "    {\"q\": [";
    for (int j = 0; j < model.nq(); ++j) out << (j ? ", " : "") << formatNumber(path[i][j]);
    const Eigen::Quaterniond quat(data.X_BE.linear());
    const Vector3d& p = data.X_BE.translation();
    out << "], \"xyz\": [" << formatNumber(p.x()) << ", " << formatNumber(p.y()) << ", "
        << formatNumber(p.z()) << "], \"quaternion\": [" << formatNumber(quat.w()) << ", "
        << formatNumber(quat.x()) << ", " << formatNumber(quat.y()) << ", "
        << formatNumber(quat.z()) << "]}";
  }
  out << "\n  ]\n}\n";
  return out.str();
}

void savePath(const std::string& file, const KinematicModel& model,
              const std::vector<VectorXd>& path) {
  const bool json = file.size() >= 5 && file.compare(file.size() - 5, 5, ".json") == 0;
  const std::string text = json ? formatPathJson(model, path) : formatPathCsv(model, path);
  writeTextFile(file, text);
}

}  // namespace cyclik::planners
