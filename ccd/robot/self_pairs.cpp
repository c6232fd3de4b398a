// The default self-collision pairs of a robot (SelfCollisionSetup): every pair of links with
// geometry, minus links that never move relative to each other, minus adjacent links, minus
// the user's skips, plus the user's checks.
#include <cdist/ccd/robot_ccd.hpp>
#include <cdist/error.hpp>

#include <algorithm>
#include <set>

namespace cdist::ccd {

namespace {

using robot::JointType;
using robot::RobotModel;

int linkNamed(const RobotModel& model, const std::string& name) {
  const int k = model.linkIndex(name);
  if (k < 0)
    throw Error(ErrorCode::InvalidArgument, model.sourceName() + ": self-collision pair names link '" + name +
                                                "', which the robot does not have");
  return k;
}

std::pair<int, int> ordered(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

// The parent link of k, or −1 for the root.
int parentLink(const RobotModel& model, int k) {
  const int j = model.links()[k].parent_joint;
  return j < 0 ? -1 : model.joints()[j].parent_link;
}

// True if some non-fixed joint lies on the tree path between links a and b.
bool movesRelative(const RobotModel& model, int a, int b) {
  // Links are ordered parent before child, so the deeper index walks up first.
  bool moving = false;
  while (a != b) {
    int& deeper = a > b ? a : b;
    const int j = model.links()[deeper].parent_joint;
    if (model.joints()[j].type != JointType::Fixed) moving = true;
    deeper = model.joints()[j].parent_link;
  }
  return moving;
}

}  // namespace

std::vector<std::pair<int, int>> selfCollisionPairs(const RobotModel& model, const SelfCollisionSetup& setup) {
  // A pair of one link with itself is never checked: naming one is a mistake, not a no-op.
  auto pairOf = [&](const std::pair<std::string, std::string>& p) {
    if (p.first == p.second)
      throw Error(ErrorCode::InvalidArgument,
                  model.sourceName() + ": self-collision pair names link '" + p.first + "' twice");
    return ordered(linkNamed(model, p.first), linkNamed(model, p.second));
  };
  std::set<std::pair<int, int>> skip, check;
  for (const auto& p : setup.skip) skip.insert(pairOf(p));
  for (const auto& p : setup.check) check.insert(pairOf(p));
  const int n = int(model.links().size());
  auto hasGeometry = [&](int k) { return !model.links()[k].points.empty(); };
  // Nearest ancestor with geometry (links without geometry are looked through).
  std::vector<int> geometric_parent(n, -1);
  for (int k = 0; k < n; ++k) {
    int p = parentLink(model, k);
    while (p >= 0 && !hasGeometry(p)) p = parentLink(model, p);
    geometric_parent[k] = p;
  }
  std::vector<std::pair<int, int>> pairs;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      if (!hasGeometry(a) || !hasGeometry(b) || a == b) continue;
      const std::pair<int, int> key{a, b};
      if (skip.count(key)) continue;
      if (!movesRelative(model, a, b)) continue;
      if (!check.count(key) && setup.skip_adjacent && (geometric_parent[a] == b || geometric_parent[b] == a)) continue;
      pairs.push_back(key);
    }
  return pairs;
}

void applySrdf(SelfCollisionSetup& setup, const robot::SrdfCollisions& srdf, const RobotModel& model) {
  std::set<std::pair<int, int>> enabled, disabled;
  for (const auto& p : srdf.enabled) enabled.insert(ordered(linkNamed(model, p.first), linkNamed(model, p.second)));
  for (const auto& p : srdf.disabled) disabled.insert(ordered(linkNamed(model, p.first), linkNamed(model, p.second)));
  for (const auto& p : srdf.disabled) setup.skip.push_back(p);
  for (const std::string& name : srdf.disabled_default) {
    const int a = linkNamed(model, name);
    for (int b = 0; b < int(model.links().size()); ++b)
      if (b != a && !enabled.count(ordered(a, b))) setup.skip.emplace_back(name, model.links()[b].name);
  }
  for (const auto& p : srdf.enabled)
    if (!disabled.count(ordered(linkNamed(model, p.first), linkNamed(model, p.second)))) setup.check.push_back(p);
}

}  // namespace cdist::ccd
