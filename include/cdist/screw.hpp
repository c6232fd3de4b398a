#pragma once
/// @file screw.hpp
/// The screw (Chasles) decomposition of a rigid motion: every rigid motion of space is a
/// rotation by an angle θ about a line followed by a translation d along that line (paper §3,
/// Eq. 2). The decomposition is the geometric heart of DISP: a point at distance r from the
/// axis moves by sqrt(2(1 − cos θ) r² + d²).

#include <cdist/pose.hpp>

namespace cdist {

/// A screw motion: rotation by `angle` (right-hand rule about `axis_direction`) about the
/// line through `axis_point` along `axis_direction`, then translation by `translation`
/// along `axis_direction`.
struct Screw {
  Vec3 axis_point = Vec3::Zero();          ///< the point of the axis closest to the origin
  Vec3 axis_direction = Vec3::UnitZ();     ///< unit vector
  double angle = 0.0;                      ///< θ ∈ [0, π] from decomposeScrew
  double translation = 0.0;                ///< d = axis_direction · t
};

/// Decomposes a rigid motion (acting on world points, e.g. relativeMotion(q0, q1)) into its
/// screw. Returns θ ∈ [0, π]. For a pure translation (θ = 0) the axis is the line through the
/// origin along the translation; for the identity the axis is the z axis through the origin.
/// Numerically stable near θ = 0 (the axis point is then far away, exactly as the geometry
/// says) and at θ = π (the direction is taken from the rotation matrix, not the quaternion's
/// vanishing scalar part).
/// At the ends of the double range the result can overflow although the motion is finite:
/// the axis point when ‖t⊥‖ cot(θ/2) / 2 exceeds ~1.8e308 (a translation of 1e307 with a
/// rotation of 1e-9), the translation when ‖t‖ does (components beyond ~1e308); check
/// `allFinite()` before using them there.
/// @throws Error (NonFiniteValue) if the motion holds a NaN or infinite number.
Screw decomposeScrew(const Pose& motion);

/// Rebuilds the rigid motion of a screw (any angle, several turns allowed; the direction
/// need not be unit).
/// @throws Error (NonFiniteValue) if the screw holds a NaN or infinite number,
///         (InvalidArgument) if its direction is zero.
Pose screwToPose(const Screw& screw);

}  // namespace cdist
