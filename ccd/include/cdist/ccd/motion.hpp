#pragma once
/// @file motion.hpp
/// Rigid motions of one body over the time interval τ ∈ [0, 1].
///
/// Every motion of cdist::ccd is one form: a world point c (the centre) moves linearly,
/// c(τ) = c + τ v, and the body rotates about the moving centre by the rotation vector τ ω
/// (world frame, right-hand rule, |ω| of ANY size: several turns per interval are allowed).
/// A world point x of the body at τ = 0 is at
///
///     x(τ) = exp(τ[ω]) (x − c) + c + τ v.
///
/// - a screw motion (Chasles: every rigid motion is one) is the special case v ∥ ω with c on the screw axis:
///   the axis is then a fixed line of the world;
/// - a linear + angular motion (what a rigid-body integrator produces) is the general
///   case (v need not be parallel to ω; the axis of rotation then moves with c);
/// - a static body has v = ω = 0.
///
/// The restriction of a motion to a sub-interval [t0, t1], reparametrised to [0, 1], is again
/// a motion of this form (exactly: rotations about one axis commute), which is what the
/// conservative-advancement loop and the bounds rely on.

#include <cdist/pose.hpp>

namespace cdist::ccd {

/// What a motion was built as (the form above is the same for all three).
enum class MotionKind {
  Static,         ///< v = ω = 0
  Screw,          ///< rotation about a world-fixed line and translation along it
  LinearAngular,  ///< centre moving linearly, constant angular velocity about it
};

/// The name used in scene files: "static", "screw", "linear_angular".
const char* toString(MotionKind kind) noexcept;

/// A rigid motion of a body over τ ∈ [0, 1] (see the file comment). Immutable value type.
class Motion {
 public:
  /// A body that stays at the identity pose.
  Motion() = default;

  /// Range: every constructor (and restricted()) refuses a motion whose poses or world
  /// motions could leave the double range, i.e. where 2|c| + |t0 − c| + |v| overflows (c the
  /// centre, t0 the start's translation, v the displacement over [0, 1]). Such a motion, e.g.
  /// about an axis through a point 1e308 away, is refused even where its poses would stay
  /// finite: a CCD query could not honour any tolerance there.
  ///
  /// A body that stays at `start`.
  static Motion stationary(const Pose& start);

  /// The screw motion of FORMATS.md: over [0, 1] the body rotates by τ·angle about the
  /// world-fixed line through `axis_point` along `axis_direction` (right-hand rule) and
  /// translates by τ·translation along that direction.
  /// @param[in] start           the body's pose at τ = 0
  /// @param[in] axis_point      any point of the axis (world)
  /// @param[in] axis_direction  the axis direction (world; normalised here)
  /// @param[in] angle           θ in radians, any real number (negative: the other sense)
  /// @param[in] translation     d, signed, along axis_direction
  /// @throws Error NonFiniteValue (a NaN/infinite number, or a motion beyond the double range:
  ///         see "Range" below) or InvalidArgument (zero axis).
  static Motion screw(const Pose& start, const Vec3& axis_point, const Vec3& axis_direction, double angle,
                      double translation);

  /// The screw motion with angle ≤ π (Chasles, decomposeScrew) that takes the body from
  /// `start` to `end`, with its centre on the screw axis. For a pure translation it is the
  /// straight-line translation; for an angle below 1e-6 rad (the axis ~|t|/θ away, out of
  /// reach of floating point) it rotates about the body origin while that moves straight to
  /// its end: the same end pose, within O(θ|t|) of the screw in between.
  /// @throws Error NonFiniteValue (also beyond the double range: see "Range" below).
  static Motion screwTo(const Pose& start, const Pose& end);

  /// The linear + angular motion of FORMATS.md: the world point `center` moves to
  /// center + τ·velocity and the body rotates about that moving point by τ·angular_velocity.
  /// @throws Error NonFiniteValue (also beyond the double range: see "Range" below).
  static Motion linearAngular(const Pose& start, const Vec3& center, const Vec3& velocity,
                              const Vec3& angular_velocity);

  /// The body's pose (body to world) at time τ (any finite τ; [0, 1] is the motion's
  /// interval). Far outside [0, 1] the pose can overflow to non-finite values.
  /// @throws Error NonFiniteValue for a NaN or infinite τ.
  Pose poseAt(double tau) const;

  /// The relative world motion from τ = 0 to τ: poseAt(τ) = worldMotionAt(τ) * start().
  /// @throws Error NonFiniteValue for a NaN or infinite τ.
  Pose worldMotionAt(double tau) const;

  /// The same motion over [t0, t1], reparametrised to [0, 1]: restricted(t0, t1).poseAt(s) ==
  /// poseAt(t0 + s (t1 − t0)). t1 < t0 is allowed (the motion run backwards).
  /// @throws Error NonFiniteValue if t0 or t1 is not finite, or the restricted motion (its
  /// start pose, centre, velocity or rotation) is beyond floating-point range.
  Motion restricted(double t0, double t1) const;

  /// How it was built.
  MotionKind kind() const { return kind_; }
  /// The pose at τ = 0.
  const Pose& start() const { return start_; }
  /// The centre c at τ = 0 (world). For a screw, a point of the axis.
  const Vec3& center() const { return center_; }
  /// v: the centre's displacement over the whole interval (world).
  const Vec3& velocity() const { return velocity_; }
  /// ω: the rotation vector over the whole interval (world); |ω| is the total angle.
  const Vec3& angularVelocity() const { return angular_velocity_; }
  /// |ω|: the total angle turned over the interval, radians, ≥ 0 (finite for every finite ω:
  /// computed without overflow).
  double angle() const;
  /// ω / |ω|, the unit rotation axis (world), or zero if the motion does not rotate: of unit
  /// length to rounding for every finite ω, subnormal components included (where ω / angle()
  /// is not: |ω| of (5e-324, 5e-324, 5e-324) rounds to 1e-323, and that quotient is 0.87 long).
  Vec3 axis() const;
  /// True if the body does not move (v = ω = 0).
  bool isStatic() const { return velocity_.isZero(0.0) && angular_velocity_.isZero(0.0); }

 private:
  MotionKind kind_ = MotionKind::Static;
  Pose start_ = Pose::Identity();
  Vec3 center_ = Vec3::Zero();
  Vec3 velocity_ = Vec3::Zero();
  Vec3 angular_velocity_ = Vec3::Zero();
};

}  // namespace cdist::ccd
