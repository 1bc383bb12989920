// PlanningSetup beyond one Cartesian goal: joint goals (validated like the start, statistics of
// their own), a goal swapped in on the SimpleSetup reported as itself, the planner seed, and
// MultiGoalRRTConnect asking for more goal states when the first one cannot be reached.

#include <gtest/gtest.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/util/Console.h>

#include <memory>
#include <limits>
#include <string>
#include <vector>

#include "cyclik/kinematics/format.hpp"
#include "cyclik/planners/multi_goal_rrt_connect.hpp"
#include "cyclik/planners/planning_setup.hpp"
#include "demo_problem.hpp"

namespace cyclik::planners {
namespace {

struct PlanningGoals : ::testing::Test {
  static void SetUpTestSuite() { ompl::msg::setLogLevel(ompl::msg::LOG_NONE); }
  test::DemoProblem problem;

  PlanningOptions options() const {
    PlanningOptions o;
    o.goal.max_goals = 6;
    o.max_displacement = 0.02;
    o.planner_rng_seed = 7;
    return o;
  }

  /// A collision-free configuration reaching the demo's goal pose (the Cartesian setup's first
  /// goal state).
  VectorXd goalConfiguration() const {
    PlanningSetup cartesian(problem.model, problem.world, CartesianGoal::pose(problem.X_BG),
                            problem.start, options());
    const PlanResult r = cartesian.plan(10.0);
    EXPECT_TRUE(r.exact) << r.status.asString();
    return r.path.back();
  }
};

TEST_F(PlanningGoals, JointGoalIsReachedWithItsOwnStatistics) {
  const VectorXd q = goalConfiguration();
  PlanningSetup setup(problem.model, problem.world, JointGoal{q, 1e-6}, problem.start, options());
  ASSERT_TRUE(setup.jointGoal().has_value());
  EXPECT_TRUE(setup.cartesianGoal().targets.empty());
  const PlanResult r = setup.plan(10.0);
  ASSERT_TRUE(r.exact) << r.status.asString() << " " << r.message;
  EXPECT_TRUE(r.message.empty());
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_LT((r.path.front() - problem.start).norm(), 1e-12);
  EXPECT_LE(r.joint_error, 1e-6);
  EXPECT_LE((r.path.back() - q).norm(), 1e-6);
  EXPECT_LT(r.position_error, 1e-5);  // against the tool pose at q
  EXPECT_LT(r.orientation_error, 1e-5);
  EXPECT_EQ(r.goal.goals, 1);
  EXPECT_EQ(r.goal.ik_calls, 0);
  const std::vector<VectorXd> goals = setup.goalConfigurations();
  ASSERT_EQ(goals.size(), 1u);
  EXPECT_LT((goals[0] - q).norm(), 1e-15);
  test::ReferenceCheck reference = problem.reference();
  for (size_t i = 0; i < r.path.size(); ++i) {
    ASSERT_TRUE(problem.independentlyValid(reference, r.path[i])) << "state " << i;
  }
  EXPECT_THROW(setup.setGoalIkSolver(nullptr), std::invalid_argument);
}

TEST_F(PlanningGoals, BadJointGoalsAreRefusedByName) {
  const auto refused = [&](const JointGoal& goal, const CollisionWorld& world,
                           const std::string& expected) {
    try {
      PlanningSetup setup(problem.model, world, goal, problem.start, options());
      ADD_FAILURE() << "joint goal accepted: " << goal.q.transpose();
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("joint goal"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  refused(JointGoal{VectorXd::Zero(5), 1e-6}, problem.world, "5 values");
  VectorXd outside = problem.start;
  outside[1] = 10.0;
  const std::string name = "variable '" + problem.kinematics.variable(1).name + "' = 10";
  refused(JointGoal{outside, 1e-6}, problem.world, name + " is above its upper limit");
  VectorXd nan = problem.start;
  nan[0] = std::nan("");
  refused(JointGoal{nan, 1e-6}, problem.world,
          "variable '" + problem.kinematics.variable(0).name + "' is NaN");
  VectorXd infinite = problem.start;
  infinite[2] = -std::numeric_limits<double>::infinity();
  refused(JointGoal{infinite, 1e-6}, problem.world,
          "variable '" + problem.kinematics.variable(2).name + "' is -inf");
  // Beyond the tolerance by a hair: the limit and the excess are named.
  VectorXd beyond = problem.start;
  beyond[1] = problem.kinematics.upperLimits()[1] + 2 * kLimitTolerance;
  refused(JointGoal{beyond, 1e-6}, problem.world,
          "is above its upper limit " + formatNumber(problem.kinematics.upperLimits()[1]) +
              " by 0.000199");
  refused(JointGoal{problem.start, 0.0}, problem.world, "tolerance");
  refused(JointGoal{problem.start, std::nan("")}, problem.world, "tolerance");
  // A block around the tool of the arm stretched out forward (away from the start): the pair
  // is named.
  KinematicData data(problem.kinematics);
  forwardKinematics(problem.kinematics, data, VectorXd::Zero(6));
  CollisionWorld world = problem.world;
  world.addBox("block", Vector3d(0.1, 0.1, 0.1), Isometry3d(Eigen::Translation3d(data.X_BE.translation())));
  refused(JointGoal{VectorXd::Zero(6), 1e-6}, world, "block");
}

// A start or goal a rounding beyond a limit (the MBM files write +-pi for +-3.14159) is moved
// onto it and reported; the setup plans from there.
TEST_F(PlanningGoals, ValuesARoundingBeyondALimitAreMovedOntoIt) {
  const KinematicModel& km = problem.kinematics;
  const int last = km.nq() - 1;  // the wrist's roll: no contact at either limit
  VectorXd goal = problem.start;
  goal[last] = km.lowerLimits()[last] - 2.6e-6;
  VectorXd start = problem.start;
  start[last] = km.upperLimits()[last] + 0.5 * kLimitTolerance;
  PlanningSetup setup(problem.model, CollisionWorld(), JointGoal{goal, 1e-6}, start, options());
  ASSERT_EQ(setup.startAdjustments().size(), 1u);
  EXPECT_EQ(setup.startAdjustments()[0].variable, last);
  EXPECT_EQ(setup.startAdjustments()[0].value, start[last]);
  EXPECT_EQ(setup.start()[last], km.upperLimits()[last]);
  ASSERT_EQ(setup.goalAdjustments().size(), 1u);
  EXPECT_EQ(setup.goalAdjustments()[0].bound, km.lowerLimits()[last]);
  EXPECT_EQ(setup.jointGoal()->q[last], km.lowerLimits()[last]);
  EXPECT_NE(describe(km, setup.goalAdjustments()[0]).find("lower limit"), std::string::npos);
  EXPECT_TRUE(withinLimits(km, setup.start()));
}

// Regression: a GoalState swapped in on the SimpleSetup was reported INVALID_GOAL ("no goal
// state: 0 IK attempts ...") from the unused Cartesian sampler whenever the run ended without an
// exact solution, and its statistics were the sampler's.
TEST_F(PlanningGoals, GoalSwappedInOnTheSimpleSetupIsTheOneReported) {
  const VectorXd q = goalConfiguration();
  PlanningSetup setup(problem.model, problem.world, CartesianGoal::pose(problem.X_BG),
                      problem.start, options());
  ompl::base::ScopedState<> s(setup.space());
  setup.space()->setConfiguration(s.get(), q);
  setup.simpleSetup().setGoalState(s);
  EXPECT_NE(dynamic_cast<ompl::base::GoalState*>(setup.goal().get()), nullptr);
  const PlanResult short_run = setup.plan(1e-4);  // too short to connect the trees
  if (!short_run.exact) {
    EXPECT_NE(short_run.status, ompl::base::PlannerStatus::INVALID_GOAL) << short_run.message;
    EXPECT_EQ(short_run.message.find("IK"), std::string::npos) << short_run.message;
  }
  EXPECT_EQ(short_run.goal.goals, 1);
  setup.clear();
  const PlanResult r = setup.plan(10.0);
  ASSERT_TRUE(r.exact) << r.status.asString() << " " << r.message;
  EXPECT_LE((r.path.back() - q).norm(), 1e-9);
  EXPECT_EQ(r.goal.goals, 1);
  EXPECT_EQ(r.goal.ik_calls, 0);
  ASSERT_EQ(setup.goalConfigurations().size(), 1u);
}

TEST_F(PlanningGoals, TheSameSeedGivesTheSamePath) {
  PlanningOptions o = options();
  o.simplification = Simplification::kNone;  // the planner's own path
  const CartesianGoal goal = CartesianGoal::pose(problem.X_BG);
  PlanningSetup setup(problem.model, problem.world, goal, problem.start, o);
  const PlanResult first = setup.plan(10.0);
  ASSERT_TRUE(first.exact);
  setup.clear();
  const PlanResult second = setup.plan(10.0);
  ASSERT_TRUE(second.exact);
  PlanningSetup again(problem.model, problem.world, goal, problem.start, o);
  const PlanResult third = again.plan(10.0);
  ASSERT_TRUE(third.exact);
  o.planner_rng_seed = 8;
  PlanningSetup other(problem.model, problem.world, goal, problem.start, o);
  const PlanResult fourth = other.plan(10.0);
  ASSERT_TRUE(fourth.exact);
  const auto same = [](const PlanResult& a, const PlanResult& b) {
    if (a.path.size() != b.path.size()) return false;
    for (size_t i = 0; i < a.path.size(); ++i) {
      if (a.path[i] != b.path[i]) return false;
    }
    return true;
  };
  EXPECT_TRUE(same(first, second)) << first.path.size() << " vs " << second.path.size();
  EXPECT_TRUE(same(first, third)) << first.path.size() << " vs " << third.path.size();
  EXPECT_FALSE(same(first, fourth));  // the seed is what made them equal
  // And with the default bounded simplification (its own seed): the same final path.
  PlanningOptions simplified = options();
  simplified.simplify_time = 0.0;  // its budgets end it, not the clock (loaded machines)
  PlanningSetup a(problem.model, problem.world, goal, problem.start, simplified);
  PlanningSetup b(problem.model, problem.world, goal, problem.start, simplified);
  const PlanResult ra = a.plan(10.0), rb = b.plan(10.0);
  ASSERT_TRUE(ra.exact && rb.exact);
  EXPECT_TRUE(same(ra, rb));
}

/// The validity of `inner` except that the configurations at joint distance (r, R) from `q`
/// are invalid: `q` (within r) is a valid goal from which no motion of one check step leaves,
/// the extreme of a goal deep in a shelf.
class PocketChecker : public ompl::base::StateValidityChecker {
 public:
  PocketChecker(const ompl::base::SpaceInformationPtr& si,
                std::shared_ptr<const ompl::base::StateValidityChecker> inner, VectorXd q)
      : ompl::base::StateValidityChecker(si), inner_(std::move(inner)), q_(std::move(q)) {}
  bool isValid(const ompl::base::State* state) const override {
    const int nq = static_cast<int>(q_.size());
    const double d = (JointStateSpace::configuration(state, nq) - q_).norm();
    if (d > 1e-3 && d < 0.3) return false;
    return inner_->isValid(state);
  }

 private:
  std::shared_ptr<const ompl::base::StateValidityChecker> inner_;
  VectorXd q_;
};

// Starvation: the goal's first state is in a pocket its goal tree cannot grow out of, so OMPL's
// RRTConnect never asks for a second one (it asks only while the goal tree has more than twice
// as many states as goals sampled) and ends by its time limit; MultiGoalRRTConnect asks again
// after goal_stall_iterations and reaches the goal's second target.
TEST_F(PlanningGoals, MultiGoalRRTConnectDoesNotStarveOnAnUnreachableFirstGoal) {
  VectorXd q_pocket(6), q_open(6);
  q_pocket << -0.9, -1.3, 1.0, 0.3, 1.2, 0.2;  // tool above the tables, free
  q_open = problem.start;
  q_open[0] += 0.25;
  q_open[1] += 0.1;
  KinematicData data(problem.kinematics);
  forwardKinematics(problem.kinematics, data, q_pocket);
  const Isometry3d X_pocket = data.X_BE;
  forwardKinematics(problem.kinematics, data, q_open);
  const Isometry3d X_open = data.X_BE;
  test::ReferenceCheck reference = problem.reference();
  ASSERT_TRUE(problem.independentlyValid(reference, q_pocket));
  ASSERT_TRUE(problem.independentlyValid(reference, q_open));
  const CartesianGoal goal = CartesianGoal::anyOf({X_pocket, X_open});

  for (const unsigned int stall : {0u, 200u}) {
    SCOPED_TRACE(stall == 0 ? "RRTConnect's own goal sampling" : "goal_stall_iterations 200");
    PlanningOptions o = options();
    // The pocket is in the state validity checker: OMPL's discrete motion validator asks it,
    // the certified one (sphere tiers) does not.
    o.validity.tier = CollisionTier::kMeshes;
    o.goal_ik_from_start = false;
    o.goal.q_start = q_pocket;  // the first goal state: the pocket's
    PlanningSetup setup(problem.model, problem.world, goal, problem.start, o);
    ompl::base::SpaceInformationPtr si = setup.simpleSetup().getSpaceInformation();
    si->setStateValidityChecker(std::make_shared<PocketChecker>(si, setup.validityChecker(), q_pocket));
    auto planner = std::make_shared<MultiGoalRRTConnect>(si);
    planner->setGoalStallIterations(stall);
    setup.simpleSetup().setPlanner(planner);
    const PlanResult r = setup.plan(stall == 0 ? 1.0 : 10.0);
    ASSERT_GE(setup.goalConfigurations().size(), 1u);
    EXPECT_LT((setup.goalConfigurations()[0] - q_pocket).norm(), 1e-3);  // the pocket first
    if (stall == 0) {
      EXPECT_FALSE(r.exact) << "the pocket was left";
      EXPECT_EQ(r.goal.goals, 1);  // starved: never a second goal state
      EXPECT_EQ(planner->getAddedGoalCount(), 0u);
    } else {
      ASSERT_TRUE(r.exact) << r.status.asString() << " " << r.message;
      EXPECT_GE(r.goal.goals, 2);
      EXPECT_LE(r.goal.goals, 6);  // bounded by max_goals
      EXPECT_GE(planner->getAddedGoalCount(), 1u);
      EXPECT_GT((r.path.back() - q_pocket).norm(), 0.3);  // the other target
    }
  }
}

}  // namespace
}  // namespace cyclik::planners
