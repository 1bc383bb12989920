#include "cyclik/kinematics/kinematics.hpp"

#include "cyclik/kinematics/format.hpp"

#include "fast_transform.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cyclik::abi_check {
const char CYCLIK_EIGEN_HEAP = 0;  // the allocator of this library's Eigen (types.hpp)
}  // namespace cyclik::abi_check

namespace cyclik {
namespace {

void checkSize(const KinematicModel& model, Eigen::Index size, const char* what) {
  if (size != model.nq()) {
    throw std::invalid_argument(std::string(what) + " has size " + std::to_string(size) +
                                ", model '" + model.name() + "' has " + std::to_string(model.nq()) +
                                " variables");
  }
}

/// atan(x) for x >= 0, to within 2 ulp (Cephes' rational approximation with its range
/// reduction): a quarter of the cost of std::atan2 on the hot path of every error evaluation.
double atanNonNegative(double x) {
  constexpr double kP0 = -8.750608600031904122785e-1, kP1 = -1.615753718733365076637e1,
                   kP2 = -7.500855792314704667340e1, kP3 = -1.228866684490136173410e2,
                   kP4 = -6.485021904942025371773e1;
  constexpr double kQ0 = 2.485846490142306297962e1, kQ1 = 1.650270098316988542046e2,
                   kQ2 = 4.328810604912902668951e2, kQ3 = 4.853903996359136964868e2,
                   kQ4 = 1.945506571482613964425e2;
  constexpr double kTan3PiOver8 = 2.41421356237309504880;
  constexpr double kMoreBits = 6.123233995736765886130e-17;  // pi/2 - double(pi/2)
  constexpr double kPiOver2 = kPi / 2, kPiOver4 = kPi / 4;
  double y = 0.0, extra = 0.0;
  if (x > kTan3PiOver8) {
    y = kPiOver2;
    extra = kMoreBits;
    x = -1.0 / x;
  } else if (x > 0.66) {
    y = kPiOver4;
    extra = 0.5 * kMoreBits;
    x = (x - 1.0) / (x + 1.0);
  }
  const double z = x * x;
  const double p = (((kP0 * z + kP1) * z + kP2) * z + kP3) * z + kP4;
  const double q = ((((z + kQ0) * z + kQ1) * z + kQ2) * z + kQ3) * z + kQ4;
  return y + (x * z * p / q + extra) + x;
}

/// atan2(s, c) for s > 0.
double angleOf(double s, double c) {
  return c > 0.0 ? atanNonNegative(s / c) : kPi / 2 + atanNonNegative(-c / s);
}

}  // namespace

KinematicData::KinematicData(const KinematicModel& model)
    : made_for(model),
      theta(VectorXd::Zero(model.numActuators())),
      X_BM(static_cast<size_t>(model.numActuators()), Isometry3d::Identity()),
      J(Matrix6Xd::Zero(6, model.nq())) {}

void computeActuatorValues(const KinematicModel& model, KinematicData& data,
                           const Eigen::Ref<const VectorXd>& q) {
  data.made_for.check(model, "KinematicData");
  checkSize(model, q.size(), "q");
  const auto& actuators = model.actuators();
  for (size_t j = 0; j < actuators.size(); ++j) {
    const Actuator& a = actuators[j];
    data.theta[static_cast<Eigen::Index>(j)] = a.multiplier * q[a.variable] + a.offset;
  }
}

void forwardKinematics(const KinematicModel& model, KinematicData& data,
                       const Eigen::Ref<const VectorXd>& q) {
  computeActuatorValues(model, data, q);
  const auto& actuators = model.actuators();
  Isometry3d f;
  for (size_t j = 0; j < actuators.size(); ++j) {
    const Isometry3d* X_BP = j == 0 ? nullptr : &data.X_BM[j - 1];
    internal::actuatorTransform(actuators[j], data.theta[static_cast<Eigen::Index>(j)],
                                X_BP ? f : data.X_BM[j]);
    if (X_BP) internal::compose(*X_BP, f, data.X_BM[j]);
  }
  internal::compose(data.X_BM.back(), model.X_ME(), data.X_BE);
}

Isometry3d framePlacement(const KinematicModel& model, const KinematicData& data, int frame) {
  data.made_for.check(model, "KinematicData");
  const Frame& f = model.frames().at(static_cast<size_t>(frame));
  if (f.actuator < 0) return f.X_MF;
  return data.X_BM[static_cast<size_t>(f.actuator)] * f.X_MF;
}

void computeFrameJacobian(const KinematicModel& model, const KinematicData& data, int frame,
                          Eigen::Ref<Matrix6Xd> J) {
  data.made_for.check(model, "KinematicData");
  if (frame < 0 || frame >= static_cast<int>(model.frames().size())) {
    throw std::invalid_argument("frame index " + std::to_string(frame) + " is out of range");
  }
  checkSize(model, J.cols(), "the Jacobian");
  J.setZero();
  const int last = model.frames()[static_cast<size_t>(frame)].actuator;
  const Vector3d p_BF = framePlacement(model, data, frame).translation();
  for (int j = 0; j <= last; ++j) {
    const Actuator& a = model.actuators()[static_cast<size_t>(j)];
    Vector3d w, v;
    internal::twistAt(a, data.X_BM[static_cast<size_t>(j)], data.theta[j], p_BF, w, v);
    J.col(a.variable).head<3>() += a.multiplier * w;
    J.col(a.variable).tail<3>() += a.multiplier * v;
  }
}

void computeTipJacobian(const KinematicModel& model, KinematicData& data) {
  computeFrameJacobian(model, data, model.tipFrameIndex(), data.J);
}

void scaleJacobian(const KinematicModel& model, double kappa, Eigen::Ref<Matrix6Xd> J) {
  checkSize(model, J.cols(), "the Jacobian");
  J.bottomRows<3>() *= kappa;
  for (Eigen::Index i = 0; i < J.cols(); ++i) J.col(i) *= model.rho()[i];
}

Vector3d rotationVector(const Matrix3d& R) {
  // Away from pi, from the skew-symmetric part: v = sin(angle) axis; near pi, where that part
  // vanishes, through the unit quaternion (Eigen's conversion is robust there).
  const double c = 0.5 * (R.trace() - 1.0);
  if (c > -0.9) {
    const Vector3d v(0.5 * (R(2, 1) - R(1, 2)), 0.5 * (R(0, 2) - R(2, 0)),
                     0.5 * (R(1, 0) - R(0, 1)));
    const double s = v.norm();
    if (s < 1e-9) return v;  // angle / sin(angle) -> 1
    return (angleOf(s, c) / s) * v;
  }
  Eigen::Quaterniond q(R);
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double n = q.vec().norm();
  if (n < 1e-9) return (2.0 / q.w()) * q.vec();  // angle / n -> 2 / w as n -> 0
  return (2.0 * std::atan2(n, q.w()) / n) * q.vec();
}

Vector6d poseError(const Isometry3d& X_BE, const Isometry3d& X_BG, double kappa) {
  Vector6d dx;
  const Matrix3d R_BG = X_BG.linear();  // fixed-size copies: the product is unrolled
  const Matrix3d R_BE = X_BE.linear();
  Matrix3d R;
  R.noalias() = R_BG * R_BE.transpose();
  dx.head<3>() = rotationVector(R);
  dx.tail<3>() = kappa * (X_BG.translation() - X_BE.translation());
  return dx;
}

bool withinLimits(const KinematicModel& model, const Eigen::Ref<const VectorXd>& q,
                  double tolerance) {
  checkSize(model, q.size(), "q");
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (!std::isfinite(q[i])) return false;
    if (q[i] < model.lowerLimits()[i] - tolerance || q[i] > model.upperLimits()[i] + tolerance) {
      return false;
    }
  }
  return true;
}

