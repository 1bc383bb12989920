// JointStateSpace and StateValidityChecker.

#include <gtest/gtest.h>
#include <ompl/base/Constraint.h>
#include <ompl/base/ConstrainedSpaceInformation.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/constraint/ProjectedStateSpace.h>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "cyclik/collision/mesh_loader.hpp"
#include "cyclik/collision/robot_loader.hpp"
#include "cyclik/kinematics/random.hpp"
#include "cyclik/planners/joint_state_space.hpp"
#include "cyclik/planners/state_validity_checker.hpp"
#include "demo_problem.hpp"

namespace cyclik::planners {
namespace {

KinematicModel continuousArm() {
  KinematicModelBuilder b("base");
  Isometry3d X = Isometry3d::Identity();
  b.addJoint("j1", X, RevoluteMotion{Vector3d::UnitZ()}, JointLimits::unbounded(), "l1");
  X.translation() = Vector3d(0.5, 0, 0);
  b.addJoint("j2", X, RevoluteMotion{Vector3d::UnitZ()}, JointLimits{-2.0, 2.0}, "l2");
  b.addJoint("j3", X, PrismaticMotion{Vector3d::UnitX()}, JointLimits{0.0, 0.3}, "l3");
  return b.build();
}

TEST(JointStateSpace, BoundsFromLimitsAndContinuousWrap) {
  const KinematicModel model = continuousArm();
  auto space = std::make_shared<JointStateSpace>(model);
  EXPECT_EQ(space->getDimension(), 3u);
  EXPECT_TRUE(space->isContinuous(0));
  EXPECT_FALSE(space->isContinuous(1));
  EXPECT_DOUBLE_EQ(space->getBounds().low[0], -kPi);
  EXPECT_DOUBLE_EQ(space->getBounds().high[1], 2.0);
  EXPECT_DOUBLE_EQ(space->getBounds().high[2], 0.3);

  ompl::base::ScopedState<> a(space), b(space), c(space);
  a[0] = kPi - 0.1; a[1] = 0.0; a[2] = 0.1;
  b[0] = -kPi + 0.1; b[1] = 0.0; b[2] = 0.1;
  // Across the wrap the distance is 0.2, not 2 pi - 0.2.
  EXPECT_NEAR(space->distance(a.get(), b.get()), 0.2, 1e-12);
  space->interpolate(a.get(), b.get(), 0.5, c.get());
  EXPECT_NEAR(std::abs(c[0]), kPi, 1e-12);
  // A continuous value outside [-pi, pi) satisfies the bounds and enforceBounds wraps it.
  c[0] = 3 * kPi + 0.25;
  EXPECT_TRUE(space->satisfiesBounds(c.get()));
  space->enforceBounds(c.get());
  EXPECT_NEAR(c[0], -kPi + 0.25, 1e-12);
  // Bounded variables are clamped; non-finite values never satisfy the bounds.
  c[1] = 2.5;
  EXPECT_FALSE(space->satisfiesBounds(c.get()));
  space->enforceBounds(c.get());
  EXPECT_DOUBLE_EQ(c[1], 2.0);
  c[2] = std::nan("");
  EXPECT_FALSE(space->satisfiesBounds(c.get()));
  a[0] = kPi; b[0] = -kPi;
  EXPECT_TRUE(space->equalStates(a.get(), b.get()));
}

// The longest valid segment bounds the motion of every frame of the robot by maxDisplacement().
TEST(JointStateSpace, SegmentLengthBoundsTheDisplacement) {
  const test::DemoProblem problem;
  auto space = std::make_shared<JointStateSpace>(problem.kinematics);
  space->setMaxDisplacement(0.01);
  space->setup();
  const double segment = space->getLongestValidSegmentLength();
  ASSERT_GT(segment, 0.0);
  Rng rng(7);
  KinematicData a(problem.kinematics), b(problem.kinematics);
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const VectorXd q = randomConfiguration(problem.kinematics, rng);
    VectorXd dq(q.size());
    for (int i = 0; i < dq.size(); ++i) dq[i] = uniformReal(rng, -1.0, 1.0);
    const VectorXd q2 = q + dq.normalized() * segment;
    forwardKinematics(problem.kinematics, a, q);
    forwardKinematics(problem.kinematics, b, q2);
    for (int f = 0; f < static_cast<int>(problem.kinematics.frames().size()); ++f) {
      const double moved = (framePlacement(problem.kinematics, a, f).translation() -
                            framePlacement(problem.kinematics, b, f).translation())
                               .norm();
      worst = std::max(worst, moved);
    }
  }
  EXPECT_LE(worst, 0.01);
  EXPECT_GT(worst, 0.001);  // not absurdly fine either
}

// The robot's reach counts the geometry below the chain's tip: the MBM Panda's arm group ends at
// panda_link8, its hand and fingers beyond. A step of the longest valid segment moves no point of
// any shape's mesh (its vertices) more than the displacement bound.
TEST(JointStateSpace, TheReachCoversTheGeometryBelowTheTip) {
  RobotDescription d;
  d.urdf = std::string(CYCLIK_ROBOTS_DIR) + "/mbm_panda/panda.urdf";
  d.srdf = std::string(CYCLIK_ROBOTS_DIR) + "/mbm_panda/panda.srdf";
  d.group = "panda_arm";
  const LoadedRobot robot = loadRobot(d);
  const CollisionModel& model = *robot.model;
  const KinematicModel& km = model.kinematics();
  EXPECT_EQ(km.tipFrame(), "panda_link8");
  EXPECT_GT(robotReach(model), km.length() + 0.1);  // the hand and the fingers
  auto space = std::make_shared<JointStateSpace>(km);
  space->setReach(robotReach(model));
  space->setMaxDisplacement(0.01);
  space->setup();
  const double segment = space->getLongestValidSegmentLength();
  Rng rng(11);
  KinematicData a(km), b(km);
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    const VectorXd q = randomConfiguration(km, rng);
    VectorXd dq(q.size());
    for (int i = 0; i < dq.size(); ++i) dq[i] = uniformReal(rng, -1.0, 1.0);
    const VectorXd q2 = q + dq.normalized() * segment;
    forwardKinematics(km, a, q);
    forwardKinematics(km, b, q2);
    for (int s = 0; s < static_cast<int>(model.shapes().size()); ++s) {
      const auto& mesh = static_cast<const MeshGeometry&>(*model.shapes()[s].geometry);
      const Isometry3d X_a = shapePlacement(model, a, s), X_b = shapePlacement(model, b, s);
      for (int v = 0; v < mesh.num_vertices; v += 7) {
        worst = std::max(worst, (X_a * mesh.vertices[v] - X_b * mesh.vertices[v]).norm());
      }
    }
  }
  EXPECT_LE(worst, 0.01);
  EXPECT_GT(worst, 0.001);
}

