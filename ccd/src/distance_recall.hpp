#pragma once
// Distance recall: a lower bound of the bodies' distance at time t from a distance the loop
// certified at an earlier time t_j, without measuring anything at t.
//
// DISP is a distance between configurations, so a point of a body is at time t at most
// D(t − t_j) = MotionBound::displacementAt(t − t_j) from where it was at t_j, and
//
//     dist(t) ≥ d_j − D_A(t − t_j) − D_B(t − t_j).
//
// For a turning body D has the chord 2 |sin(σ|ω|/2)| η of the angle turned, which comes back
// to (nearly) 0 after every full turn: a body spinning several turns per interval passes
// through the configurations of its first turn again (moved by the drift of its centre), and
// the distances measured during the first turn serve the later ones. The trajectory-length
// bound μ, a length of path, only grows with |t − t_j| and cannot do this.
//
// The log keeps the last kCapacity distances of a query (a ring in time order, on the stack:
// no allocation), recalled ones included — a recalled bound recalled again a turn later loses
// the same as the first bound recalled two turns later; recall(t) looks at the entries about
// one, two, … kTurnsBack periods before t. A recalled step costs no more than a few products:
// no search (the times only grow, so the entries near t − k periods are found by cursors that
// only move forward) and, usually, no sine.

#include <cdist/ccd/bounds.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <new>
#include <type_traits>

#include "chord_bound.hpp"
#include "slab_bound.hpp"

namespace cdist::ccd::detail {

class DistanceRecall {
 public:
  /// A recalled bound at time t: `lower` ≤ the distance at t, from the distance `source`
  /// measured a turn or more before; or, for `slab`, a gap ≥ `lower` at t of the slab along
  /// the unit `direction` (from B towards A) that had the gap `source` then.
  struct Recall {
    double lower = -1.0;
    double source = 0.0;
    Vec3 direction = Vec3::Zero();
    // Of a slab: the bounds projected on `direction` (slabBounds), logged with it; valid until
    // the next record().
    const MotionBound* slab_a = nullptr;
    const MotionBound* slab_b = nullptr;
  };

  DistanceRecall(const SlabMotion& a, const SlabMotion& b) : a_(a), b_(b) {
    // The period of the body whose turning moves its points furthest (the other body's
    // displacement is part of every recalled bound, so a wrong pick only wastes the lookup).
    const MotionBound& spinner = a.bound.eta >= b.bound.eta ? a.bound : b.bound;
    constexpr double kPi = 3.14159265358979323846;
    // A period must fit into [0, 1] (up to a quarter of it: a turn of 1.5π nearly returns).
    if (spinner.omega >= 1.5 * kPi && spinner.eta > 0) period_ = 2 * kPi / spinner.omega;
  }

  /// Whether a body turns far enough for its configurations to come back.
  bool usable() const { return period_ > 0; }

  /// Logs, for time t (not before the last logged time), a certified lower bound `lower` of
  /// the distance and a separating slab: the gap `gap` along the unit `direction`.
  void record(double t, double lower, double gap, const Vec3& direction) {
    MotionBound pa, pb;
    if (gap > 0) slabBounds(a_, b_, direction, pa, pb);
    record(t, lower, gap, direction, pa, pb);
  }
  /// The same with the slab's projected bounds already computed (slabBounds of `direction`).
  void record(double t, double lower, double gap, const Vec3& direction, const MotionBound& slab_a,
              const MotionBound& slab_b) {
    if (!(lower > 0 || gap > 0)) return;
    const Entry e{t, lower, gap, direction, slab_a, slab_b};  // (copied first: they may be the oldest entry's)
    new (&entries_[static_cast<std::uint64_t>(recorded_) % kCapacity].entry) Entry(e);  // starts (or restarts) its lifetime
    ++recorded_;
    if (size_ < kCapacity) ++size_;  // (else the oldest entry went)
  }

