// Motions of motion.hpp: x(τ) = exp(τ[ω]) (x − c) + c + τ v.
#include <cdist/ccd/motion.hpp>
#include <cdist/error.hpp>
#include <cdist/screw.hpp>

#include <cmath>
#include <string>

namespace cdist::ccd {

namespace {

constexpr double kTinyAngle = 1e-12;  // below: rounding noise of a rotation matrix
constexpr double kSmallAngle = 1e-6;  // below: the screw axis is too far to use

void requireFinite(const Vec3& v, const char* what) {
  if (!v.allFinite()) throw Error(ErrorCode::NonFiniteValue, std::string("motion ") + what + " is not finite");
}

void requireFiniteTime(double tau, const char* what) {
  if (!std::isfinite(tau)) throw Error(ErrorCode::NonFiniteValue, std::string(what) + ": the time is not finite");
}

void requireFinite(const Pose& q, const char* what) { requireFinitePose(q, (std::string("motion ") + what).c_str()); }

// |w| for any finite w: the plain norm, fast, where its squares stay in range (it overflows
// beyond ~1.3e154), Eigen's scaled stableNorm outside.
double rotationAngle(const Vec3& w) {
  const double n = w.norm();
  return n > 1e-150 && n < 1e150 ? n : w.stableNorm();
}

// exp([w]) for a rotation vector of any length (AngleAxis evaluates sin/cos of the full
// angle, so several turns are exact up to rounding of the angle itself).
Mat3 rotationOf(const Vec3& w) {
  const double angle = rotationAngle(w);
  if (!(angle > 0)) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

// Every pose of a motion on [0, 1] has a translation within |c| + |t0 − c| + |v| of the origin
// (c the centre, t0 the start's translation, v the displacement), and its world motion
// c + τv − R c one within 2|c| + |v|: finite inputs can still sum beyond double range (an axis
// point at 1e308 and a start at −1e308), and the poses would then hold infinities that a CCD
// query reads as a NaN distance margin.
void requireInRange(const Motion& m, const std::string& what) {
  const double reach = 2 * m.center().stableNorm() + (m.start().translation() - m.center()).stableNorm() +
                       m.velocity().stableNorm();
  if (!std::isfinite(reach) || !std::isfinite(m.angle()) || !m.start().matrix().allFinite())
    throw Error(ErrorCode::NonFiniteValue, what + ": the motion's poses are beyond floating-point range");
}

}  // namespace

const char* toString(MotionKind kind) noexcept {
  switch (kind) {
    case MotionKind::Static: return "static";
    case MotionKind::Screw: return "screw";
    case MotionKind::LinearAngular: return "linear_angular";
  }
  return "unknown";
}

double Motion::angle() const { return rotationAngle(angular_velocity_); }
Vec3 Motion::axis() const { return unitVector(angular_velocity_); }

Motion Motion::stationary(const Pose& start) {
  requireFinite(start, "start pose");
  Motion m;
  m.start_ = start;
  m.center_ = start.translation();
  return m;
}

Motion Motion::screw(const Pose& start, const Vec3& axis_point, const Vec3& axis_direction, double angle,
                     double translation) {
  requireFinite(start, "start pose");
  requireFinite(axis_point, "axis point");
  requireFinite(axis_direction, "axis direction");
  if (!std::isfinite(angle)) throw Error(ErrorCode::NonFiniteValue, "motion angle is not finite");
  if (!std::isfinite(translation)) throw Error(ErrorCode::NonFiniteValue, "motion translation is not finite");
  if (axis_direction.isZero(0.0)) throw Error(ErrorCode::InvalidArgument, "the screw axis direction is zero");
  const Vec3 u = unitVector(axis_direction);  // any finite length, subnormal components too
  Motion m;
  m.kind_ = MotionKind::Screw;
  m.start_ = start;
  m.center_ = axis_point;
  m.velocity_ = translation * u;
  m.angular_velocity_ = angle * u;
  requireInRange(m, "Motion::screw");
  return m;
}

Motion Motion::screwTo(const Pose& start, const Pose& end) {
  requireFinite(start, "start pose");
  requireFinite(end, "end pose");
  const Screw s = decomposeScrew(relativeMotion(start, end));
  Motion m;
  m.kind_ = MotionKind::Screw;
  m.start_ = start;
  m.center_ = start.translation();
  if (s.angle < kTinyAngle) {
    // No rotation beyond rounding noise of R1 R0ᵀ: the straight-line translation (which is
    // within 1e-12 of the end orientation).
    m.velocity_ = end.translation() - start.translation();
    requireInRange(m, "Motion::screwTo");
    return m;
  }
  if (s.angle < kSmallAngle) {
    // The screw axis is ~|t|/θ away, too far for (I − R) c to be computed without
    // cancellation: rotate about the body origin instead, and move it straight to its end
    // position. Same end pose; differs from the screw by O(θ |t|) in between.
    m.angular_velocity_ = s.angle * s.axis_direction;
    m.velocity_ = end.translation() - start.translation();
    requireInRange(m, "Motion::screwTo");
    return m;
  }
  // Centre on the axis, at the foot of the body origin: the axis is a fixed line, v ∥ ω.
  const Vec3 u = s.axis_direction;
  m.center_ = s.axis_point + u * u.dot(start.translation() - s.axis_point);
  m.velocity_ = s.translation * u;
  m.angular_velocity_ = s.angle * u;
  requireInRange(m, "Motion::screwTo");
  return m;
}

Motion Motion::linearAngular(const Pose& start, const Vec3& center, const Vec3& velocity,
                             const Vec3& angular_velocity) {
  requireFinite(start, "start pose");
  requireFinite(center, "center");
  requireFinite(velocity, "velocity");
  requireFinite(angular_velocity, "angular velocity");
  // Finite components whose length overflows (1.7e308 each): the angle would be infinite and
  // every pose NaN, which the loop read as free.
  if (!std::isfinite(velocity.stableNorm()))
    throw Error(ErrorCode::NonFiniteValue, "motion velocity is too large: its length overflows a double");
  if (!std::isfinite(rotationAngle(angular_velocity)))
    throw Error(ErrorCode::NonFiniteValue, "motion angular velocity is too large: its length overflows a double");
  Motion m;
  m.kind_ = MotionKind::LinearAngular;
  m.start_ = start;
  m.center_ = center;
  m.velocity_ = velocity;
  m.angular_velocity_ = angular_velocity;
  requireInRange(m, "Motion::linearAngular");
  return m;
}

Pose Motion::worldMotionAt(double tau) const {
  requireFiniteTime(tau, "Motion::worldMotionAt");
  Pose w = Pose::Identity();
  w.linear() = rotationOf(tau * angular_velocity_);
  w.translation() = center_ + tau * velocity_ - w.linear() * center_;
  return w;
}

Pose Motion::poseAt(double tau) const {
  requireFiniteTime(tau, "Motion::poseAt");
  // Without rotation: the start moved by τ v (a static body stays exactly where it is).
  if (angular_velocity_.isZero(0.0)) {
    Pose q = start_;
    q.translation() += tau * velocity_;
    return q;
  }
  // The translation as exp(τ[ω]) (t₀ − c) + c + τ v rather than through worldMotionAt: the
  // rotation's rounding (about |τω| ulps) then scales with the body's distance from its
  // centre, not with the distance of both from the origin (PairDistance::motionMargin relies
  // on it).
  const Mat3 r = rotationOf(tau * angular_velocity_);
  Pose q = Pose::Identity();
  q.linear() = r * start_.linear();
  q.translation() = r * (start_.translation() - center_) + (center_ + tau * velocity_);
  return q;
}

Motion Motion::restricted(double t0, double t1) const {
  // Rotations about one axis commute, so from τ = t0 the motion is again a rotation by
  // (τ − t0) ω about the centre c + t0 v, which moves on with velocity v.
  requireFiniteTime(t0, "Motion::restricted: t0");
  requireFiniteTime(t1, "Motion::restricted: t1");
  const double span = t1 - t0;
  Motion m;
  m.kind_ = kind_;
  m.start_ = poseAt(t0);
  m.center_ = center_ + t0 * velocity_;
  m.velocity_ = span * velocity_;
  m.angular_velocity_ = span * angular_velocity_;
  // Far outside [0, 1] the products overflow; a CCD query would then have failed on a NaN
  // distance margin with a misleading message about its tolerance.
  if (!std::isfinite(span))
    throw Error(ErrorCode::NonFiniteValue, "Motion::restricted: t1 − t0 is beyond floating-point range");
  requireInRange(m, "Motion::restricted(" + std::to_string(t0) + ", " + std::to_string(t1) + ")");
  return m;
}

}  // namespace cdist::ccd
