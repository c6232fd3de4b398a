// The robot CCD query: conservative advancement of every (link element, obstacle) pair and
// of every element pair of the self-collision link pairs, stepping with the joint-space bound
// of fact 8 — passes at τ = 0 settle the far ones on their balls, and the others share one
// loop's turns per link element (obstacles) or per link pair (self-collision,
// element_loop.hpp); the earliest contact of all of them is the answer (robot_ccd.hpp).
#include <cdist/ccd/robot_ccd.hpp>
#include <cdist/error.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "advance.hpp"
#include "element_loop.hpp"
#include "impl.hpp"

namespace cdist::ccd {

namespace {

using detail::robot_loop::BallGap;
using detail::robot_loop::ballGap;
using detail::robot_loop::ballsSettle;
using detail::robot_loop::settledOnBalls;
using detail::robot_loop::Counters;
using detail::robot_loop::ElementLoop;
using detail::robot_loop::LoopEnd;
using detail::robot_loop::Witness;

/// A link at τ = 0 of the segment: its pose, the rounding of the joint values that place it,
/// and how far it can move over the whole segment (JointSegmentBound::bound).
struct LinkAtStart {
  int link = -1;
  Pose pose = Pose::Identity();
  double value_rounding = 0, need = 0;

  void prepare(robot::JointSegmentBound& bound, const double* q0, const double* q1, int link_in,
               robot::BoundForm form) {
    link = link_in;
    bound.prepareLinks(q0, q1, 0.0, link);
    pose = bound.linkPose(link);
    value_rounding = bound.pairValueRounding(link, -1);
    need = bound.pairBound(link, -1, 1.0, form);
  }
};

/// One element of a LinkAtStart's link, placed, against the obstacles' balls
/// (Impl::ObstacleBall) — a test of a few operations that rules out most far obstacles
/// before their pair's own ball test (ballGap), which also computes the pair's margin.
struct ElementAtStart {
  Pose pose = Pose::Identity();  ///< the element's frame → base frame
  Vec3 centre = Vec3::Zero();    ///< of its bounding ball, base frame
  double radius = 0, reach = 0;  ///< the ball's radius; the reach of PairDistance::marginBound

  void place(const LinkAtStart& at, const LinkShape& shape) {
    pose = at.pose * shape.origin;
    centre = pose * shape.body.boundingCenter();
    radius = shape.body.boundingRadius();
    reach = detail::PairDistance::reach(shape.body, pose);
  }

  /// True if the pair's ball test (ballGap, ballsSettle with `at.need`) would settle it and
  /// its gap is not below `closest` (so it would not be the witness either): the gap is at
  /// least the centres' distance less the radii, marginBound and the value rounding. The
  /// 1e-12 covers the rounding of both computations; NaN poses answer false (the pair's own
  /// test then refuses them).
  bool ruledOut(const RobotCcd::Impl::ObstacleBall& ball, const LinkAtStart& at, double delta,
                double closest) const {
    const double d = (ball.centre - centre).norm();
    const double gap = d - radius - ball.radius - detail::PairDistance::marginBound(reach, ball.reach) -
                       at.value_rounding;
    const double slack = 1e-12 * (d + radius + ball.radius + at.need + delta);
    return gap - 0.5 * delta - slack > at.need && gap - slack >= closest;
  }
};

/// The self-collision units (the last ones of Impl::units) at τ = 0: the ball test of each
/// one's first turn (PairLoop::turn), made for all of them after one preparation of every
/// link's bound (forward kinematics once, each η once) instead of one per pair — on a chain
/// of N links the pairs' own first turns cost N² forward kinematics and N³/6 η. A pair its
/// balls settle up to `end` (the earliest event when the self units are reached) would settle
/// at its own first turn too, whose end is never later; the query counts it and keeps its
/// witness at the pair's place in the order, so the answer and counters are the pairs' own.
struct SelfPairsAtStart {
  std::size_t first = 0;        ///< the first self unit
  std::vector<char> settles;    ///< per self unit (from `first`)
  std::vector<BallGap> balls;   ///< per self unit: its balls at τ = 0

