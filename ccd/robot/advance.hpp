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
#include "deadline.hpp"   // ccd/src: the query's time budget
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

/// A unit's witness of its balls: the gap, between their centres.
inline Witness ballWitness(const BallGap& balls, const RobotCcd::Impl::Unit& unit) {
  return {balls.gap, balls.centre_a, balls.centre_b, balls.centre_a, balls.centre_b,
          unit.link, unit.other, unit.other >= 0 ? -1 : unit.target};
}

/// Counts a unit that its balls settled, and keeps them as the closest pair if they are.
inline void settledOnBalls(const BallGap& balls, const RobotCcd::Impl::Unit& unit, Counters& count, Witness& closest) {
  ++count.ball_checks;
  if (balls.gap < closest.distance) closest = ballWitness(balls, unit);
}

/// The state of one unit's conservative-advancement loop (one element of a link against one
/// obstacle or one element of another link) across its turns, and one turn of it: the loop
/// itself (ElementLoop in the query; advance, one pair alone, in the tests) prepares the
/// joint-space bound at the turn's time and steps. Each turn takes the cheapest lower bound
/// on the distance that serves: the bounding balls when they settle the pair for all the
/// rest, the hulls' separating slab when it exceeds δ and is at least kSlabShare of a real
/// distance, the convex covers under the same rule, otherwise `exact(qa, qb,
/// check_containment)` — the pair's distance with a certified lower bound (the query passes
/// unit.distance; the tests also pass a distance whose lower bound is loose, to reach the
/// "cannot step" path). `warm` (optional, in/out): where the hull level's searches start
/// (the unit's state from the workspace's previous query, CcdWarmStart); save() writes back
/// where they ended. Default-constructed: no pair yet (start() gives it one); the pointers
/// must outlive the loop.
template <class ExactDistance>
class PairLoop {
 public:
  /// What a turn found: the pair settled up to the loop's end (its balls), an event (contact,
  /// initial contact, or unresolved: `end`), or a certified lower bound on its distance at
  /// the turn's time, above δ/2, to step on.
  struct Turn {
    bool settled = false;
    bool event = false;
    LoopEnd end;
    double lower = 0;
  };

  PairLoop() = default;
  PairLoop(const RobotCcd& ccd, const RobotCcd::Impl::Unit& unit, const RobotCcdOptions& options,
           const ExactDistance& exact_distance, CcdWarmStart* warm, const detail::Deadline* deadline = nullptr) {
    start(ccd, unit, options, exact_distance, warm, deadline);
  }

  /// `deadline` (optional): the query's time budget (RobotCcdOptions::max_seconds).
  void start(const RobotCcd& ccd, const RobotCcd::Impl::Unit& unit, const RobotCcdOptions& options,
             const ExactDistance& exact_distance, CcdWarmStart* warm, const detail::Deadline* deadline = nullptr) {
    ccd_ = &ccd, unit_ = &unit, options_ = &options, exact_ = &exact_distance, warm_ = warm, deadline_ = deadline;
    a_ = &unit.checker.a().impl(), b_ = &unit.checker.b().impl();
    origin_a_ = &ccd.linkShapes(unit.link)[unit.element].origin;
    hint_a_ = hint_b_ = 0;
    simplex_ = detail::GjkSimplex{};
    if (warm) detail::loadWarmStart(*warm, a_->hull_points, b_->hull_points, hint_a_, hint_b_, simplex_);
    turns_ = 0;
    have_witness_ = false;
    witness_a_ = witness_b_ = gjk_start_ = Vec3::Zero();
    rule_ = detail::HullRule(*a_, *b_, options.tolerance);
    hulls_apart_ = false;
    // The cover level: see the rigid loop (ccd.cpp).
    has_cover_ = !rule_.exact && (a_->cover.partCount() > 1 || b_->cover.partCount() > 1);
  }

  /// Writes the hull level's search state back to `warm` (if any).
  void save() const {
    if (warm_) detail::saveWarmStart(hint_a_, hint_b_, simplex_, *warm_);
  }

  const RobotCcd::Impl::Unit& unit() const { return *unit_; }

  /// Whether the pair has had its RobotCcdOptions::max_iterations turns, or (after its first
  /// turn) the query has spent its RobotCcdOptions::max_seconds.
  bool outOfTurns() const {
    return turns_ >= options_->max_iterations || (turns_ > 0 && deadline_ && deadline_->passed());
  }

  /// The pair unresolved at time t (out of turns).
  LoopEnd unresolvedAt(double t) const {
    LoopEnd out = noEvent();
    out.status = CcdStatus::Unresolved;
    out.time = t;
    return out;
  }

