#pragma once
// Internal to cdist::robot_ccd: what RobotCcd caches — one rigid checker per (link element,
// obstacle) pair and per (element, element) pair of each self-collision pair.
#include <cdist/ccd/robot_ccd.hpp>

#include <vector>

namespace cdist::ccd {

struct RobotCcd::Impl {
  /// One loop of the query: one collision element of a link against one obstacle
  /// (other = −1) or against one element of another link (self-collision).
  struct Unit {
    int link = -1;      ///< the moving link
    int element = 0;    ///< index into linkShapes(link)
    int other = -1;     ///< self-collision: the other link; −1: an obstacle
    int target = 0;     ///< index into environment() (other = −1) or linkShapes(other)
    CcdChecker checker; ///< the pair's distances
  };
  /// Environment units first (links from the tip towards the base: the tip moves most), then
  /// the self-collision pairs.
  std::vector<Unit> units;
};

}  // namespace cdist::ccd
