#include <cdist/error.hpp>
#include <cdist/pose.hpp>

#include <cmath>
#include <string>

namespace cdist {

void requireFinitePose(const Pose& q, const char* what) {
  if (!q.matrix().topRows<3>().allFinite()) throw Error(ErrorCode::NonFiniteValue, std::string(what) + " is not finite");
}

Pose makePose(const Vec3& translation, double qw, double qx, double qy, double qz) {
  if (!translation.allFinite())
    throw Error(ErrorCode::NonFiniteValue, "pose translation is not finite");
  if (!std::isfinite(qw) || !std::isfinite(qx) || !std::isfinite(qy) || !std::isfinite(qz))
    throw Error(ErrorCode::NonFiniteValue, "pose quaternion is not finite");
  Eigen::Quaterniond q(qw, qx, qy, qz);
  // unitVector: the plain norm squares the components, so 1e160 overflowed (the quaternion
  // became the identity) and 1e-160 underflowed; even the scaled stableNorm overflows at
  // 1e308 and rounds subnormal components off the unit sphere.
  if (q.coeffs().isZero(0.0)) throw Error(ErrorCode::InvalidArgument, "pose quaternion is zero");
  q.coeffs() = unitVector(q.coeffs());
  Pose pose = Pose::Identity();
  pose.linear() = q.toRotationMatrix();
  pose.translation() = translation;
  return pose;
}

Pose makePose(const double v[7]) { return makePose(Vec3(v[0], v[1], v[2]), v[3], v[4], v[5], v[6]); }

Pose relativeMotion(const Pose& q0, const Pose& q1) {
  Pose motion = Pose::Identity();
  motion.linear() = q1.linear() * q0.linear().transpose();
  motion.translation() = q1.translation() - motion.linear() * q0.translation();
  return motion;
}

}  // namespace cdist
