#pragma once
// Internal to cdist::robot_ccd: what RobotCcd caches — one rigid checker per (link element,
// obstacle) pair and per (element, element) pair of each self-collision pair.
#include <cdist/ccd/robot_ccd.hpp>

#include <vector>

namespace cdist::ccd {

struct RobotCcd::Impl {
  /// One loop of the query: a link against the environment (other = −1) or a link pair.
  struct Unit {
    int link = -1;
    int other = -1;
    /// Checkers, element-major: for the environment shapes(link) × obstacles; for a pair
    /// shapes(link) × shapes(other).
    std::vector<CcdChecker> checkers;
  };
  /// Environment units first (links from the tip towards the base: the tip moves most), then
  /// the self-collision pairs.
  std::vector<Unit> units;
};

}  // namespace cdist::ccd
