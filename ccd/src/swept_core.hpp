#pragma once
// Internal: a convex set that holds everything a rotating body occupies over the rest [t, 1]
// of its motion, whatever the angle turned — the certificate that settles a body spinning
// next to an obstacle, which conservative advancement would walk through turn by turn.
//
// Every motion is x(τ) = exp(τ[ω]) (x − c) + c + τ v (motion.hpp). With u = ω/|ω|, split a
// body point as x − c = a u + r, r ⊥ u: then x(τ) = c + τ v + a u + R(τ) r with R(τ) r ⊥ u and
// ‖R(τ) r‖ = ‖r‖ — the rotation keeps each point's coordinate a along the axis and its
// distance ‖r‖ to it. So for τ ∈ [t, 1] the point lies in
//     { c + τ v + s u + e : τ ∈ [t, 1], s ∈ [a_min, a_max], e ⊥ u, ‖e‖ ≤ η },
// [a_min, a_max] the body's extent along u and η its largest distance to the axis line (the
// DISP engine's η): a cylinder of radius η along u, swept along v (the same cylinder for a
// screw motion, v ∥ u). That set is convex, and inside the convex hull of the corners of a
// regular K-gon circumscribing the disc ‖e‖ ≤ η, placed at the four corners (τ, s) — the
// point set handed to GJK. Two such sets (or one and a static body's hull) that are apart
// prove that the bodies stay apart over [t, 1].
#include <cdist/ccd/body.hpp>
#include <cdist/ccd/motion.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "body_impl.hpp"
#include "hull_gap.hpp"

