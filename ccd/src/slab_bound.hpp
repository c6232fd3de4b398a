#pragma once
// Motion bounds projected on a direction: how much a separating slab can shrink.
//
// If min over A of d·x − max over B of d·x = g for a unit d (from B towards A), then over
// [t, t + Δ] every point of A moves by (R(σ) − I) r⊥ + σ v_A (σ ≤ Δ; r⊥ its offset from A's
// rotation axis, ‖r⊥‖ ≤ η_A), whose component along d is at least
//     σ d·v_A − 2 sin(min(σ|ω_A|, π)/2) η_A ‖P_A d‖,
// P_A the projection on the plane orthogonal to ω_A ((R − I) r⊥ lies in that plane). With
// the same for B (sign reversed), the slab gap at t + σ is at least
//     g − max(0, σ d·(v_B − v_A)) − 2 sin(·) η_A ‖P_A d‖ − 2 sin(·) η_B ‖P_B d‖
// (each term bounded by its largest value over σ ≤ Δ, so this holds over the whole step).
// That loss is exactly the displacement bound λ of MotionBounds with η scaled by ‖P d‖ and
// the closing speed max(0, d·(v_B − v_A)) as the only velocity (given to A), so the loop's
// step inversion (maxStep) applies unchanged; the trajectory form μ of the same constants is
// the projected trajectory-length bound. By Cauchy–Schwarz the projected bounds never
// exceed the unprojected ones, so a slab step is at least as long as the plain step.
#include <cdist/ccd/bounds.hpp>
#include <cdist/ccd/motion.hpp>

#include <algorithm>
#include <cmath>

namespace cdist::ccd::detail {

/// One body's motion data the projection needs: the unit rotation axis (zero if the motion
/// does not rotate) and the centre's velocity.
struct SlabMotion {
  MotionBound bound;
  Vec3 axis = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  SlabMotion(const MotionBound& b, const Motion& m) : bound(b), axis(m.axis()), velocity(m.velocity()) {}
};

/// The projected bounds of A and B for the unit slab direction d (from B towards A).
/// ‖P d‖ is ‖d × axis‖, accurate to a few ulps of 1 for any angle (sqrt(1 − (d·axis)²) loses
/// up to 1.5e-8 near d ∥ axis, which under-counted the rotation of a body far from a nearly
/// parallel axis); rounding of d and of the products is covered by a relative 1e-12 and an
/// absolute 1e-14 increase.
inline void slabBounds(const SlabMotion& a, const SlabMotion& b, const Vec3& d, MotionBound& pa, MotionBound& pb) {
  constexpr double kUp = 1.0 + 1e-12;
  auto across = [&](const Vec3& axis) {
    if (!(axis.squaredNorm() > 0)) return 0.0;  // no rotation: η is 0 anyway
    return std::min(1.0, d.cross(axis).norm() * kUp + 1e-14);
  };
  pa = a.bound;
  pb = b.bound;
  pa.eta = a.bound.eta * across(a.axis);
  pb.eta = b.bound.eta * across(b.axis);
  const Vec3 rel = b.velocity - a.velocity;
  pa.v_perp = std::max(0.0, d.dot(rel)) * kUp + 1e-16 * rel.norm();
  pa.v_par = pb.v_perp = pb.v_par = 0.0;
}

}  // namespace cdist::ccd::detail
