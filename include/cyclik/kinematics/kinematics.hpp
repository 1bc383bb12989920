#pragma once

#include <string>
#include <vector>

#include "cyclik/kinematics/kinematic_data.hpp"
#include "cyclik/kinematics/kinematic_model.hpp"
#include "cyclik/kinematics/types.hpp"

namespace cyclik {

/// Actuator values theta = multiplier * q[VAR] + offset for every actuator, into data.theta.
/// @throws std::invalid_argument if q.size() != model.nq() or data was made for another model
/// (ModelTag).
void computeActuatorValues(const KinematicModel& model, KinematicData& data,
                           const Eigen::Ref<const VectorXd>& q);

/// Forward kinematics of every actuator frame (data.X_BM) and of the tip (data.X_BE) at q.
/// @throws std::invalid_argument if q.size() != model.nq() or data was made for another model.
void forwardKinematics(const KinematicModel& model, KinematicData& data,
                       const Eigen::Ref<const VectorXd>& q);

/// X_BF: pose of frame `frame` (an index into model.frames()) in the base frame.
/// @pre forwardKinematics() was called on data.
Isometry3d framePlacement(const KinematicModel& model, const KinematicData& data, int frame);

/// The geometric Jacobian J_BF (6 x n, rows [omega; v], expressed in the base frame, v the
/// velocity of the origin of frame F) with respect to q in real units. The column of a coupled
/// variable is the sum over its actuators, each times its multiplier. Joints past the frame's
/// actuator contribute zero columns.
/// @pre forwardKinematics() was called on data.
/// @throws std::invalid_argument for a bad frame index, J of the wrong size or a Data of another
/// model.
void computeFrameJacobian(const KinematicModel& model, const KinematicData& data, int frame,
                          Eigen::Ref<Matrix6Xd> J);

/// computeFrameJacobian() of the tip frame into data.J.
void computeTipJacobian(const KinematicModel& model, KinematicData& data);

/// The scaled Jacobian of the paper's Eq. 3 from a geometric one: the linear rows times kappa,
/// column i times rho_i (the Jacobian with respect to the scaled variables q_i / rho_i).
void scaleJacobian(const KinematicModel& model, double kappa, Eigen::Ref<Matrix6Xd> J);

/// eaa(R): the equivalent angle axis (rotation vector) of R, |v| <= pi, accurate near 0 and
/// near pi (computed through the unit quaternion).
Vector3d rotationVector(const Matrix3d& R);

/// The paper's Eq. 4: Delta x = [eaa(R_G R_E^T); kappa (p_G - p_E)].
Vector6d poseError(const Isometry3d& X_BE, const Isometry3d& X_BG, double kappa = 1.0);

/// True if q is inside the limits of every bounded variable, within `tolerance`.
bool withinLimits(const KinematicModel& model, const Eigen::Ref<const VectorXd>& q,
                  double tolerance = 0.0);

/// How far a start or goal may lie outside a limit and still be moved onto it (rad or m):
/// 1e-4, forty times the rounding of the MotionBenchMaker files (which write +-pi for limits of
/// +-3.14159, 2.65e-6 beyond them). MoveIt moves starts up to 0.05 rad onto the bound
/// (FixStartStateBounds); cyclik moves only what is rounding, and names anything further out.
inline constexpr double kLimitTolerance = 1e-4;

/// A value moved onto the limit it was beyond (by at most the tolerance).
struct LimitAdjustment {
  int variable = 0;    ///< index into KinematicModel::variables()
  double value = 0.0;  ///< as given
  double bound = 0.0;  ///< the limit it is now at
};

/// Moves every value of q that lies at most `tolerance` beyond a limit of its variable onto that
/// limit, and returns what it moved (in variable order).
/// @throws std::invalid_argument naming `what`, the variable and its value for a value that is
/// NaN, infinite, or beyond a limit by more than `tolerance` (then also the limit and the
/// excess), and for q of the wrong size.
std::vector<LimitAdjustment> moveIntoLimits(const KinematicModel& model, Eigen::Ref<VectorXd> q,
                                            const std::string& what,
                                            double tolerance = kLimitTolerance);

/// "variable 'j' 3.1415953 moved onto its upper limit 3.14159 (2.65e-06 beyond)".
std::string describe(const KinematicModel& model, const LimitAdjustment& adjustment);

}  // namespace cyclik
