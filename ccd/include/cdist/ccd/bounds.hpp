#pragma once
/// @file bounds.hpp
/// Motion bounds: how far any point of a body can get, during a sub-interval [t, t + Δ] of
/// its motion, from where it was at time t.
///
/// For the motion of motion.hpp (centre c(τ) = c + τ v, rotation exp(τ[ω]) about it) split
/// v into v∥ (along ω) and v⊥ (orthogonal to ω), and let η be the largest distance of the
/// body to the rotation axis, the line through c(τ) along ω. η does not change along the
/// motion (the body turns about that line and the line moves with it), so neither bound
/// depends on t, only on Δ. A point at distance r ≤ η from the axis moves, from t to t + σ,
/// by (R(σ) − I) r⊥ + σ v⊥ (orthogonal to ω) plus σ v∥ (along ω), hence
///
///   displacement bound (the paper's Eq. 5, for a screw and for a linear + angular motion):
///     λ(Δ) = sqrt( (2 sin(min(Δ|ω|, π) / 2) η + Δ |v⊥|)² + Δ² |v∥|² ),
///   trajectory-length bound (the prior art: the length of the farthest point's path):
///     μ(Δ) = Δ sqrt( (|ω| η + |v⊥|)² + |v∥|² ).
///
/// For a screw (v⊥ = 0) λ is exactly Eq. 5: sqrt(2(1 − cos Δθ) η² + Δ² d²) for Δθ ≤ π — the
/// exact maximum displacement — and sqrt(4η² + Δ²d²) beyond (several turns: a point is never
/// further than 2η from where it started on its circle). Both bounds are continuous and
/// non-decreasing in Δ, λ ≤ μ (2 sin(x/2) ≤ x), and both hold for max over σ ≤ Δ, so they
/// bound every point over the whole sub-interval, not only at its end.

#include <cdist/ccd/body.hpp>
#include <cdist/ccd/motion.hpp>

#include <cmath>
#include <string>

namespace cdist::ccd {

/// Which bound the conservative-advancement loop uses.
enum class BoundKind {
  Displacement,  ///< λ: the paper's Eq. 5 (cdist's bound)
  Trajectory,    ///< μ: trajectory length (the prior art), for comparison
};

/// "displacement" or "trajectory".
const char* toString(BoundKind kind) noexcept;
/// Parses "displacement" or "trajectory". @throws Error InvalidArgument naming both.
BoundKind parseBoundKind(const std::string& name);

/// The constants of one body's bounds under one motion (see the file comment).
struct MotionBound {
  double eta = 0.0;     ///< η: the largest distance of the body to the rotation axis
  double omega = 0.0;   ///< |ω|: radians per unit of τ
  double v_perp = 0.0;  ///< |v⊥|: speed of the centre across the axis
  double v_par = 0.0;   ///< |v∥|: speed of the centre along the axis

  /// λ(Δ): displacement bound over any sub-interval of length Δ ≥ 0.
  double displacement(double delta) const;
  /// μ(Δ): trajectory-length bound over any sub-interval of length Δ ≥ 0.
  double trajectory(double delta) const;
  /// How far any point of the body can be at time t + σ from where it was at time t (σ of
  /// either sign), at that one instant — not over the whole sub-interval: the rotation part
  /// is the chord 2 |sin(σ|ω|/2)| η of the angle actually turned, so it comes back to 0
  /// after every full turn (sqrt((2 |sin(σ|ω|/2)| η + |σ| |v⊥|)² + σ² |v∥|²) ≤ λ(|σ|)).
  /// With the bodies' distance d at time t, d − (this bound of A + that of B) is a lower
  /// bound of their distance at t + σ: one distance serves again a turn later.
  double displacementAt(double sigma) const { return displacementAt(sigma, chord(sigma)); }
  /// The same with chord(σ) = 2 |sin(σ|ω|/2)| already computed (it is shared by the bounds
  /// of one motion, e.g. unprojected and projected on a slab's direction), or a value above it.
  double displacementAt(double sigma, double chord_of_sigma) const {
    // The same three parts as in displacement(), at the one instant t + σ: the rotation part
    // is the chord of the angle σ|ω| itself, (R(σ) − I) r⊥, of length 2 |sin(σ|ω|/2)| r.
    const double s = std::abs(sigma);
    const double across = chord_of_sigma * eta + s * v_perp;
    if (v_par == 0) return across;  // (the square root would return it)
    const double along = s * v_par;
    return std::sqrt(across * across + along * along);
  }
  /// 2 |sin(σ|ω|/2)|: the chord of the unit circle for the angle turned in time σ.
  double chord(double sigma) const;
  /// λ or μ.
  double operator()(BoundKind kind, double delta) const {
    return kind == BoundKind::Displacement ? displacement(delta) : trajectory(delta);
  }
  /// The limit of λ(Δ) as Δ → ∞ when the centre does not move (2η), +∞ otherwise.
  double displacementLimit() const;
};

/// The bound constants of `body` moving by `motion`; η comes from the DISP engine
/// (Body::maxDistanceToLine: SSV tree over the hull, plus the inflation radius).
MotionBound motionBound(const Body& body, const Motion& motion);

/// The conservative-advancement step: the largest Δ ∈ [0, max_delta] with
/// a(kind, Δ) + b(kind, Δ) ≤ budget, for non-decreasing continuous a, b. The answer is
/// conservative: the returned Δ always satisfies the inequality as evaluated in floating point,
/// and it is within a relative 1e-10 of the largest such Δ (or max_delta itself). For λ the
/// search runs on a polynomial upper bound of the chord for turns of up to 1 radian per step,
/// so that the small steps near contact cost no trigonometry. Returns 0 when budget ≤ 0 or
/// a constant of a or b is NaN.
double maxStep(const MotionBound& a, const MotionBound& b, BoundKind kind, double budget, double max_delta);

}  // namespace cdist::ccd