  /// The best bounds at time t (not before the last call's t: the loop's times only grow;
  /// an earlier t gets valid but possibly weaker bounds) from the entries near t − k × period,
  /// k = 1 … kTurnsBack:
  /// `plain` from the logged distances (MotionBound::displacementAt), `slab` from the logged
  /// slabs (the projected bounds of slab_bound.hpp: a drift along the axis that does not
  /// close the slab costs nothing).
  void recall(double t, Recall& plain, Recall& slab) {
    plain = Recall{}, slab = Recall{};
    for (int k = 1; k <= kTurnsBack; ++k) {
      const double target = t - k * period_;
      if (target < -0.25 * period_) break;
      // The last logged entry at or before `target`: the loop's times only grow, so each
      // turn-back's cursor only moves forward (one or two entries per call), from the oldest
      // entry still in the ring.
      std::int64_t& last = cursor_[k - 1];
      last = std::max(last, recorded_ - size_ - 1);
      while (last + 1 < recorded_ && entry(last + 1).t <= target) ++last;
      for (std::int64_t j = std::max(last, recorded_ - size_); j <= std::min(last + 1, recorded_ - 1); ++j) {
        const Entry& e = entry(j);
        const double sigma = t - e.t;
        const double chord_a = chordFromAbove(a_.bound, sigma), chord_b = chordFromAbove(b_.bound, sigma);
        const double reach = a_.bound.displacementAt(sigma, chord_a) + b_.bound.displacementAt(sigma, chord_b);
        // Rounding of the sines and square roots: a few ulps of the terms.
        const double lower = e.lower - reach - 1e-12 * (e.lower + reach);
        if (lower > plain.lower) plain = Recall{lower, e.lower, Vec3::Zero()};
        if (e.gap > 0) {
          const double loss = e.slab_a.displacementAt(sigma, chord_a) + e.slab_b.displacementAt(sigma, chord_b);
          const double gap = e.gap - loss - 1e-12 * (e.gap + loss);
          if (gap > slab.lower) slab = Recall{gap, e.gap, e.direction, &e.slab_a, &e.slab_b};
        }
      }
    }
  }

  /// 2 |sin(σ|ω|/2)| (MotionBound::chord) from above, for the σ of about k periods that
  /// recall looks at: the angle y = σ|ω|/2 is reduced to r = |y − mπ| ≤ π/2, and for r ≤ 1/2
  /// the chord 2 sin r is bounded by the polynomial of chord_bound.hpp (relative excess
  /// below 1e-11), so the usual recall needs no sine. The rounding of y and of the reduction moves r by less than 1e-15 (y + 1) (a few
  /// ulps of y and of mπ), and the chord (2-Lipschitz in the angle) by less than twice that,
  /// which is added.
  static double chordFromAbove(const MotionBound& m, double sigma) {
    if (!(m.eta > 0)) return 0.0;
    constexpr double kPi = 3.14159265358979323846;
    const double y = 0.5 * std::abs(sigma) * m.omega;
    const double rounding = 2e-15 * (y + 1.0);
    const double turns = static_cast<double>(static_cast<std::int64_t>(y / kPi + 0.5));  // y ≥ 0: rounds
    const double r = std::abs(y - turns * kPi);
    if (!(r <= 0.5)) return 2.0 * std::abs(std::sin(y)) + rounding;
    return chordPolynomial(2.0 * r) + rounding;  // 2 sin r = the chord of the angle 2r
  }

 private:
  struct Entry {
    double t, lower, gap;
    Vec3 direction;
    MotionBound slab_a, slab_b;  // the bounds projected on `direction` (when gap > 0)
  };
  // A slot of the ring, left uninitialised until written: the loop builds a recall for every
  // query, and initialising 512 entries (57 KB) cost ≈ 0.3 µs, a sixth of a box–box query.
  // record() constructs an entry in place; entries need no destruction.
  union Slot {
    Slot() {}
    Entry entry;
  };
  static_assert(std::is_trivially_destructible<Entry>::value, "slots are overwritten without destruction");
  static constexpr int kCapacity = 512;
  static constexpr int kTurnsBack = 4;
  // The j-th entry recorded in this query (j ≥ recorded_ − size_: still in the ring).
  const Entry& entry(std::int64_t j) const { return entries_[static_cast<std::uint64_t>(j) % kCapacity].entry; }

  SlabMotion a_, b_;
  double period_ = 0.0;
  int size_ = 0;                      // entries in the ring
  std::int64_t recorded_ = 0;         // entries recorded in all
  std::int64_t cursor_[kTurnsBack] = {-1, -1, -1, -1};  // recall's last entry at or before t − k periods
  Slot entries_[kCapacity];
};

}  // namespace cdist::ccd::detail
