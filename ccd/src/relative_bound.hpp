#pragma once
// The relative-motion bound: how far the bodies can move with respect to each other.
//
// The loop's bounds λ_A + λ_B (bounds.hpp) add up how far each body moves in the world. Two
// bodies that move together — a part on a carrier, a stack riding a platform, the two
// motions a rigid-body integrator gives bodies resting on each other — may move far in the
// world while their distance hardly changes, and the loop would creep along at steps of their
// gap's worth of both motions. What decides the distance is how B moves as seen from A.
//
// With the motion form of motion.hpp (centre c(τ) = c + τ v, rotation vector τ ω about it),
// a world point x of B at time τ moves, seen from A's frame, at the speed
//     ‖ẋ_B − ẋ_A(x)‖ = ‖(ω_B − ω_A) × (x − c_B(τ)) + g(τ)‖,
//     g(τ) = ω_A × (c_A(τ) − c_B(τ)) + (v_B − v_A)
// (ẋ_A(x) the velocity of A's body frame at x; A's rotation is an isometry, so distances in A's
// frame are world distances). The first term is at most ‖ω_B − ω_A‖ ρ_B, ρ_B the body's largest
// distance to its own motion centre (constant along the motion) or, when B does not rotate, to
// the line through c_B(τ) along ω_B − ω_A (constant too: B only translates), and g is affine in τ,
// so ‖g‖ is convex and over [t, 1] never above max(‖g(t)‖, ‖g(1)‖). Hence no point of B moves,
// relative to A, by more than
//     K(t) σ,   K(t) = ‖ω_B − ω_A‖ ρ_B + max(‖g(t)‖, ‖g(1)‖),
// over [t, t + σ] ⊂ [t, 1], and the bodies' distance drops by at most that much. The same
// holds in B's frame with the roles swapped; K is the smaller of the two.
//
// This is a trajectory-length bound of the relative motion: 0 for two bodies on the same
// motion (their distance is constant), small for nearly the same motion, and below the
// rotating body's own bound when a static body is small and near its rotation axis (seen from
// the rotating body, the static one turns about that axis at a small radius). For
// independent motions it is usually far above λ_A + λ_B (g carries ω_A times the lever arm
// c_A − c_B): the loop steps by whichever allows more, and when K(0) is not below the
// trajectory-length bounds μ_A + μ_B of a whole interval (so never below λ_A + λ_B) it is not
// used at all. In the static body's own frame it never is (K is then the moving body's speed
// about its centre, at least μ).
#include <cdist/ccd/body.hpp>
#include <cdist/ccd/bounds.hpp>
#include <cdist/ccd/motion.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cdist::ccd::detail {

class RelativeMotionBound {
 public:
  /// Not used (useful() is false).
  RelativeMotionBound() = default;
  /// The bound of A moving by `a` and B by `b` (their own bound constants bound_a, bound_b).
  RelativeMotionBound(const Body& body_a, const Motion& a, const MotionBound& bound_a, const Body& body_b,
                      const Motion& b, const MotionBound& bound_b) {
    const Vec3 spin = b.angularVelocity() - a.angularVelocity();
    const Vec3 dv = b.velocity() - a.velocity();
    // g in A's frame (B's points) and in B's frame (A's points), at τ = 0 and τ = 1.
    const Vec3 apart0 = a.center() - b.center(), apart1 = apart0 - dv;  // c_A(τ) − c_B(τ)
    frame_[0].g0 = a.angularVelocity().cross(apart0) + dv;
    frame_[0].g1 = a.angularVelocity().cross(apart1) + dv;
    frame_[1].g0 = b.angularVelocity().cross(-apart0) - dv;
    frame_[1].g1 = b.angularVelocity().cross(-apart1) - dv;
    // Rounding of these few products and sums, far above what they lose: a relative 1e-9 on
    // K and an absolute 1e-12 of the sizes involved.
    slack_ = 1e-12 * ((a.angle() + b.angle()) * (apart0.stableNorm() + dv.stableNorm() + 1.0) +
                      a.velocity().stableNorm() + b.velocity().stableNorm());
    const double whole_interval = bound_a.trajectory(1.0) + bound_b.trajectory(1.0);
    double best = std::numeric_limits<double>::infinity();
    for (const Frame& f : frame_) best = std::min(best, std::max(f.g0.norm(), f.g1.norm()));
    // Without the rotation term, K(0) is already too big: skip the point queries below.
    if (!(bound(best) < whole_interval)) return;
    const double spin_rate = spin.stableNorm();
    if (spin_rate > 0) {
      frame_[0].spin = spin_rate * reach(body_b, b, spin);
      frame_[1].spin = spin_rate * reach(body_a, a, spin);
    }
    useful_ = speedFrom(0.0) < whole_interval;
  }

  /// False when the bound can never allow a longer step than λ_A + λ_B.
  bool useful() const { return useful_; }

  /// K(t): an upper bound on how fast either body moves relative to the other over [t, 1].
  double speedFrom(double t) const {
    double k = std::numeric_limits<double>::infinity();
    for (const Frame& f : frame_)
      k = std::min(k, f.spin + std::max((f.g0 + t * (f.g1 - f.g0)).norm(), f.g1.norm()));
    return bound(k);
  }

  /// The largest step from t, up to `remaining`, over which the bodies' distance drops by at
  /// most `budget` (0 when budget ≤ 0).
  double step(double t, double budget, double remaining) const {
    if (!(budget > 0)) return 0.0;
    const double k = speedFrom(t);
    // k·remaining ≤ budget: the rest of the interval (also for k = 0, two static bodies).
    if (k * remaining <= budget) return remaining;
    // Rounded down so that k·step ≤ budget holds as evaluated.
    return std::min(remaining, budget / k * (1.0 - 1e-15));
  }

 private:
  struct Frame {
    Vec3 g0 = Vec3::Zero(), g1 = Vec3::Zero();
    double spin = 0.0;  // ‖ω_B − ω_A‖ ρ of the other body
  };
  double bound(double k) const { return k * (1.0 + 1e-9) + slack_; }

  // ρ: a bound on ‖(ω_B − ω_A) × (x − c(τ))‖ / ‖ω_B − ω_A‖ over the body's points x that holds
  // all along the motion — the body's largest distance to the line through its centre along
  // the spin difference when the body does not rotate (that line then moves with the body),
  // else to the centre itself (the DISP engine's farthest point, body coordinates).
  static double reach(const Body& body, const Motion& m, const Vec3& spin) {
    const Pose to_body = m.start().inverse(Eigen::Isometry);
    const Vec3 centre = to_body * m.center();
    if (m.angularVelocity().isZero(0.0)) return body.maxDistanceToLine(centre, to_body.linear() * spin.stableNormalized());
    return body.maxDistanceToLine(centre, Vec3::Zero());
  }

  Frame frame_[2];
  double slack_ = 0.0;
  bool useful_ = false;
};

}  // namespace cdist::ccd::detail