TEST(StateValidityChecker, AgreesWithTheReferenceCheck) {
  const test::DemoProblem problem;
  auto space = std::make_shared<JointStateSpace>(problem.kinematics);
  auto si = std::make_shared<ompl::base::SpaceInformation>(space);
  auto checker = std::make_shared<StateValidityChecker>(si, problem.model, problem.world);
  test::ReferenceCheck reference = problem.reference();
  Rng rng(3);
  ompl::base::ScopedState<> s(space);
  int valid = 0, invalid = 0;
  for (int k = 0; k < 400; ++k) {
    const VectorXd q = randomConfiguration(problem.kinematics, rng);
    space->setConfiguration(s.get(), q);
    const bool expected = problem.independentlyValid(reference, q);
    ASSERT_EQ(checker->isValid(s.get()), expected) << q.transpose();
    (expected ? valid : invalid)++;
  }
  EXPECT_GT(valid, 20);
  EXPECT_GT(invalid, 20);
  // Outside the limits and not finite: invalid.
  VectorXd q = problem.start;
  q[1] = problem.kinematics.upperLimits()[1] + 0.01;
  space->setConfiguration(s.get(), q);
  EXPECT_FALSE(checker->isValid(s.get()));
  q = problem.start;
  q[2] = std::nan("");
  space->setConfiguration(s.get(), q);
  EXPECT_FALSE(checker->isValid(s.get()));
}

TEST(StateValidityChecker, MinimumClearance) {
  const test::DemoProblem problem;
  auto space = std::make_shared<JointStateSpace>(problem.kinematics);
  auto si = std::make_shared<ompl::base::SpaceInformation>(space);
  StateValidityChecker plain(si, problem.model, problem.world);
  ompl::base::ScopedState<> s(space);
  space->setConfiguration(s.get(), problem.start);
  const double c = plain.clearance(s.get());
  ASSERT_GT(c, 0.0);
  ASSERT_TRUE(std::isfinite(c));
  double reported = -1.0;
  EXPECT_TRUE(plain.isValid(s.get(), reported));
  EXPECT_DOUBLE_EQ(reported, c);
  ValidityOptions options;
  options.min_clearance = 0.5 * c;
  EXPECT_TRUE(StateValidityChecker(si, problem.model, problem.world, options).isValid(s.get()));
  options.min_clearance = 1.5 * c;
  EXPECT_FALSE(StateValidityChecker(si, problem.model, problem.world, options).isValid(s.get()));
  options.min_clearance = -1.0;
  EXPECT_THROW(StateValidityChecker(si, problem.model, problem.world, options),
               std::invalid_argument);
}