  void prepare(robot::JointSegmentBound& bound, const double* q0, const double* q1,
               const std::vector<RobotCcd::Impl::Unit>& units, std::size_t first_self, double end,
               const RobotCcd& ccd, const RobotCcdOptions& options) {
    first = first_self;
    settles.assign(units.size() - first, 0);
    balls.resize(units.size() - first);
    bound.prepare(q0, q1, 0.0);
    for (std::size_t u = first; u < units.size(); ++u) {
      const RobotCcd::Impl::Unit& unit = units[u];
      const Pose qa = bound.linkPose(unit.link) * ccd.linkShapes(unit.link)[unit.element].origin;
      const Pose qb = bound.linkPose(unit.other) * ccd.linkShapes(unit.other)[unit.target].origin;
      const BallGap gap = ballGap(unit, qa, qb, bound.pairValueRounding(unit.link, unit.other));
      balls[u - first] = gap;
      settles[u - first] = ballsSettle(gap, bound.pairBound(unit.link, unit.other, end, options.bound), options.tolerance);
    }
  }
};

void setWitness(RobotCcdResult& r, const Witness& w) {
  r.point_a = w.a;
  r.point_b = w.b;
  Vec3 d = w.b - w.a;
  if (!(d.norm() > 0)) d = w.centre_b - w.centre_a;
  const double n = d.norm();
  r.normal = n > 0 ? Vec3(d / n) : Vec3::Zero();
}

}  // namespace

RobotCcd::Workspace RobotCcd::makeWorkspace() const { return Workspace(*robot_, impl_->units.size()); }

RobotCcdResult RobotCcd::query(const double* q0, const double* q1, Workspace& ws, const RobotCcdOptions& options) const {
  if (!std::isfinite(options.tolerance) || !(options.tolerance > 0))
    throw Error(ErrorCode::InvalidArgument,
                "robot CCD tolerance must be positive and finite, got " + formatNumber(options.tolerance));
  if (options.max_iterations < 1)
    throw Error(ErrorCode::InvalidArgument,
                "robot CCD max_iterations must be at least 1, got " + std::to_string(options.max_iterations));
  // Another robot's workspace holds that robot's bounds: its η would prove segments free.
  if (&ws.bound.robot() != robot_.get())
    throw Error(ErrorCode::InvalidArgument,
                "robot CCD: the workspace was made for another robot (use this RobotCcd's makeWorkspace())");
  if (!(options.max_seconds > 0))
    throw Error(ErrorCode::InvalidArgument, "robot CCD max_seconds must be positive (or infinite: no budget), got " +
                                                formatNumber(options.max_seconds));
  const auto start = std::chrono::steady_clock::now();
  const detail::Deadline deadline(start, options.max_seconds);
  RobotCcdResult r;
  Counters count;
  Witness closest;
  LoopEnd earliest;  // Free with time 1: nothing found yet
  if (ws.warm.size() != impl_->units.size()) ws.warm.assign(impl_->units.size(), CcdWarmStart{});
  LinkAtStart start_of;        // the link of the obstacle units being run, at τ = 0
  ElementAtStart element_of;   // and their element
  // A contact at the same time as an unresolved loop's last safe time is the better answer.
  auto keepEarliest = [&](const LoopEnd& end) {
    if (end.status == CcdStatus::Free) return;
    if (earliest.status == CcdStatus::Free || end.time < earliest.time ||
        (end.time == earliest.time && earliest.status == CcdStatus::Unresolved))
      earliest = end;
  };
  thread_local ElementLoop element_loop;  // scratch: its memory is kept from query to query
  thread_local SelfPairsAtStart self_at_start;
  bool self_prepared = false;   // self_at_start holds this query's self units
  bool bound_at_start = false;  // ws.bound is prepared at τ = 0 for start_of's link
  const std::vector<Impl::Unit>& units = impl_->units;
  for (std::size_t u = 0; u < units.size() && earliest.status != CcdStatus::InitialContact;) {
    const Impl::Unit& unit = units[u];
    if (unit.other >= 0) {  // a self-collision pair: settled on its balls at τ = 0, or its own loop
      if (!self_prepared) {
        self_at_start.prepare(ws.bound, q0, q1, units, u, earliest.time, *this, options);
        self_prepared = true;
        bound_at_start = false;
      }
      // The element pairs of one link pair come one after the other; those the pass did not
      // settle share one loop's turns (one preparation of the pair's bound per turn).
      element_loop.clear();
      for (; u < units.size() && units[u].other == unit.other && units[u].link == unit.link; ++u) {
        if (self_at_start.settles[u - self_at_start.first]) {
          ++count.iterations;  // the pair's first turn, as its loop would count it
          settledOnBalls(self_at_start.balls[u - self_at_start.first], units[u], count, closest);
        } else {
          element_loop.add(units[u], ws.warm[u]);
        }
      }
      if (!element_loop.empty())
        keepEarliest(element_loop.run(*this, q0, q1, ws.bound, options, earliest.time, count, closest, false, &deadline));
      bound_at_start = false;
      continue;
    }
    // The obstacle units of one link element come one after the other. Their first turn runs
    // here, without a loop: each loop would prepare the link's bound at τ = 0 again (forward
    // kinematics and a DISP query per joint), which among many obstacles costs more than all
    // the rest. The whole segment's bound (≥ the loop's, whose end may be earlier) settles
    // the pairs whose balls are far enough apart, as the loop's first turn would; most far
    // obstacles are ruled out before that on their balls alone (ElementAtStart). The others
    // run from the start in one loop that shares its turns (element_loop.hpp).
    if (unit.link != start_of.link) {
      start_of.prepare(ws.bound, q0, q1, unit.link, options.bound);
      bound_at_start = true;
    }
    element_of.place(start_of, linkShapes(unit.link)[unit.element]);
    element_loop.clear();
    for (; u < units.size() && units[u].other < 0 && units[u].link == unit.link && units[u].element == unit.element;
         ++u) {
      const Impl::Unit& pair = units[u];
      // Settled as its loop's first turn would be (one turn, one ball check).
      if (element_of.ruledOut(impl_->obstacle_balls[pair.target], start_of, options.tolerance, closest.distance)) {
        ++count.iterations;
        ++count.ball_checks;
        continue;
      }
      const BallGap balls = ballGap(pair, element_of.pose, environment()[pair.target].pose, start_of.value_rounding);
      if (ballsSettle(balls, start_of.need, options.tolerance)) {
        ++count.iterations;
        settledOnBalls(balls, pair, count, closest);
        continue;
      }
      element_loop.add(pair, ws.warm[u]);
    }
    if (!element_loop.empty()) {
      keepEarliest(
          element_loop.run(*this, q0, q1, ws.bound, options, earliest.time, count, closest, bound_at_start, &deadline));
      bound_at_start = false;  // the loop prepared it at its own times
    }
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
  r.cover_checks = count.cover_checks;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

RobotCcdResult RobotCcd::query(const std::vector<double>& q0, const std::vector<double>& q1,
                               const RobotCcdOptions& options) const {
  checkSegment(q0, q1, options.check_limits);
  // Floating joints' quaternions of any length: scaled into range for the bounds.
  std::vector<double> s0 = q0, s1 = q1;
  for (int j : model().actuatedJoints()) {
    const robot::Joint& joint = model().joints()[j];
    if (joint.type != robot::JointType::Floating) continue;
    const std::size_t at = std::size_t(joint.value_index) + 3;
    detail::scaleQuaternionPair(s0.data() + at, s1.data() + at);
  }
  Workspace ws = makeWorkspace();
  return query(s0.data(), s1.data(), ws, options);
}

}  // namespace cdist::ccd