std::vector<LimitAdjustment> moveIntoLimits(const KinematicModel& model, Eigen::Ref<VectorXd> q,
                                            const std::string& what, double tolerance) {
  if (q.size() != model.nq()) {
    throw std::invalid_argument(what + " has " + std::to_string(q.size()) + " values, the model " +
                                std::to_string(model.nq()));
  }
  std::vector<LimitAdjustment> moved;
  for (int i = 0; i < model.nq(); ++i) {
    const std::string name = "variable '" + model.variable(i).name + "'";
    if (std::isnan(q[i])) throw std::invalid_argument(what + ": " + name + " is NaN");
    if (!std::isfinite(q[i])) {
      throw std::invalid_argument(what + ": " + name + " is " + formatNumber(q[i]));
    }
    const double lower = model.lowerLimits()[i], upper = model.upperLimits()[i];
    const bool below = q[i] < lower;
    if (!below && !(q[i] > upper)) continue;
    const double bound = below ? lower : upper;
    const double excess = std::abs(q[i] - bound);
    if (!(excess <= tolerance)) {
      throw std::invalid_argument(what + ": " + name + " = " + formatNumber(q[i]) + " is " +
                                  (below ? "below its lower" : "above its upper") + " limit " +
                                  formatNumber(bound) + " by " + formatNumber(excess) +
                                  " (values up to " + formatNumber(tolerance) +
                                  " beyond a limit are moved onto it)");
    }
    moved.push_back({i, q[i], bound});
    q[i] = bound;
  }
  return moved;
}

std::string describe(const KinematicModel& model, const LimitAdjustment& adjustment) {
  const Variable& v = model.variable(adjustment.variable);
  const bool upper = adjustment.bound == model.upperLimits()[adjustment.variable];
  return "variable '" + v.name + "' " + formatNumber(adjustment.value) + " moved onto its " +
         (upper ? "upper" : "lower") + " limit " + formatNumber(adjustment.bound) + " (" +
         formatNumber(std::abs(adjustment.value - adjustment.bound)) + " beyond)";
}

}  // namespace cyclik
