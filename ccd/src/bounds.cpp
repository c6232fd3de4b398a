// Motion bounds λ (Eq. 5, facts 5 and 7) and μ (fact 6), and the step inversion.
#include <cdist/ccd/bounds.hpp>
#include <cdist/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "chord_bound.hpp"

namespace cdist::ccd {

namespace {
constexpr double kPi = 3.14159265358979323846;

// The chord 2 sin(min(x, π)/2) of the angle x ≥ 0, from above, and its derivative in x
// (added to *slope, scaled by `scale`, when slope is given): for x ≤ 1 the polynomial of
// chord_bound.hpp, so that the step inversion of small steps, the usual ones near contact,
// needs no sine or cosine; beyond, the chord itself.
inline double chordFromAbove(double x, double* slope, double scale) {
  if (x <= 1.0) {
    if (slope) *slope += scale * detail::chordPolynomialSlope(x);
    return detail::chordPolynomial(x);
  }
  if (x >= kPi) return 2.0;  // (no slope: the capped chord is constant)
  const double half = 0.5 * x;
  if (slope) *slope += scale * std::cos(half);
  return 2.0 * std::sin(half);
}

// Λ ≥ λ of one body over Δ (displacement() with chordFromAbove), adding dΛ/dΔ to *slope when
// given and the body does not move along its axis (the only case the Newton steps use).
inline double upperDisplacement(const MotionBound& m, double delta, double* slope) {
  double chord = 0.0;
  if (m.eta > 0) chord = chordFromAbove(delta * m.omega, slope, m.omega * m.eta);
  if (slope) *slope += m.v_perp;
  return m.displacementAt(delta, chord);
}
}  // namespace

const char* toString(BoundKind kind) noexcept {
  return kind == BoundKind::Displacement ? "displacement" : "trajectory";
}

BoundKind parseBoundKind(const std::string& name) {
  if (name == "displacement") return BoundKind::Displacement;
  if (name == "trajectory") return BoundKind::Trajectory;
  throw Error(ErrorCode::InvalidArgument, "unknown bound '" + name + "' (expected displacement or trajectory)");
}

double MotionBound::displacement(double delta) const {
  // Eq. 5 / fact 7: the rotation part of a point's displacement is (R(Δ) − I) r⊥, of length
  // 2 sin(Δ|ω|/2) r ≤ 2 sin(min(Δ|ω|, π)/2) η (and never more than 2η, for any number of turns);
  // it and Δ v⊥ are orthogonal to ω, Δ v∥ is along it.
  const double angle = delta * omega;
  // (No sine for a body that does not turn, or a point on the axis: the term is 0 then; nor
  // for an angle of half a turn or more, where the chord is 2.)
  return displacementAt(delta, !(eta > 0) ? 0.0 : angle >= kPi ? 2.0 : 2.0 * std::sin(0.5 * angle));
}

double MotionBound::chord(double sigma) const { return eta > 0 ? 2.0 * std::abs(std::sin(0.5 * sigma * omega)) : 0.0; }

double MotionBound::trajectory(double delta) const {
  // Fact 6: a point's speed is ‖ω × r + v⊥ + v∥‖ ≤ sqrt((|ω| η + |v⊥|)² + |v∥|²), constant.
  const double across = omega * eta + v_perp;
  // hypot (slower) only where the squares would overflow: huge rates.
  const double speed = across < 1e150 && v_par < 1e150 ? std::sqrt(across * across + v_par * v_par) : std::hypot(across, v_par);
  return delta * speed;
}

double MotionBound::displacementLimit() const {
  if (v_perp > 0 || v_par > 0) return std::numeric_limits<double>::infinity();
  return 2.0 * eta;
}

MotionBound motionBound(const Body& body, const Motion& motion) {
  MotionBound bound;
  const Vec3& v = motion.velocity();
  // Norms without overflow: an angle beyond ~1.3e154 made ω.norm() infinite, u = ω / ∞ = 0,
  // and η of a zero direction 0: a body that turns wildly was bounded as if it did not turn.
  bound.omega = motion.angle();
  if (!(bound.omega > 0)) {
    bound.v_par = v.stableNorm();  // a pure translation: every point moves by τ v
    return bound;
  }
  // (ω / |ω| is not of unit length for subnormal ω: the split of v came out 21 % short, and
  // a step went through a wall.)
  const Vec3 u = motion.axis();
  const double along = u.dot(v);
  bound.v_par = std::abs(along);
  bound.v_perp = (v - along * u).stableNorm();
  // η is invariant along the motion: measure it at τ = 0, in body coordinates.
  const Pose& q0 = motion.start();
  const Vec3 point = q0.inverse() * motion.center();
  const Vec3 direction = q0.linear().transpose() * u;
  bound.eta = body.maxDistanceToLine(point, direction);
  return bound;
}

double maxStep(const MotionBound& a, const MotionBound& b, BoundKind kind, double budget, double max_delta) {
  if (!(budget > 0) || !(max_delta > 0)) return 0.0;
  // A NaN constant fails every comparison below, which then took the whole max_delta.
  auto hasNaN = [](const MotionBound& m) { return std::isnan(m.eta + m.omega + m.v_perp + m.v_par); };
  if (hasNaN(a) || hasNaN(b)) return 0.0;
  // A valid lower end: λ ≤ μ and μ is linear, so Δ = budget / μ'(·) satisfies the inequality
  // for both bounds (re-checked in floating point below).
  const double rate = a.trajectory(1.0) + b.trajectory(1.0);
  if (kind == BoundKind::Trajectory) {
    auto mu = [&](double d) { return a.trajectory(d) + b.trajectory(d); };
    if (mu(max_delta) <= budget) return max_delta;
    double lo = rate > 0 ? std::min(max_delta, budget / rate) : max_delta;
    // Only rounding can make this run: back off by a few ulps first, faster if that is not enough.
    for (double shrink = 1e-15; lo > 0 && mu(lo) > budget; shrink = std::min(0.5, 4 * shrink)) lo *= 1 - shrink;
    return lo;  // μ is linear: budget / rate is its root
  }
  // λ: the root is searched on Λ ≥ λ (chordFromAbove), which needs no trigonometry for the
  // usual small steps, against a target 1e-14 below the budget. The floating-point values of
  // λ and Λ are within a few ulps of their exact values, so Λ(Δ) ≤ target as evaluated proves
  // λ(Δ) ≤ budget as evaluated (the contract in bounds.hpp) without evaluating λ; the step
  // is shorter than the root of λ by at most the gap of Λ (2.5e-11), the 1e-14 and the
  // search's own 1e-12.
  const double target = budget * (1.0 - 1e-14);
  auto upper = [&](double d, double* slope) { return upperDisplacement(a, d, slope) + upperDisplacement(b, d, slope); };
  if (upper(max_delta, nullptr) <= target) return max_delta;
  double lo = rate > 0 ? std::min(max_delta, target / rate) : max_delta;  // Λ ≤ μ as well
  double slope = 0.0;
  double f_of_lo = upper(lo, &slope);
  for (double shrink = 1e-15; lo > 0 && f_of_lo > target; shrink = std::min(0.5, 4 * shrink)) {
    lo *= 1 - shrink;
    slope = 0.0;
    f_of_lo = upper(lo, &slope);
  }
  double hi = max_delta;
  if (a.v_par == 0 && b.v_par == 0) {
    // Then Λ_A + Λ_B = Σ η chord(min(Δ|ω|, π)) + Δ (|v⊥_A| + |v⊥_B|) is concave in Δ (each
    // term is, and where it passes from the polynomial to the sine it only drops), so its
    // tangent lies above it: Newton's iterates from a feasible lo stay feasible and increase
    // to the root, quadratically. Each but the last is re-checked in floating point; one
    // that rounding makes infeasible becomes the upper end of the bracket refined below.
    for (int i = 0; i < 50; ++i) {
      const double rest = target - f_of_lo;
      if (!(rest > 1e-15 * target) || !(slope > 0)) return lo;
      const double next = std::min(max_delta, lo + rest / slope);
      if (!(next > lo)) return lo;
      // Converged? For angles x ≤ 1 Newton's error after this iterate is below
      // (x²/8)·(increment/next)² of it (the chord's curvature over its slope is tan(x/2)/2 ≤
      // 0.55 x/2), so one iterate from the trajectory root usually suffices: its increment
      // is about x²/24 of the step. The iterate itself is then returned without evaluating
      // Λ there: by concavity Λ(next) ≤ Λ(lo) + slope · (next − lo) = target, up to the
      // rounding of those few operations (a few ulps), which the 1e-14 covers.
      const double x = next * std::max(a.omega, b.omega), increment = (next - lo) / next;
      if (x <= 1.0 ? 0.1375 * x * x * increment * increment <= 1e-12 : increment <= 1e-13) return next;
      double slope_next = 0.0;
      const double f_of_next = upper(next, &slope_next);
      if (f_of_next > target) {
        hi = next;
        break;
      }
      lo = next, f_of_lo = f_of_next, slope = slope_next;
    }
  }
  double f_lo = f_of_lo - target, f_hi = upper(hi, nullptr) - target;  // f_lo ≤ 0 < f_hi
  // Illinois (a safeguarded regula falsi) on the monotone envelope, bisection as fallback.
  int side = 0;
  for (int i = 0; i < 100 && hi - lo > 1e-12 * hi; ++i) {
    double x = lo - f_lo * (hi - lo) / (f_hi - f_lo);
    if (!(x > lo && x < hi) || i % 8 == 7) x = 0.5 * (lo + hi);
    const double fx = upper(x, nullptr) - target;
    if (fx <= 0) {
      lo = x, f_lo = fx;
      if (side == -1) f_hi *= 0.5;
      side = -1;
    } else {
      hi = x, f_hi = fx;
      if (side == 1) f_lo *= 0.5;
      side = 1;
    }
  }
  return lo;  // Λ(lo) ≤ target was evaluated for every value lo takes
}

}  // namespace cdist::ccd
