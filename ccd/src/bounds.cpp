// Motion bounds λ (Eq. 5, facts 5 and 7) and μ (fact 6), and the step inversion.
#include <cdist/ccd/bounds.hpp>
#include <cdist/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cdist::ccd {

namespace {
constexpr double kPi = 3.14159265358979323846;

// λ of one body over Δ, given the sine of half its capped angle: displacement()'s formula, in
// one place, so that the step inversion (which computes the sine with its cosine) evaluates
// exactly the bound the loop relies on.
double displacementWithSine(const MotionBound& m, double delta, double sine_of_half_angle) {
  const double across = 2.0 * sine_of_half_angle * m.eta + delta * m.v_perp;
  const double along = delta * m.v_par;
  return std::sqrt(across * across + along * along);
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
  const double angle = std::min(delta * omega, kPi);
  // (No sine for a body that does not turn, or a point on the axis: the term is 0 then.)
  return displacementWithSine(*this, delta, eta > 0 ? std::sin(0.5 * angle) : 0.0);
}

double MotionBound::chord(double sigma) const { return eta > 0 ? 2.0 * std::abs(std::sin(0.5 * sigma * omega)) : 0.0; }

double MotionBound::displacementAt(double sigma, double chord_of_sigma) const {
  // The same three parts as in displacement(), at the one instant t + σ: the rotation part is
  // the chord of the angle σ|ω| itself, (R(σ) − I) r⊥, of length 2 |sin(σ|ω|/2)| r.
  const double s = std::abs(sigma);
  const double across = chord_of_sigma * eta + s * v_perp;
  const double along = s * v_par;
  return std::sqrt(across * across + along * along);
}

double MotionBound::trajectory(double delta) const {
  // Fact 6: a point's speed is ‖ω × r + v⊥ + v∥‖ ≤ sqrt((|ω| η + |v⊥|)² + |v∥|²), constant.
  const double across = omega * eta + v_perp;
  return delta * std::sqrt(across * across + v_par * v_par);
}

double MotionBound::displacementLimit() const {
  if (v_perp > 0 || v_par > 0) return std::numeric_limits<double>::infinity();
  return 2.0 * eta;
}

MotionBound motionBound(const Body& body, const Motion& motion) {
  MotionBound bound;
  const Vec3& w = motion.angularVelocity();
  const Vec3& v = motion.velocity();
  bound.omega = w.norm();
  if (!(bound.omega > 0)) {
    bound.v_par = v.norm();  // a pure translation: every point moves by τ v
    return bound;
  }
  const Vec3 u = w / bound.omega;
  const double along = u.dot(v);
  bound.v_par = std::abs(along);
  bound.v_perp = (v - along * u).norm();
  // η is invariant along the motion: measure it at τ = 0, in body coordinates.
  const Pose& q0 = motion.start();
  const Vec3 point = q0.inverse() * motion.center();
  const Vec3 direction = q0.linear().transpose() * u;
  bound.eta = body.maxDistanceToLine(point, direction);
  return bound;
}

double maxStep(const MotionBound& a, const MotionBound& b, BoundKind kind, double budget, double max_delta) {
  if (!(budget > 0) || !(max_delta > 0)) return 0.0;
  auto f = [&](double d) { return a(kind, d) + b(kind, d); };
  if (f(max_delta) <= budget) return max_delta;
  // A valid lower end: λ ≤ μ and μ is linear, so Δ = budget / μ'(·) satisfies the inequality
  // for both bounds (re-checked in floating point below).
  const double rate = a.trajectory(1.0) + b.trajectory(1.0);
  double lo = rate > 0 ? std::min(max_delta, budget / rate) : max_delta;
  double f_of_lo = f(lo);
  // Only rounding can make this run: back off by a few ulps first, faster if that is not enough.
  for (double shrink = 1e-15; lo > 0 && f_of_lo > budget; shrink = std::min(0.5, 4 * shrink)) {
    lo *= 1 - shrink;
    f_of_lo = f(lo);
  }
  if (kind == BoundKind::Trajectory) return lo;  // μ is linear: budget / rate is its root
  double hi = max_delta;
  if (a.v_par == 0 && b.v_par == 0) {
    // Then λ_A + λ_B = Σ 2 sin(min(Δ|ω|, π)/2) η + Δ (|v⊥_A| + |v⊥_B|) is concave in Δ (each
    // term is), so its tangent lies above it: Newton's iterates from a feasible lo stay
    // feasible and increase to the root, quadratically. Each is re-checked in floating point;
    // one that rounding makes infeasible becomes the upper end of the bracket refined below.
    // The trigonometry is most of the cost: each iterate's value and slope come from one
    // sine and cosine of the same angle per body, and carry over to the next iteration.
    auto slopeFromCosine = [](const MotionBound& m, double d, double cosine_of_half_angle) {
      return (d * m.omega < kPi ? m.omega * m.eta * cosine_of_half_angle : 0.0) + m.v_perp;
    };
    auto valueAndSlope = [&](double d, double& slope) {
      double value = 0.0;
      slope = 0.0;
      for (const MotionBound* m : {&a, &b}) {
        if (!(m->eta > 0)) {  // no rotation term (as in displacement())
          value += displacementWithSine(*m, d, 0.0);
          slope += m->v_perp;
          continue;
        }
        const double half = 0.5 * std::min(d * m->omega, kPi);
        const double sine = std::sin(half), cosine = std::cos(half);
        value += displacementWithSine(*m, d, sine);
        slope += slopeFromCosine(*m, d, cosine);
      }
      return value;
    };
    auto slopeAt = [&](const MotionBound& m, double d) {
      return m.eta > 0 ? slopeFromCosine(m, d, std::cos(0.5 * std::min(d * m.omega, kPi))) : m.v_perp;
    };
    double g = slopeAt(a, lo) + slopeAt(b, lo);
    for (int i = 0; i < 50; ++i) {
      const double rest = budget - f_of_lo;
      if (!(rest > 1e-15 * budget) || !(g > 0)) return lo;
      const double next = std::min(max_delta, lo + rest / g);
      if (!(next > lo)) return lo;
      double g_next = 0.0;
      const double f_of_next = valueAndSlope(next, g_next);
      if (f_of_next > budget) {
        hi = next;
        break;
      }
      if (next - lo <= 1e-13 * next) return next;
      lo = next, f_of_lo = f_of_next, g = g_next;
    }
  }
  double f_lo = f(lo) - budget, f_hi = f(hi) - budget;  // f_lo ≤ 0 < f_hi
  // Illinois (a safeguarded regula falsi) on the monotone envelope, bisection as fallback.
  int side = 0;
  for (int i = 0; i < 100 && hi - lo > 1e-12 * hi; ++i) {
    double x = lo - f_lo * (hi - lo) / (f_hi - f_lo);
    if (!(x > lo && x < hi) || i % 8 == 7) x = 0.5 * (lo + hi);
    const double fx = f(x) - budget;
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
  return lo;  // f(lo) ≤ budget was evaluated for every value lo takes
}

}  // namespace cdist::ccd