  /// One turn at time t, with `bound` prepared at t for the unit's link (and other link),
  /// of a loop that ends at `end`.
  Turn turn(double t, double end, const robot::JointSegmentBound& bound, Counters& count, Witness& closest) {
    const RobotCcd::Impl::Unit& unit = *unit_;
    const Body::Impl& impl_a = *a_;
    const Body::Impl& impl_b = *b_;
    const double delta = options_->tolerance;
    Turn out;
    out.end = noEvent();
    auto event = [&](CcdStatus status, const Witness& contact) {
      out.event = true;
      out.end.status = status;
      out.end.time = t;
      out.end.contact = contact;
      return out;
    };
    ++turns_;
    ++count.iterations;
    const double remaining = end - t;
    const Pose qa = bound.linkPose(unit.link) * *origin_a_;
    const Pose qb = unit.other >= 0 ? Pose(bound.linkPose(unit.other) * ccd_->linkShapes(unit.other)[unit.target].origin)
                                    : ccd_->environment()[unit.target].pose;
    // The pair's rounding of its placement (the exact distance's lower bound has it already),
    // and of the joint values that placed it.
    const double value_rounding = bound.pairValueRounding(unit.link, unit.other);
    const BallGap balls = ballGap(unit, qa, qb, value_rounding);
    const double margin = balls.margin, ball = balls.gap;
    const Vec3 &ca = balls.centre_a, &cb = balls.centre_b;
    // How far the link (pair) can move over all the rest: balls further apart settle the pair.
    // (Of a link pair, without the joints both share: they do not change the pair's distance.)
    const double need = bound.pairBound(unit.link, unit.other, remaining, options_->bound);
    Witness w = ballWitness(balls, unit);
    if (turns_ == 1) gjk_start_ = ca - cb;
    double lower = ball;
    if (ballsSettle(balls, need, delta)) {
      settledOnBalls(balls, unit, count, closest);
      out.settled = true;  // safe up to `end`
      return out;
    }
    // The hulls' separating slab: GJK on the hull vertices (warm-started from the previous
    // turn's simplex) picks the direction, the bound itself is exact support values
    // (hull_gap.hpp), minus the inflation radii and the rounding margin. It steps alone when
    // it exceeds δ and is at least kSlabShare of a real distance of two body points: the last
    // closest points moved with the bodies, or a support vertex's distance to the other body.
    bool exact = true;
    const detail::HullGap hull =
        detail::hullGap(impl_a.hull_points, qa, impl_b.hull_points, qb, gjk_start_, hint_a_, hint_b_, &simplex_);
    if ((hull.hull_a - hull.hull_b).squaredNorm() > 0) gjk_start_ = hull.hull_a - hull.hull_b;
    const double inflation = impl_a.inflation + impl_b.inflation;
    const double slab_lower = hull.lower - inflation - margin;
    if (slab_lower > 0) hulls_apart_ = true;
    // Both bodies convex (box, sphere, capsule, or a closed convex mesh): the hulls' distance
    // is the pair's distance (body_impl.hpp: the hull rule), so GJK's slab and iterate decide
    // alone and the exact distance is not needed.
    const bool hull_is_distance = rule_.isDistance(hulls_apart_);
    // GJK's closest points of the cores' hulls, moved out by the inflation radii: a pair of
    // points of the bodies at GJK's iterate distance.
    auto hullWitness = [&] {
      Witness h = w;
      h.distance = std::max(0.0, hull.upper - inflation);
      detail::inflatedPoints(hull, impl_a.inflation, impl_b.inflation, h.a, h.b);
      return h;
    };
    if (hull_is_distance && rule_.contact(hull.upper, inflation, delta)) {
      ++count.slab_checks;
      return event(t == 0.0 ? CcdStatus::InitialContact : CcdStatus::Contact, hullWitness());
    }
    if (slab_lower > delta && hull_is_distance) {
      exact = false;
      lower = std::max(lower, slab_lower);
      ++count.slab_checks;
      if (hull.upper - inflation < closest.distance) closest = hullWitness();
    } else if (slab_lower > delta) {
      double upper = have_witness_ ? (qb * witness_b_ - qa * witness_a_).norm() : kInf;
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
    if (exact && has_cover_) {
      const double upper = have_witness_ ? (qb * witness_b_ - qa * witness_a_).norm() : kInf;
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
                          ccd_->model().links()[unit.link].name + "' by " + formatNumber(value_rounding) +
                          ", and the tolerance (RobotCcdOptions::tolerance, --tolerance) must exceed 4 × that = " +
                          formatNumber(4 * value_rounding) +
                          " (or unwind continuous joints: the same pose at q mod 2π; or keep frames near the base)");
        throw detail::toleranceTooSmall("robot CCD", "RobotCcdOptions", delta, margin);
      }
      // The containment test (a mesh inside a solid box) is needed at τ = 0 only: later the
      // surfaces would have had to come within δ/2 first, which every step excludes.
      const Separation s = (*exact_)(qa, qb, t == 0.0);
      ++count.distance_calls;
      w.distance = s.upper, w.a = s.point_a, w.b = s.point_b;
      if (s.upper <= delta) return event(t == 0.0 ? CcdStatus::InitialContact : CcdStatus::Contact, w);
      if (s.upper < closest.distance) closest = w;
      // The exact path's own lower bound may be loose (GJK on primitives): keep the slab's too.
      lower = std::max({s.lower - value_rounding, ball, slab_lower});
      witness_a_ = qa.inverse(Eigen::Isometry) * s.point_a;
      witness_b_ = qb.inverse(Eigen::Isometry) * s.point_b;
      have_witness_ = true;
    }
    // Every point of the step keeps the pair at least δ/2 apart. A computed distance above δ
    // with no certified lower bound above δ/2 allows no step at all: rather than spin, the
    // pair is unresolved here (a possible collision, never a false "free").
    if (!(lower > 0.5 * delta)) return event(CcdStatus::Unresolved, noEvent().contact);
    out.lower = lower;
    return out;
  }

 private:
  /// A LoopEnd naming the pair, with no event (Free).
  LoopEnd noEvent() const {
    LoopEnd out;
    out.contact.link = unit_->link;
    out.contact.other = unit_->other;
    out.contact.obstacle = unit_->other >= 0 ? -1 : unit_->target;
    return out;
  }

  const RobotCcd* ccd_ = nullptr;
  const RobotCcd::Impl::Unit* unit_ = nullptr;
  const RobotCcdOptions* options_ = nullptr;
  const ExactDistance* exact_ = nullptr;
  CcdWarmStart* warm_ = nullptr;
  const detail::Deadline* deadline_ = nullptr;
  const Body::Impl* a_ = nullptr;
  const Body::Impl* b_ = nullptr;
  const Pose* origin_a_ = nullptr;      // the element's frame in its link's frame
  std::uint32_t hint_a_ = 0, hint_b_ = 0;  // support vertices of the previous turn
  detail::GjkSimplex simplex_;          // GJK's simplex of the previous turn
  int turns_ = 0;
  bool have_witness_ = false;
  Vec3 witness_a_ = Vec3::Zero(), witness_b_ = Vec3::Zero();  // last closest points, body coordinates
  Vec3 gjk_start_ = Vec3::Zero();  // a point of A − B for GJK's first turn
  detail::HullRule rule_;
  bool hulls_apart_ = false;
  bool has_cover_ = false;
};

