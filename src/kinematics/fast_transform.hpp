#pragma once

// Rigid-transform arithmetic for the hot paths (FK, CCD sweeps). Eigen's Isometry3d products
// work on 3 x 3 blocks of a 4 x 4 matrix, which GCC leaves as out-of-line calls; these helpers
// copy into fixed-size 3 x 3 and 3 x 1 objects, whose products Eigen unrolls.

#include <cmath>
#include <variant>

#include "cyclik/kinematics/joint.hpp"
#include "cyclik/kinematics/kinematic_model.hpp"
#include "cyclik/kinematics/types.hpp"

namespace cyclik::internal {

#if defined(__GNUC__)
#define CYCLIK_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define CYCLIK_ALWAYS_INLINE inline
#endif

/// C = A B.
CYCLIK_ALWAYS_INLINE void compose(const Isometry3d& A, const Isometry3d& B, Isometry3d& C) {
  const Matrix3d R_A = A.linear();
  const Matrix3d R_B = B.linear();
  const Vector3d p_A = A.translation();
  const Vector3d p_B = B.translation();
  Matrix3d R;
  R.noalias() = R_A * R_B;
  Vector3d p;
  p.noalias() = R_A * p_B;
  C.linear() = R;
  C.translation() = p + p_A;
}

/// A^-1 B.
CYCLIK_ALWAYS_INLINE void composeInverse(const Isometry3d& A, const Isometry3d& B, Isometry3d& C) {
  const Matrix3d R_At = A.linear().transpose();
  const Matrix3d R_B = B.linear();
  const Vector3d d = B.translation() - A.translation();
  Matrix3d R;
  R.noalias() = R_At * R_B;
  Vector3d p;
  p.noalias() = R_At * d;
  C.linear() = R;
  C.translation() = p;
}

/// The rotation about a unit axis by the angle of sine s and cosine c (Rodrigues).
CYCLIK_ALWAYS_INLINE Matrix3d axisRotation(const Vector3d& a, double s, double c) {
  const double t = 1.0 - c;
  Matrix3d R;
  R << t * a.x() * a.x() + c, t * a.x() * a.y() - s * a.z(), t * a.x() * a.z() + s * a.y(),
      t * a.x() * a.y() + s * a.z(), t * a.y() * a.y() + c, t * a.y() * a.z() - s * a.x(),
      t * a.x() * a.z() - s * a.y(), t * a.y() * a.z() + s * a.x(), t * a.z() * a.z() + c;
  return R;
}

/// R_PJ Rot(axis, theta). About a coordinate axis (as most URDF joints are) the product only
/// mixes two columns of R_PJ: 12 multiplications instead of Rodrigues and a 3 x 3 product.
CYCLIK_ALWAYS_INLINE Matrix3d rotateAbout(const Matrix3d& R_PJ, const Vector3d& a, double theta) {
  // Rot(e_k, theta) turns the columns u = e_(k+1), w = e_(k+2): u' = c u + s w, w' = c w - s u;
  // about -e_k, s changes sign (a is a unit axis, so a_k = +-1 exactly).
  const double sin_theta = std::sin(theta);  // one sincos call
  const double c = std::cos(theta);
  Matrix3d R;
  auto turn = [&](int k, int u, int w) {
    const double s = a[k] * sin_theta;
    R.col(k) = R_PJ.col(k);
    R.col(u) = c * R_PJ.col(u) + s * R_PJ.col(w);
    R.col(w) = c * R_PJ.col(w) - s * R_PJ.col(u);
  };
  if (a.y() == 0.0 && a.z() == 0.0) {
    turn(0, 1, 2);
  } else if (a.x() == 0.0 && a.z() == 0.0) {
    turn(1, 2, 0);
  } else if (a.x() == 0.0 && a.y() == 0.0) {
    turn(2, 0, 1);
  } else {
    R.noalias() = R_PJ * axisRotation(a, sin_theta, c);
  }
  return R;
}

/// f_j(theta) = X_PJ M(theta): the moving frame of an actuator in its parent's moving frame.
CYCLIK_ALWAYS_INLINE void actuatorTransform(const Actuator& a, double theta, Isometry3d& f) {
  if (const auto* r = std::get_if<RevoluteMotion>(&a.motion)) {
    const Matrix3d R_PJ = a.X_PJ.linear();
    f.linear() = rotateAbout(R_PJ, r->axis, theta);
    f.translation() = a.X_PJ.translation();
  } else if (const auto* p = std::get_if<PrismaticMotion>(&a.motion)) {
    f.linear() = a.X_PJ.linear();
    const Matrix3d R_PJ = a.X_PJ.linear();
    Vector3d d;
    d.noalias() = R_PJ * p->axis;
    f.translation() = a.X_PJ.translation() + theta * d;
  } else {
    compose(a.X_PJ, motionTransform(a.motion, theta), f);
  }
}

/// The actuator's unit twist at point p (base frame), for theta: w = R_BM S_w and
/// v = R_BM S_v + w x (p - p_BM). Revolute and prismatic joints skip the zero half of S.
CYCLIK_ALWAYS_INLINE void twistAt(const Actuator& a, const Isometry3d& X_BM, double theta,
                                  const Vector3d& p, Vector3d& w, Vector3d& v) {
  const Matrix3d R_BM = X_BM.linear();
  if (const auto* r = std::get_if<RevoluteMotion>(&a.motion)) {
    w.noalias() = R_BM * r->axis;
    v = w.cross(p - X_BM.translation());
  } else if (const auto* m = std::get_if<PrismaticMotion>(&a.motion)) {
    w.setZero();
    v.noalias() = R_BM * m->axis;
  } else {
    const Twist S = motionTwist(a.motion, theta);
    w.noalias() = R_BM * S.head<3>();
    v.noalias() = R_BM * S.tail<3>();
    v += w.cross(p - X_BM.translation());
  }
}

}  // namespace cyclik::internal
