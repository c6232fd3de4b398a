// The robot CCD query: one conservative-advancement loop per (link element, obstacle) pair
// and per element pair of the self-collision link pairs, each stepping with the joint-space
// bound of fact 8; the earliest contact of all of them is the answer (robot_ccd.hpp).
#include <cdist/ccd/robot_ccd.hpp>
#include <cdist/error.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "impl.hpp"

namespace cdist::ccd {

namespace {

using robot::JointSegmentBound;

constexpr double kInf = std::numeric_limits<double>::infinity();
// A slab bound steps alone when it is at least this share of a real distance (tuned on
// bench/robot: a turn on it costs a few µs, an exact distance tens).
constexpr double kSlabShare = 0.2;

// The closest pair seen so far (for the result's witness points).
struct Witness {
  double distance = kInf;
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();
  Vec3 centre_a = Vec3::Zero(), centre_b = Vec3::Zero();  // fallback direction of the normal
  int link = -1, other = -1, obstacle = -1;
};

// What one loop ends with.
struct LoopEnd {
  CcdStatus status = CcdStatus::Free;  // Free: no event before the loop's end time
  double time = 1.0;                   // the event's time (contact, or last safe time)
  Witness contact;                     // Contact / InitialContact: the pair within δ
};

struct Counters {
  int iterations = 0, distance_calls = 0, ball_checks = 0, slab_checks = 0;
};

// The separation of two placed bodies along direction n (unit, from A towards B): the gap
// between their convex hulls' supporting planes, minus their inflation radii — a lower bound
// on their distance for every n (the hulls contain the bodies' point models). `upper` gets
// the distance of the two supporting hull vertices (minus the radii), a real distance of two
// body points — except for a cylinder, whose hull vertices are its circumscribed prism's
// corners (then +∞).
struct Slab {
  double lower = -kInf;
  double upper = kInf;
  Vec3 between = Vec3::Zero();  // from A's supporting vertex to B's: a better direction to try next
};
Slab slabGap(const Body& a, const Pose& qa, const Body& b, const Pose& qb, const Vec3& n) {
  const Vec3 na = qa.linear().transpose() * n, nb = qb.linear().transpose() * n;
  const auto& va = a.dispModel().hull().vertices;
  const auto& vb = b.dispModel().hull().vertices;
  std::size_t ia = 0, ib = 0;
  // A's hull vertex furthest towards B, and B's furthest towards A.
  for (std::size_t i = 1; i < va.size(); ++i)
    if (na.dot(va[i]) > na.dot(va[ia])) ia = i;
  for (std::size_t i = 1; i < vb.size(); ++i)
    if (nb.dot(vb[i]) < nb.dot(vb[ib])) ib = i;
  const Vec3 pa = qa * va[ia], pb = qb * vb[ib];
  const double radii = a.inflation() + b.inflation();
  Slab out;
  out.lower = n.dot(pb) - n.dot(pa) - radii;
  out.between = pb - pa;
  if (a.kind() != ShapeKind::Cylinder && b.kind() != ShapeKind::Cylinder) out.upper = (pb - pa).norm() - radii;
  return out;
}

// Runs the conservative-advancement loop of one unit (one element of a link against one
// obstacle or one element of another link) from t = 0 up to `end` (≤ 1, the earliest event
// found so far: a pair safe until then can stop there). Each turn takes the cheapest lower
// bound on the distance that serves: the bounding balls when they settle the pair for all
// the rest, the separating slab along the last closest-point direction when it is at least
// kSlabShare of a real distance (the last closest points, carried along), otherwise the exact
// distance.
LoopEnd advance(const RobotCcd& ccd, const RobotCcd::Impl::Unit& unit, const double* q0, const double* q1,
                JointSegmentBound& bound, const RobotCcdOptions& options, double end, Counters& count,
                Witness& closest) {
  const double delta = options.tolerance;
  const CcdChecker& checker = unit.checker;
  const Body& body_a = checker.a();
  const Body& body_b = checker.b();
  const Pose& origin_a = ccd.linkShapes(unit.link)[unit.element].origin;
  const double radii = body_a.boundingRadius() + body_b.boundingRadius();
  LoopEnd out;
  out.contact.link = unit.link;
  out.contact.other = unit.other;
  out.contact.obstacle = unit.other >= 0 ? -1 : unit.target;
  bool have_witness = false;
  Vec3 witness_a = Vec3::Zero(), witness_b = Vec3::Zero();  // last closest points, body coordinates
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
    const double margin = checker.distanceMargin(qa, qb);
    if (!(margin < 0.25 * delta))
      throw Error(ErrorCode::InvalidArgument,
                  "robot CCD tolerance " + std::to_string(delta) + " is too small for this scene: the distance "
                  "margin at these coordinates is " + std::to_string(margin) +
                  " (the tolerance must exceed 4 × the margin)");
    const Vec3 ca = qa * body_a.boundingCenter(), cb = qb * body_b.boundingCenter();
    const double ball = (cb - ca).norm() - radii - margin;
    // How far the link (pair) can move over all the rest: balls further apart settle the pair.
    const double need = bound.bound(unit.link, remaining, options.bound) +
                        (unit.other >= 0 ? bound.bound(unit.other, remaining, options.bound) : 0.0);
    Witness w{ball, ca, cb, ca, cb, out.contact.link, out.contact.other, out.contact.obstacle};
    double lower = ball;
    if (ball - 0.5 * delta > need) {
      ++count.ball_checks;
      if (ball < closest.distance) closest = w;
      return out;  // safe up to `end`
    }
    // The slab's direction: the last closest points, moved with the bodies (their distance is
    // a real distance, an upper bound), or else the line between the balls' centres.
    bool exact = true;
    double slab_lower = -kInf;
    Vec3 dir = cb - ca;
    double upper = kInf;
    if (have_witness) {
      dir = qb * witness_b - qa * witness_a;
      upper = dir.norm();
    }
    // Up to three directions: each next one joins the supporting vertices of the last (a
    // step of a GJK-like descent); the best lower bound and the least upper bound count.
    for (int refine = 0; refine < 3 && dir.norm() > 0; ++refine) {
      const Slab slab = slabGap(body_a, qa, body_b, qb, dir / dir.norm());
      upper = std::min(upper, slab.upper);
      slab_lower = std::max(slab_lower, slab.lower - margin);
      if (slab_lower > delta && slab_lower >= kSlabShare * upper) {
        exact = false;
        lower = std::max(lower, slab_lower);
        ++count.slab_checks;
        break;
      }
      dir = slab.between;
    }
    if (exact) {
      const Separation s = checker.separation(qa, qb);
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
      lower = std::max({s.lower, ball, slab_lower});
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

void setWitness(RobotCcdResult& r, const Witness& w) {
  r.point_a = w.a;
  r.point_b = w.b;
  Vec3 d = w.b - w.a;
  if (!(d.norm() > 0)) d = w.centre_b - w.centre_a;
  const double n = d.norm();
  r.normal = n > 0 ? Vec3(d / n) : Vec3::Zero();
}

}  // namespace

RobotCcdResult RobotCcd::query(const double* q0, const double* q1, Workspace& ws, const RobotCcdOptions& options) const {
  if (!std::isfinite(options.tolerance) || !(options.tolerance > 0))
    throw Error(ErrorCode::InvalidArgument,
                "robot CCD tolerance must be positive and finite, got " + std::to_string(options.tolerance));
  if (options.max_iterations < 1)
    throw Error(ErrorCode::InvalidArgument,
                "robot CCD max_iterations must be at least 1, got " + std::to_string(options.max_iterations));
  const auto start = std::chrono::steady_clock::now();
  RobotCcdResult r;
  Counters count;
  Witness closest;
  LoopEnd earliest;  // Free with time 1: nothing found yet
  for (const Impl::Unit& unit : impl_->units) {
    const LoopEnd end = advance(*this, unit, q0, q1, ws.bound, options, earliest.time, count, closest);
    if (end.status == CcdStatus::Free) continue;
    // A contact at the same time as an unresolved loop's last safe time is the better answer.
    if (earliest.status == CcdStatus::Free || end.time < earliest.time ||
        (end.time == earliest.time && earliest.status == CcdStatus::Unresolved))
      earliest = end;
    if (earliest.status == CcdStatus::InitialContact) break;  // nothing can come earlier
  }
  r.status = earliest.status;
  r.collides = earliest.status != CcdStatus::Free;
  r.toc = r.collides ? earliest.time : std::numeric_limits<double>::quiet_NaN();
  const Witness& w = earliest.status == CcdStatus::Contact || earliest.status == CcdStatus::InitialContact
                         ? earliest.contact
                         : closest;
  setWitness(r, w);
  if (r.collides) {
    r.link = earliest.contact.link;
    r.other_link = earliest.contact.other;
    r.obstacle = earliest.contact.obstacle;
  }
  r.iterations = count.iterations;
  r.distance_calls = count.distance_calls;
  r.ball_checks = count.ball_checks;
  r.slab_checks = count.slab_checks;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

RobotCcdResult RobotCcd::query(const std::vector<double>& q0, const std::vector<double>& q1,
                               const RobotCcdOptions& options) const {
  checkSegment(q0, q1, options.check_limits);
  Workspace ws = makeWorkspace();
  return query(q0.data(), q1.data(), ws, options);
}

}  // namespace cdist::ccd
