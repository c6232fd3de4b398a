#pragma once
// Internal to cdist::robot_ccd: what RobotCcd caches — one rigid checker per (link element,
// obstacle) pair and per (element, element) pair of each self-collision pair.
#include <cdist/ccd/robot_ccd.hpp>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "distance.hpp"  // ccd/src: the rigid layer's PairDistance

namespace cdist::ccd {

namespace detail {

/// Scales a floating joint's quaternions a and b (4 values each, both ends of a segment) by
/// one power of two (exact) to a largest component in [0.5, 1). The joint moves along
/// a + τ (b − a), whose rotations do not change when a and b are scaled alike; the squares
/// that the antiparallel test and the bounds form then neither underflow (1e-200) nor
/// overflow (1e200). All zero: unchanged.
inline void scaleQuaternionPair(double* a, double* b) {
  double largest = 0;
  for (int c = 0; c < 4; ++c) largest = std::max({largest, std::abs(a[c]), std::abs(b[c])});
  int exponent = 0;
  std::frexp(largest, &exponent);  // largest in [2^(exponent-1), 2^exponent)
  for (int c = 0; c < 4; ++c) a[c] = std::ldexp(a[c], -exponent), b[c] = std::ldexp(b[c], -exponent);
}

}  // namespace detail

struct RobotCcd::Impl {
  /// One loop of the query: one collision element of a link against one obstacle
  /// (other = −1) or against one element of another link (self-collision).
  struct Unit {
    int link = -1;      ///< the moving link
    int element = 0;    ///< index into linkShapes(link)
    int other = -1;     ///< self-collision: the other link; −1: an obstacle
    int target = 0;     ///< index into environment() (other = −1) or linkShapes(other)
    CcdChecker checker; ///< the pair's bodies and distance margin
    /// The pair's exact distance, called without the containment test after τ = 0 (which
    /// CcdChecker::separation always runs); it points into checker's bodies (shared, so they
    /// stay where they are when a Unit moves).
    detail::PairDistance distance;

    Unit(int link_in, int element_in, int other_in, int target_in, CcdChecker checker_in)
        : link(link_in), element(element_in), other(other_in), target(target_in), checker(std::move(checker_in)),
          distance(checker.a(), checker.b()) {}
  };
  /// Environment units first (links from the tip towards the base: the tip moves most; per
  /// link, element by element, each against every obstacle in turn), then the
  /// self-collision pairs.
  std::vector<Unit> units;
  /// An obstacle's bounding ball in the base frame, and its reach (PairDistance::marginBound).
  struct ObstacleBall {
    Vec3 centre;
    double radius = 0, reach = 0;
  };
  std::vector<ObstacleBall> obstacle_balls;  ///< one per environment() obstacle
};

}  // namespace cdist::ccd