/// Runs the conservative-advancement loop of one unit alone from t = 0 up to `end` (≤ 1, the
/// earliest event found so far: a pair safe until then can stop there), one PairLoop turn
/// per step — what ElementLoop does with one member. The query runs every pair through
/// ElementLoop; the tests run this one with distances of their own (a loose lower bound, to
/// reach the "cannot step" path), which ElementLoop's UnitDistance does not take.
template <class ExactDistance>
LoopEnd advance(const RobotCcd& ccd, const RobotCcd::Impl::Unit& unit, const double* q0, const double* q1,
                robot::JointSegmentBound& bound, const RobotCcdOptions& options, double end, Counters& count,
                Witness& closest, const ExactDistance& exact_distance, CcdWarmStart* warm = nullptr) {
  PairLoop<ExactDistance> pair(ccd, unit, options, exact_distance, warm);
  // Whichever way the loop ends (an exception too), its search state goes back to `warm`.
  struct SaveOnExit {
    const PairLoop<ExactDistance>& pair;
    ~SaveOnExit() { pair.save(); }
  } save_on_exit{pair};
  double t = 0.0;
  for (;;) {
    if (pair.outOfTurns()) return pair.unresolvedAt(t);
    bound.prepareLinks(q0, q1, t, unit.link, unit.other);
    const auto turn = pair.turn(t, end, bound, count, closest);
    if (turn.settled) return LoopEnd{};
    if (turn.event) return turn.end;
    const double remaining = end - t;
    const double step =
        bound.largestStep(unit.link, unit.other, turn.lower - 0.5 * options.tolerance, options.bound, remaining);
    if (step >= remaining) return LoopEnd{};  // safe up to `end`
    t += step;
  }
}

}  // namespace cdist::ccd::detail::robot_loop
