#pragma once
// Internal to cdist::robot_ccd: the conservative-advancement loop of one unit (robot_ccd.hpp,
// "Method"), a template over the exact distance so that the tests can reach every branch.
#include <cdist/ccd/robot_ccd.hpp>
#include <cdist/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "body_impl.hpp"  // ccd/src: hull vertices of the bodies
#include "distance.hpp"   // ccd/src: pointToBody
#include "hull_gap.hpp"   // ccd/src: the hulls' certified slab bound (GJK-chosen direction)
#include "impl.hpp"
#include "warm_start.hpp"  // ccd/src: CcdWarmStart in and out

namespace cdist::ccd::detail::robot_loop {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
// A slab bound steps alone when it is at least this share of a real distance (tuned on
// bench/robot: a turn on it costs a few µs, an exact distance tens).
inline constexpr double kSlabShare = 0.2;

/// The closest pair seen so far (for the result's witness points).
struct Witness {
  double distance = kInf;
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();
  Vec3 centre_a = Vec3::Zero(), centre_b = Vec3::Zero();  // fallback direction of the normal
  int link = -1, other = -1, obstacle = -1;
};

/// What one loop ends with.
struct LoopEnd {
  CcdStatus status = CcdStatus::Free;  // Free: no event before the loop's end time
  double time = 1.0;                   // the event's time (contact, or last safe time)
  Witness contact;                     // Contact / InitialContact: the pair within δ
};

/// The work counters of a query (RobotCcdResult's).
struct Counters {
  int iterations = 0, distance_calls = 0, ball_checks = 0, slab_checks = 0, cover_checks = 0;
};

/// A unit's bounding balls at one turn: the gap between them, less the pair's rounding margin
/// (of its placement and of the joint values that placed it: `value_rounding`, from
/// JointSegmentBound::pairValueRounding), and their centres (base frame).
struct BallGap {
  double gap;
  Vec3 centre_a, centre_b;
  double margin;  ///< the rounding margin subtracted
};

inline BallGap ballGap(const RobotCcd::Impl::Unit& unit, const Pose& qa, const Pose& qb, double value_rounding) {
  const Body& a = unit.checker.a();
  const Body& b = unit.checker.b();
  const double margin = unit.checker.distanceMargin(qa, qb) + value_rounding;
  const Vec3 ca = qa * a.boundingCenter(), cb = qb * b.boundingCenter();
  const double radii = a.boundingRadius() + b.boundingRadius();
  return {(cb - ca).norm() - radii - margin, ca, cb, margin};
}

/// Balls whose gap exceeds how far the pair can move over all the rest (`need`, a
/// pairBound) by δ/2 keep the pair apart up to the loop's end.
inline bool ballsSettle(const BallGap& balls, double need, double delta) { return balls.gap - 0.5 * delta > need; }

/// Runs the conservative-advancement loop of one unit (one element of a link against one
/// obstacle or one element of another link) from t = 0 up to `end` (≤ 1, the earliest event
/// found so far: a pair safe until then can stop there). Each turn takes the cheapest lower
/// bound on the distance that serves: the bounding balls when they settle the pair for all
/// the rest, the hulls' separating slab when it exceeds δ and is at least kSlabShare of a
/// real distance, otherwise `exact(qa, qb, check_containment)` — the pair's distance with a
/// certified lower bound (the query passes unit.distance; the tests also pass a distance
/// whose lower bound is loose, to reach the "cannot step" path).
/// `warm` (optional, in/out): where the hull level's searches start, and where they ended
/// (the unit's state from the workspace's previous query, CcdWarmStart).
template <class ExactDistance>
LoopEnd advance(const RobotCcd& ccd, const RobotCcd::Impl::Unit& unit, const double* q0, const double* q1,
                robot::JointSegmentBound& bound, const RobotCcdOptions& options, double end, Counters& count,
                Witness& closest, const ExactDistance& exact_distance, CcdWarmStart* warm = nullptr) {
  const double delta = options.tolerance;
  const CcdChecker& checker = unit.checker;
  const Body& body_a = checker.a();
  const Body& body_b = checker.b();
  const Pose& origin_a = ccd.linkShapes(unit.link)[unit.element].origin;
  LoopEnd out;
  out.contact.link = unit.link;
  out.contact.other = unit.other;
  out.contact.obstacle = unit.other >= 0 ? -1 : unit.target;
  const Body::Impl& impl_a = body_a.impl();
  const Body::Impl& impl_b = body_b.impl();
  std::uint32_t hint_a = 0, hint_b = 0;  // support vertices of the previous turn
  detail::GjkSimplex simplex;            // GJK's simplex of the previous turn
  if (warm) detail::loadWarmStart(*warm, impl_a.hull_points, impl_b.hull_points, hint_a, hint_b, simplex);
  // Whichever way the loop ends, the state it ended with goes back to `warm`.
  struct SaveOnExit {
    CcdWarmStart* warm;
    const std::uint32_t &a, &b;
    const detail::GjkSimplex& simplex;
    ~SaveOnExit() {
      if (warm) detail::saveWarmStart(a, b, simplex, *warm);
    }
  } save_on_exit{warm, hint_a, hint_b, simplex};
  bool have_witness = false;
  Vec3 witness_a = Vec3::Zero(), witness_b = Vec3::Zero();  // last closest points, body coordinates
  Vec3 gjk_start = Vec3::Zero();  // a point of A − B for GJK's first turn
  // Both bodies convex (box, sphere, capsule, or a closed convex mesh): the hulls' distance is
  // the pair's distance (body_impl.hpp: the hull rule), so GJK's slab and iterate decide alone
  // and the exact distance is not needed.
  const detail::HullRule hull_rule(impl_a, impl_b, delta);
  const bool hull_exact = hull_rule.exact;
  bool hulls_apart = false;
  // The cover level: see the rigid loop (ccd.cpp).
  const bool has_cover = !hull_exact && (impl_a.cover.partCount() > 1 || impl_b.cover.partCount() > 1);
  double t = 0.0;
  for (int turn = 0;; ++turn) {
    if (turn >= options.max_iterations) {
      out.status = CcdStatus::Unresolved;
      out.time = t;
      return out;
    }
    ++count.iterations;
    bound.prepareLinks(q0, q1, t, unit.link, unit.other);
    const double remaining = end - t;
    const Pose qa = bound.linkPose(unit.link) * origin_a;
    const Pose qb = unit.other >= 0 ? Pose(bound.linkPose(unit.other) * ccd.linkShapes(unit.other)[unit.target].origin)
                                    : ccd.environment()[unit.target].pose;
    // The pair's rounding of its placement (the exact distance's lower bound has it already),
    // and of the joint values that placed it.
    const double value_rounding = bound.pairValueRounding(unit.link, unit.other);
    const BallGap balls = ballGap(unit, qa, qb, value_rounding);
    const double margin = balls.margin, ball = balls.gap;
    const Vec3 &ca = balls.centre_a, &cb = balls.centre_b;
    // How far the link (pair) can move over all the rest: balls further apart settle the pair.
    // (Of a link pair, without the joints both share: they do not change the pair's distance.)
    const double need = bound.pairBound(unit.link, unit.other, remaining, options.bound);
    Witness w{ball, ca, cb, ca, cb, out.contact.link, out.contact.other, out.contact.obstacle};
    if (turn == 0) gjk_start = ca - cb;
    double lower = ball;
    if (ballsSettle(balls, need, delta)) {
      ++count.ball_checks;
      if (ball < closest.distance) closest = w;
      return out;  // safe up to `end`
    }
    // The hulls' separating slab: GJK on the hull vertices (warm-started from the previous
    // turn's simplex) picks the direction, the bound itself is exact support values
    // (hull_gap.hpp), minus the inflation radii and the rounding margin. It steps alone when
    // it exceeds δ and is at least kSlabShare of a real distance of two body points: the last
    // closest points moved with the bodies, or a support vertex's distance to the other body.
    bool exact = true;
    const detail::HullGap hull =
        detail::hullGap(impl_a.hull_points, qa, impl_b.hull_points, qb, gjk_start, hint_a, hint_b, &simplex);
    if ((hull.hull_a - hull.hull_b).squaredNorm() > 0) gjk_start = hull.hull_a - hull.hull_b;
    const double inflation = impl_a.inflation + impl_b.inflation;
    const double slab_lower = hull.lower - inflation - margin;
    if (slab_lower > 0) hulls_apart = true;
    const bool hull_is_distance = hull_rule.isDistance(hulls_apart);
    // GJK's closest points of the cores' hulls, moved out by the inflation radii: a pair of
    // points of the bodies at GJK's iterate distance.
    auto hullWitness = [&] {
      Witness h = w;
      h.distance = std::max(0.0, hull.upper - inflation);
      detail::inflatedPoints(hull, impl_a.inflation, impl_b.inflation, h.a, h.b);
      return h;
    };
    if (hull_is_distance && hull_rule.contact(hull.upper, inflation, delta)) {
      ++count.slab_checks;
      out.status = t == 0.0 ? CcdStatus::InitialContact : CcdStatus::Contact;
      out.time = t;
      out.contact = hullWitness();
      return out;
    }
    if (slab_lower > delta && hull_is_distance) {
      exact = false;
      lower = std::max(lower, slab_lower);
      ++count.slab_checks;
      if (hull.upper - inflation < closest.distance) closest = hullWitness();
    } else if (slab_lower > delta) {
      double upper = have_witness ? (qb * witness_b - qa * witness_a).norm() : kInf;
      // (A cylinder's support vertices are corners of its circumscribed prism, not its points.)
      if (!(slab_lower >= kSlabShare * upper) && impl_a.kind != ShapeKind::Cylinder)
        upper = std::min(upper, detail::pointToBody(impl_b, qb, hull.point_a) - impl_a.inflation);
      if (!(slab_lower >= kSlabShare * upper) && impl_b.kind != ShapeKind::Cylinder)
        upper = std::min(upper, detail::pointToBody(impl_a, qa, hull.point_b) - impl_b.inflation);
      if (slab_lower >= kSlabShare * upper) {
        exact = false;
        lower = std::max(lower, slab_lower);
        ++count.slab_checks;
        // The closest pair computed so far may be this turn's hulls (a free answer reports it).
        if (hull.upper - inflation < closest.distance) closest = hullWitness();
      }
    }
    // The convex covers (convex_cover.hpp) of a non-convex mesh, under the slab's rule: a
    // real distance is the last closest points moved, or the closest vertex pair met.
    if (exact && has_cover) {
      const double upper = have_witness ? (qb * witness_b - qa * witness_a).norm() : kInf;
      const detail::CoverTurn cover = detail::coverTurn(impl_a, qa, impl_b, qb, delta, upper, margin);
      ++count.cover_checks;
      if (cover.steps) {
        exact = false;
        lower = std::max({lower, slab_lower, cover.lower});
      }
    }
    if (exact) {
      // Checked here, where a distance is needed, as in the rigid loop: an obstacle too far
      // out for δ that the balls or slabs settle does not refuse the whole query.
      if (!(margin < 0.25 * delta)) {
        if (!(value_rounding < 0.25 * delta))
          throw Error(ErrorCode::InvalidArgument,
                      "robot CCD tolerance " + formatNumber(delta) +
                          " is too small for these joint values: the rounding of the joint values (about 4 ulps of " +
                          "each) and of forward kinematics (of each frame's distance from the base) can move link '" +
                          ccd.model().links()[unit.link].name + "' by " + formatNumber(value_rounding) +
                          ", and the tolerance (RobotCcdOptions::tolerance, --tolerance) must exceed 4 × that = " +
                          formatNumber(4 * value_rounding) +
                          " (or unwind continuous joints: the same pose at q mod 2π; or keep frames near the base)");
        throw detail::toleranceTooSmall("robot CCD", "RobotCcdOptions", delta, margin);
      }
      // The containment test (a mesh inside a solid box) is needed at τ = 0 only: later the
      // surfaces would have had to come within δ/2 first, which every step excludes.
      const Separation s = exact_distance(qa, qb, t == 0.0);
      ++count.distance_calls;
      w.distance = s.upper, w.a = s.point_a, w.b = s.point_b;
      if (s.upper <= delta) {
        out.status = t == 0.0 ? CcdStatus::InitialContact : CcdStatus::Contact;
        out.time = t;
        out.contact = w;
        return out;
      }
      if (s.upper < closest.distance) closest = w;
      // The exact path's own lower bound may be loose (GJK on primitives): keep the slab's too.
      lower = std::max({s.lower - value_rounding, ball, slab_lower});
      witness_a = qa.inverse(Eigen::Isometry) * s.point_a;
      witness_b = qb.inverse(Eigen::Isometry) * s.point_b;
      have_witness = true;
    }
    // Every point of the step keeps the pair at least δ/2 apart. A computed distance above δ
    // with no certified lower bound above δ/2 allows no step at all: rather than spin, the
    // pair is unresolved here (a possible collision, never a false "free").
    if (!(lower > 0.5 * delta)) {
      out.status = CcdStatus::Unresolved;
      out.time = t;
      return out;
    }
    const double step = bound.largestStep(unit.link, unit.other, lower - 0.5 * delta, options.bound, remaining);
    if (step >= remaining) return out;  // safe up to `end`
    t += step;
  }
}

}  // namespace cdist::ccd::detail::robot_loop