namespace cdist::ccd::detail {

/// The swept-set model of one body under one motion, computed once per query.
class SweptCore {
 public:
  /// Not usable (the certificate is off).
  SweptCore() = default;
  /// `usable` is false for a static body (use its hull instead) and for a motion without
  /// rotation (the loop's steps are already exact there).
  SweptCore(const Body& body, const Motion& motion) : motion_(motion) {
    const double angle = motion.angle();
    if (!(angle > 0)) return;
    axis_ = motion.axis();
    // In body coordinates (the body turns about this line, so it is the same line at every τ).
    const Pose& q0 = motion.start();
    const Mat3 Rt = q0.linear().transpose();
    const Vec3 c_body = Rt * (motion.center() - q0.translation()), u_body = Rt * axis_;
    radius_ = body.maxDistanceToLine(c_body, u_body);  // η of the points, plus the inflation radius
    const SupportPoints& points = body.impl().hull_points;
    a_max_ = u_body.dot(points.point(points.scan(u_body)) - c_body) + body.inflation();
    a_min_ = u_body.dot(points.point(points.scan(-u_body)) - c_body) - body.inflation();
    // An orthonormal pair across the axis.
    e1_ = (std::abs(axis_.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(axis_).normalized();
    e2_ = axis_.cross(e1_);
    usable_ = std::isfinite(radius_) && std::isfinite(a_min_) && std::isfinite(a_max_);
  }

  bool usable() const { return usable_; }
  /// An upper bound of the distance from the world point y to the swept set over [t, 1]: the
  /// least distance to the cylinder the body fills at five times τ of [t, 1] (its axis through
  /// c + τ v), each inside the swept set. Cheap, no GJK: a point of the obstacle this close
  /// means the certificate cannot hold, so the loop does not try it.
  double reachDistance(double t, const Vec3& y) const {
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= 4; ++k) {
      const double tau = t + 0.25 * k * (1.0 - t);
      const Vec3 w = y - (motion_.center() + tau * motion_.velocity());
      const double a = w.dot(axis_);
      const double axial = std::max({0.0, a - a_max_, a_min_ - a});
      const double radial = std::max(0.0, (w - a * axis_).norm() - radius_);
      best = std::min(best, std::sqrt(axial * axial + radial * radial));
    }
    return best;
  }

  /// The axis's positions over [t, 1] (world): the four points c + τ v + s u, τ ∈ {t, 1},
  /// s ∈ {a_min, a_max}. The swept set is their hull ⊕ the disc of radius η across u, so the
  /// direction from this parallelogram to an obstacle is the one in which the swept set
  /// comes closest to it (across u).
  void axisCorners(double t, SupportPoints& out) const {
    out.x.resize(4), out.y.resize(4), out.z.resize(4);
    out.offsets.clear(), out.neighbors.clear();
    int k = 0;
    for (double tau : {t, 1.0})
      for (double s : {a_min_, a_max_}) {
        const Vec3 p = axisPoint(tau, s);
        out.x[k] = p.x(), out.y[k] = p.y(), out.z[k] = p.z();
        ++k;
      }
  }

  /// Writes the corners of the swept set's polytope for [t, 1] (world) into `out`. With
  /// `toward` (a world direction, e.g. from axisCorners to the obstacle), the K-gon is turned
  /// so that that direction, across the axis, is the normal of one of its sides, where a
  /// circumscribed K-gon is exactly as far out as the disc: the polytope then reaches no
  /// closer to an obstacle on that side than the cylinder itself does (elsewhere it reaches
  /// up to 1/cos(π/K) − 1 ≈ 2 % of η beyond it). Any turn of the K-gon still holds the disc,
  /// so the certificate stays valid whatever `toward` is.
  void corners(double t, SupportPoints& out, const Vec3* toward = nullptr) const {
    const std::size_t n = 4 * kSides;
    out.x.resize(n), out.y.resize(n), out.z.resize(n);
    out.offsets.clear(), out.neighbors.clear();  // scanned
    const double reach = radius_ / std::cos(kPi / kSides);  // the K-gon's circumradius
    Vec3 f1 = e1_, f2 = e2_;
    const Polygon* unit = &polygon();
    if (toward) {
      const Vec3 across = *toward - toward->dot(axis_) * axis_;
      const double length = across.norm();
      // Not for a direction (nearly) along the axis: its part across is then mostly rounding,
      // and so would be the orthogonality of f1 to the axis, which the polytope needs in
      // order to hold the disc (a K-gon tilted by 2e-8 rad out of the disc's plane, 1e5 wide,
      // missed its rim by 2e-3 and proved a hit free). f1 is made orthogonal again.
      if (length > 1e-3 * toward->norm()) {
        f1 = across / length;
        f1 = (f1 - f1.dot(axis_) * axis_).normalized();
        f2 = axis_.cross(f1).normalized();
        unit = &polygon(true);  // corners at ±π/K about f1: f1 is a side's normal
      }
    }
    std::size_t k = 0;
    for (double tau : {t, 1.0})
      for (double s : {a_min_, a_max_}) {
        const Vec3 centre = axisPoint(tau, s);
        for (int side = 0; side < kSides; ++side) {
          const Vec3 p = centre + reach * (unit->cos[side] * f1 + unit->sin[side] * f2);
          out.x[k] = p.x(), out.y[k] = p.y(), out.z[k] = p.z();
          ++k;
        }
      }
  }

 private:
  // The point s along the axis at time τ: c + τ v + s u.
  Vec3 axisPoint(double tau, double s) const { return motion_.center() + tau * motion_.velocity() + s * axis_; }

  static constexpr double kPi = 3.14159265358979323846;
  static constexpr int kSides = 16;  // K: the K-gon's circumradius exceeds η by 1/cos(π/16) − 1 ≈ 2 %

  // The regular K-gon's corners on the unit circle (computed once): at angles 2πk/K, or, with
  // `half_turned`, at (2k + 1)π/K (then the direction at angle 0 is a side's normal).
  struct Polygon {
    double cos[kSides], sin[kSides];
  };
  static const Polygon& polygon(bool half_turned = false) {
    auto make = [](double offset) {
      Polygon q{};
      for (int side = 0; side < kSides; ++side) {
        const double angle = (2 * side + offset) * kPi / kSides;
        q.cos[side] = std::cos(angle), q.sin[side] = std::sin(angle);
      }
      return q;
    };
    static const Polygon plain = make(0.0), turned = make(1.0);
    return half_turned ? turned : plain;
  }

  Motion motion_;
  Vec3 axis_ = Vec3::Zero(), e1_ = Vec3::Zero(), e2_ = Vec3::Zero();
  double radius_ = 0, a_min_ = 0, a_max_ = 0;  // η (with the inflation), the extent along u
  bool usable_ = false;
};

}  // namespace cdist::ccd::detail
