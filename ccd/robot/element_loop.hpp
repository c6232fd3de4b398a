#pragma once
// Internal to cdist::robot_ccd: the loop over the pairs that their balls did not settle at
// τ = 0 and that step on one bound — the obstacle pairs of one link element, or the element
// pairs of one self-collision link pair. They share its turns: each turn prepares the
// joint-space bound of the link (pair) once (forward kinematics and one η per joint on the
// paths, the cost of a turn) and evaluates the pairs due at that time; the step is the
// shortest of theirs.
#include <cdist/ccd/robot_ccd.hpp>

#include <algorithm>
#include <cstddef>
#include <vector>

#include "advance.hpp"
#include "impl.hpp"

namespace cdist::ccd::detail::robot_loop {

/// A pair is evaluated again at a turn once no more than this share of its last step's
/// certificate is left (tuned on bench/robot's cdist_bench_obstacles, long edges among
/// 100–10,000 boxes: 0.2–0.3 alike; 0.5 is 5–20 % slower; 1, evaluating a pair only when its
/// certificate runs out, keeps the pairs from sharing turns and is 3–8× slower; 0, every pair
/// at every turn, has outliers of seconds).
inline constexpr double kLeftWhenDue = 0.25;

/// A unit's exact distance, starting from the closest triangles of its last one.
struct UnitDistance {
  const RobotCcd::Impl::Unit* unit = nullptr;
  mutable DistanceHint hint;  // in/out of each call, like the warm start it came from
  Separation operator()(const Pose& qa, const Pose& qb, bool check_containment) const {
    return unit->distance(qa, qb, check_containment, &hint);
  }
};

/// Pairs of one link with obstacles, or of one link with one other link (Unit::link and
/// Unit::other the same for all), run as one loop. Reused across queries (clear() keeps the
/// memory).
class ElementLoop {
 public:
  void clear() { members_.clear(); }
  bool empty() const { return members_.empty(); }
  /// Adds the unit with warm start `warm` (the workspace's, written back by run()). All the
  /// element's pairs are added before run().
  void add(const RobotCcd::Impl::Unit& unit, CcdWarmStart& warm) {
    Member m;
    m.distance.unit = &unit;
    m.distance.hint = DistanceHint{warm.triangle_a, warm.triangle_b};
    m.warm = &warm;
    members_.push_back(m);
  }

  /// Runs the pairs from τ = 0 up to `end` (the earliest event found so far), with the
  /// conservative-advancement turns of PairLoop. Each pair is certified up to the time its
  /// own last step reached; at a turn it is evaluated again once no more than kLeftWhenDue of
  /// that is left, so pairs near an obstacle set the pace and the others join those turns
  /// rather than preparing their own. Every step stays within every pair's certificate,
  /// which keeps each pair at least δ/2 apart over it: the result is what the pairs' own
  /// loops would find — the earliest event, a contact preferred to an unresolved pair at the
  /// same time — up to where within the last δ of an approach a contact is caught, and
  /// except that a pair evaluated at others' turns uses its RobotCcdOptions::max_iterations
  /// sooner (a small budget can end it unresolved earlier than its own loop would).
  /// `prepared_at_start`: `bound` is prepared at τ = 0 for this link already (the query's
  /// pass at τ = 0 did it, and nothing since), so the first turn need not do it again.
  /// `deadline` (optional): the query's time budget, as PairLoop::outOfTurns checks it.
  LoopEnd run(const RobotCcd& ccd, const double* q0, const double* q1, robot::JointSegmentBound& bound,
              const RobotCcdOptions& options, double end, Counters& count, Witness& closest,
              bool prepared_at_start, const detail::Deadline* deadline = nullptr) {
    // The pairs' loops point at their members' distances: started once nothing moves.
    for (Member& m : members_) m.loop.start(ccd, *m.distance.unit, options, m.distance, m.warm, deadline);
    struct SaveOnExit {
      std::vector<Member>& members;
      ~SaveOnExit() {
        for (Member& m : members) {
          m.loop.save();
          m.warm->triangle_a = m.distance.hint.triangle_a, m.warm->triangle_b = m.distance.hint.triangle_b;
        }
      }
    } save_on_exit{members_};
    const int link = members_.front().distance.unit->link;
    const int other = members_.front().distance.unit->other;  // −1: obstacle pairs
    const double half_delta = 0.5 * options.tolerance;
    double t = 0.0;
    for (bool first = true;; first = false) {
      if (!(first && prepared_at_start)) bound.prepareLinks(q0, q1, t, link, other);
      const double remaining = end - t;
      double step = remaining;  // the turn's step: within every active pair's certificate
      LoopEnd event;            // Free: none at this turn
      auto evaluate = [&](Member& m) {
        m.evaluated = true;
        if (m.loop.outOfTurns()) return noteEvent(event, m.loop.unresolvedAt(t));
        const auto turn = m.loop.turn(t, end, bound, count, closest);
        if (turn.settled) {
          m.active = false;
          return;
        }
        if (turn.event) return noteEvent(event, turn.end);
        const double own = bound.largestStep(link, other, turn.lower - half_delta, options.bound, remaining);
        // (A step that is not a number would leave the pair never due and the loop stuck.)
        if (!(own >= 0)) return noteEvent(event, m.loop.unresolvedAt(t));
        if (own >= remaining) {  // safe up to `end`
          m.active = false;
          return;
        }
        m.last = t, m.certified = t + own;
      };
      for (Member& m : members_) m.evaluated = false;
      for (Member& m : members_) {
        if (m.active && t >= m.certified - kLeftWhenDue * (m.certified - m.last)) evaluate(m);
        if (event.status == CcdStatus::Contact || event.status == CcdStatus::InitialContact) return event;
      }
      // An unresolved pair ends the loop here; a pair that was not due may be in contact at
      // this very time, which is the better answer.
      if (event.status == CcdStatus::Unresolved)
        for (Member& m : members_)
          if (m.active && !m.evaluated) evaluate(m);
      if (event.status != CcdStatus::Free) return event;
      bool active = false;
      for (const Member& m : members_) {
        if (!m.active) continue;
        active = true;
        step = std::min(step, m.certified - t);
      }
      if (!active) return LoopEnd{};  // every pair safe up to `end`
      t += step;
    }
  }

 private:
  struct Member {
    UnitDistance distance;
    PairLoop<UnitDistance> loop;
    CcdWarmStart* warm = nullptr;
    bool active = true;     // not yet settled for the rest of the loop
    bool evaluated = false;  // at this turn
    double last = 0.0;       // the time of the pair's last turn
    double certified = 0.0;  // the pair stays at least δ/2 apart up to here
  };

  /// Keeps the better of two events at the same turn: a contact before an unresolved pair.
  static void noteEvent(LoopEnd& kept, const LoopEnd& found) {
    if (kept.status == CcdStatus::Free ||
        (kept.status == CcdStatus::Unresolved && found.status != CcdStatus::Unresolved))
      kept = found;
  }

  std::vector<Member> members_;
};

}  // namespace cdist::ccd::detail::robot_loop
