// The robot CCD query: one conservative-advancement loop per link (against the environment)
// and per self-collision pair, each stepping with the joint-space bound of fact 8, the
// earliest contact of all of them being the answer (robot_ccd.hpp).
#include <cdist/ccd/robot_ccd.hpp>
#include <cdist/error.hpp>

#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "impl.hpp"

namespace cdist::ccd {

namespace {

using robot::JointSegmentBound;

constexpr double kInf = std::numeric_limits<double>::infinity();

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
  int iterations = 0, distance_calls = 0, ball_checks = 0;
};

// Runs the loop of one unit from t = 0 up to `end` (≤ 1): the earliest event found so far,
// so that a loop whose link is safe until then stops there.
LoopEnd advance(const RobotCcd& ccd, const RobotCcd::Impl::Unit& unit, const double* q0, const double* q1,
                JointSegmentBound& bound, const RobotCcdOptions& options, double end, Counters& count,
                Witness& closest) {
  const double delta = options.tolerance;
  const auto& shapes_a = ccd.linkShapes(unit.link);
  const std::size_t others = unit.other >= 0 ? ccd.linkShapes(unit.other).size() : ccd.environment().size();
  LoopEnd out;
  double t = 0.0;
  for (int turn = 0;; ++turn) {
    if (turn >= options.max_iterations) {
      out.status = CcdStatus::Unresolved;
      out.time = t;
      out.contact.link = unit.link;  // the link (pair) not proven safe after t
      out.contact.other = unit.other;
      return out;
    }
    ++count.iterations;
    bound.prepareLinks(q0, q1, t, unit.link, unit.other);
    const double remaining = end - t;
    // How far the link (pair) can move over all the rest: pairs whose balls stay further
    // apart than that are settled without an exact distance.
    const double need = bound.bound(unit.link, remaining, options.bound) +
                        (unit.other >= 0 ? bound.bound(unit.other, remaining, options.bound) : 0.0);
    const Pose& pose_a = bound.linkPose(unit.link);
    double lower = kInf;
    for (std::size_t e = 0; e < shapes_a.size(); ++e) {
      const Pose qa = pose_a * shapes_a[e].origin;
      for (std::size_t o = 0; o < others; ++o) {
        const CcdChecker& checker = unit.checkers[e * others + o];
        const Pose qb = unit.other >= 0 ? Pose(bound.linkPose(unit.other) * ccd.linkShapes(unit.other)[o].origin)
                                        : ccd.environment()[o].pose;
        const double margin = checker.distanceMargin(qa, qb);
        if (!(margin < 0.25 * delta))
          throw Error(ErrorCode::InvalidArgument,
                      "robot CCD tolerance " + std::to_string(delta) + " is too small for this scene: the distance "
                      "margin at these coordinates is " + std::to_string(margin) +
                      " (the tolerance must exceed 4 × the margin)");
        const Vec3 ca = qa * checker.a().boundingCenter(), cb = qb * checker.b().boundingCenter();
        const double ball = (cb - ca).norm() - checker.a().boundingRadius() - checker.b().boundingRadius() - margin;
        if (ball - 0.5 * delta > need) {
          ++count.ball_checks;
          lower = std::min(lower, ball);
          if (ball < closest.distance)
            closest = Witness{ball, ca, cb, ca, cb, unit.link, unit.other, unit.other >= 0 ? -1 : int(o)};
          continue;
        }
        const Separation s = checker.separation(qa, qb);
        ++count.distance_calls;
        Witness w{s.upper, s.point_a, s.point_b, ca, cb, unit.link, unit.other, unit.other >= 0 ? -1 : int(o)};
        if (s.upper <= delta) {
          out.status = t == 0.0 ? CcdStatus::InitialContact : CcdStatus::Contact;
          out.time = t;
          out.contact = w;
          return out;
        }
        if (s.upper < closest.distance) closest = w;
        lower = std::min(lower, std::max(s.lower, ball));
      }
    }
    // Every point of the step keeps the link (pair) at least δ/2 from what it is checked against.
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
