// Screw (Chasles) decomposition, paper §3 Eq. 2.
#include <cdist/error.hpp>
#include <cdist/screw.hpp>

#include <cmath>

namespace cdist {

Screw decomposeScrew(const Pose& motion) {
  requireFinitePose(motion, "the motion to decompose");  // NaN would read as no rotation
  Screw screw;
  const Vec3 t = motion.translation();
  // Eigen's matrix-to-quaternion conversion (Shepperd's method) is accurate at every angle,
  // including θ = π where the scalar part vanishes.
  Eigen::Quaterniond q(Mat3(motion.linear()));
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();  // sin(θ/2)
  if (!(s > 0)) {
    // Pure translation (or identity): the axis is any line along t; pick the one through 0.
    const double n = t.stableNorm();  // no underflow for translations below 1e-154
    screw.axis_direction = n > 0 ? Vec3(t / n) : Vec3::UnitZ();
    screw.axis_point.setZero();
    screw.angle = 0.0;
    screw.translation = n;
    return screw;
  }
  const Vec3 w = q.vec() / s;
  screw.axis_direction = w;
  screw.angle = 2.0 * std::atan2(s, q.w());
  screw.translation = w.dot(t);
  const Vec3 t_perp = t - screw.translation * w;
  // The axis point a ⊥ ω solves (I − R) a = t⊥: a = (t⊥ + cot(θ/2) ω × t⊥) / 2.
  const double cot_half = q.w() / s;
  screw.axis_point = 0.5 * (t_perp + cot_half * w.cross(t_perp));
  return screw;
}

Pose screwToPose(const Screw& screw) {
  if (!screw.axis_point.allFinite() || !screw.axis_direction.allFinite() || !std::isfinite(screw.angle) ||
      !std::isfinite(screw.translation))
    throw Error(ErrorCode::NonFiniteValue, "the screw holds a NaN or infinite number");
  // A zero direction gave a pose with a zero rotation matrix.
  if (screw.axis_direction.isZero(0.0)) throw Error(ErrorCode::InvalidArgument, "the screw's axis direction is zero");
  Pose pose = Pose::Identity();
  const Vec3 w = unitVector(screw.axis_direction);
  pose.linear() = Eigen::AngleAxisd(screw.angle, w).toRotationMatrix();
  pose.translation() = (Mat3::Identity() - pose.linear()) * screw.axis_point + screw.translation * w;
  return pose;
}

}  // namespace cdist
