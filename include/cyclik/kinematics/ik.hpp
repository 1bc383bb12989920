#pragma once

/// Production IK, the call to make: solveIk(). A CCD phase (N-CCD by default, any of the paper's
/// five methods) brings the tip near the goal, a damped least-squares (Levenberg-Marquardt) phase
/// that keeps to the limits converges to tight tolerances, and random restarts continue inside a
/// time budget and an attempt cap. The paper (Sect. 1, 6) cites CCD followed by a fast local method
/// as faster than either alone. One attempt of one of the paper's methods alone is
/// solveIkWithMethod() (ik_methods.hpp).
///
/// The paper: A. L. Olsen and H. G. Petersen, "Inverse kinematics by numerical and analytical
/// cyclic coordinate descent", Robotica 29(4), 619-626, 2011.

#include <chrono>
#include <cstdint>
#include <vector>

#include "cyclik/kinematics/ik_methods.hpp"
#include "cyclik/kinematics/kinematic_data.hpp"
#include "cyclik/kinematics/kinematic_model.hpp"
#include "cyclik/kinematics/random.hpp"

namespace cyclik {

/// Which solution solveIk() returns.
enum class IkPreference {
  kFirst,           ///< the first that reaches the goal (fastest)
  kNearestToStart,  ///< the nearest to q_start found within the budget (continuity on a path)
};

/// Options of solveIk(); the defaults suit planning (1e-5 and 5 ms, as TRAC-IK's).
struct IkOptions {
  /// The solve succeeds when the position and the orientation error of IkResult (the norms of
  /// the two parts of goalFrameError(), free axes left out) are within these, as for
  /// IkMethodOptions. Infinity leaves that part unchecked.
  double position_tolerance = 1e-5;     ///< m
  double orientation_tolerance = 1e-5;  ///< rad
  /// s; the budget of one solve. Infinity, or any value beyond what the clock can count
  /// (~9.2e9 s), means no time limit: the attempt cap alone ends the solve.
  double timeout = 0.005;
  int max_attempts = 0;  ///< cap on attempts (starts); 0: the time budget alone
  /// Seed of the random restarts: the same seed, the same attempts.
  std::uint64_t rng_seed = 0;
  IkPreference preference = IkPreference::kFirst;

  /// CCD phase: the method, its sigma, and at most this many sweeps; it hands over to the local
  /// phase once within `handover` ([orientation (rad), position (m)]).
  IkMethod ccd_method = IkMethod::kNccd;
  double sigma = 0.15;
  int ccd_sweeps = 3;
  Eigen::Vector2d handover = Eigen::Vector2d(0.2, 0.02);
  /// Local phase: at most this many damped least-squares iterations per attempt.
  int local_iterations = 30;

  /// solveIkMany(): solutions closer than this (max-norm in joint space, continuous joints
  /// modulo 2 pi) count as the same.
  double min_solution_distance = 1e-3;
};

/// Per-thread scratch of solveIk(), sized once for a model: after it exists, a solve allocates
/// nothing.
class IkWorkspace {
 public:
  explicit IkWorkspace(const KinematicModel& model);

  /// The model the workspace was made for.
  const ModelTag& madeFor() const { return made_for_; }

 private:
  friend struct SolverInternals;
  ModelTag made_for_;
  IkMethodWorkspace ik_;
  KinematicData trial_;  ///< the local phase's trial state, swapped with the caller's on success
  IkResult ccd_;
  VectorXd q_, q_trial_, dq_, best_q_, start_;
  Matrix6Xd J_;
  Eigen::VectorXi held_;  ///< the local phase's active set: variables held at a limit
  Rng rng_;
};

/// Solves for the tip to reach `target` from `q_start` (the first attempt's start; later attempts
/// start at random configurations drawn from options.rng_seed), never leaving the limits, with
/// continuous joints normalized to [-pi, pi). Without success it returns the configuration of
/// least error it found, with status kTimeLimit or kAttemptLimit. Either way `data` holds the
/// forward kinematics of result.q (its errors are measured there). Deterministic for a given
/// options.rng_seed when the attempt cap, not the clock, ends the solve.
/// @throws std::invalid_argument for a q_start of the wrong size or not finite, a target
/// validateTarget() refuses, non-positive tolerances or timeout (NaN included), no time limit
/// (see IkOptions::timeout) with no attempt cap, a CCD method that does not apply to the
/// model, or a data or workspace made for another model (ModelTag).
void solveIk(const KinematicModel& model, KinematicData& data, IkWorkspace& workspace,
             const IkTarget& target, const Eigen::Ref<const VectorXd>& q_start,
             const IkOptions& options, IkResult& result);

IkResult solveIk(const KinematicModel& model, KinematicData& data, IkWorkspace& workspace,
                 const IkTarget& target, const Eigen::Ref<const VectorXd>& q_start,
                 const IkOptions& options = {});

/// Up to `max_solutions` distinct solutions found within the budget, in the order found (the
/// first from the attempt from q_start if that succeeds). Returns how many; `solutions` is
/// resized.
int solveIkMany(const KinematicModel& model, KinematicData& data, IkWorkspace& workspace,
                const IkTarget& target, const Eigen::Ref<const VectorXd>& q_start,
                const IkOptions& options, int max_solutions, std::vector<VectorXd>& solutions);

/// The end of a budget of `seconds` from `start`; time_point::max(), no deadline, for a budget
/// beyond what the clock can represent from `start` (infinity included), where converting it
/// to the clock's integer ticks would overflow. @pre seconds > 0.
std::chrono::steady_clock::time_point deadlineAfter(std::chrono::steady_clock::time_point start,
                                                    double seconds);

/// Checks the budget of a solve: a positive timeout, a non-negative attempt cap, and at least
/// one of the two bounded (an infinite or huge timeout with max_attempts = 0 would never end
/// the solve of an unreachable goal). `what` names the solve in the message.
/// @throws std::invalid_argument otherwise.
void validateBudget(const IkOptions& options, const std::string& what);

/// Joint-space distance (max-norm; continuous joints modulo 2 pi).
double configurationDistance(const KinematicModel& model, const Eigen::Ref<const VectorXd>& a,
                             const Eigen::Ref<const VectorXd>& b);

}  // namespace cyclik