TEST(StateValidityChecker, RefusesOtherSpaces) {
  const test::DemoProblem problem;
  auto other = std::make_shared<ompl::base::RealVectorStateSpace>(6);
  other->setBounds(-1, 1);
  auto si = std::make_shared<ompl::base::SpaceInformation>(other);
  EXPECT_THROW(StateValidityChecker(si, problem.model, problem.world), std::invalid_argument);
}

// Several threads check at once (run under ThreadSanitizer in CI): the same answers as alone.
TEST(StateValidityChecker, ThreadsGiveTheSameAnswers) {
  const test::DemoProblem problem;
  auto space = std::make_shared<JointStateSpace>(problem.kinematics);
  auto si = std::make_shared<ompl::base::SpaceInformation>(space);
  auto checker = std::make_shared<StateValidityChecker>(si, problem.model, problem.world);
  Rng rng(11);
  std::vector<VectorXd> qs;
  std::vector<char> expected;
  ompl::base::ScopedState<> s(space);
  for (int k = 0; k < 300; ++k) {
    qs.push_back(randomConfiguration(problem.kinematics, rng));
    space->setConfiguration(s.get(), qs.back());
    expected.push_back(checker->isValid(s.get()) ? 1 : 0);
  }
  const long before = checker->checks();
  constexpr int kThreads = 4;
  std::vector<int> mismatches(kThreads, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      ompl::base::State* state = space->allocState();
      for (int round = 0; round < 2; ++round) {
        for (size_t k = 0; k < qs.size(); ++k) {
          const size_t i = (k + static_cast<size_t>(t) * 37) % qs.size();
          space->setConfiguration(state, qs[i]);
          if ((checker->isValid(state) ? 1 : 0) != expected[i]) ++mismatches[static_cast<size_t>(t)];
        }
      }
      space->freeState(state);
    });
  }
  for (std::thread& t : threads) t.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
  EXPECT_EQ(checker->checks() - before, kThreads * 2 * static_cast<long>(qs.size()));
}

// A constraint for the test below: the first joint held at 0.3 (a hyperplane of joint space).
class FirstJointFixed : public ompl::base::Constraint {
 public:
  explicit FirstJointFixed(unsigned n) : Constraint(n, 1) {}
  void function(const Eigen::Ref<const Eigen::VectorXd>& x,
                Eigen::Ref<Eigen::VectorXd> out) const override {
    out[0] = x[0] - 0.3;
  }
};

// The space serves as the ambient space of a constrained space; the checker unwraps its states.
TEST(StateValidityChecker, UnwrapsConstrainedStates) {
  const test::DemoProblem problem;
  auto space = std::make_shared<JointStateSpace>(problem.kinematics);
  auto constraint = std::make_shared<FirstJointFixed>(6);
  auto css = std::make_shared<ompl::base::ProjectedStateSpace>(space, constraint);
  auto csi = std::make_shared<ompl::base::ConstrainedSpaceInformation>(css);
  ASSERT_NO_THROW(css->setup());
  EXPECT_EQ(findJointStateSpace(*css), space.get());
  auto checker = std::make_shared<StateValidityChecker>(csi, problem.model, problem.world);
  auto plain_si = std::make_shared<ompl::base::SpaceInformation>(space);
  auto plain = std::make_shared<StateValidityChecker>(plain_si, problem.model, problem.world);
  Rng rng(5);
  ompl::base::ScopedState<> wrapped(css);
  ompl::base::ScopedState<> raw(space);
  int valid = 0;
  for (int k = 0; k < 100; ++k) {
    VectorXd q = randomConfiguration(problem.kinematics, rng);
    q[0] = 0.3;
    Eigen::Map<VectorXd>(jointValues(*css, wrapped.get()), 6) = q;
    space->setConfiguration(raw.get(), q);
    EXPECT_EQ(wrapped->as<ompl::base::ConstrainedStateSpace::StateType>()->operator[](0), 0.3);
    const bool v = checker->isValid(wrapped.get());
    EXPECT_EQ(v, plain->isValid(raw.get()));
    valid += v;
  }
  EXPECT_GT(valid, 0);
}

}  // namespace
}  // namespace cyclik::planners
