#pragma once
// Helpers of the robot CCD tests: a planar chain built in code, box obstacles for both the
// checker under test and the ground truth, random edges within limits, and the check that a
// CCD answer agrees with the ground truth.
#include <cdist/ccd/robot_ccd.hpp>
#include <cdist/robot/robot_model.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "random_joints.hpp"
#include "robot_truth.hpp"

namespace cdist::robot_ccd_test {

constexpr double kPi = 3.14159265358979323846;

inline Pose at(double x, double y, double z) {
  Pose p = Pose::Identity();
  p.translation() = Vec3(x, y, z);
  return p;
}

/// A planar arm: a fixed base box, then `lengths.size()` links, each a box of that length
/// (cross-section width × width) along its x axis, joined by revolute joints about z with
/// limits ±lim; link i's joint sits at the end of link i − 1. All links at height 0.1.
inline robot::RobotModel planarChain(const std::vector<double>& lengths = {0.5, 0.5, 0.3}, double lim = kPi,
                                     double width = 0.05) {
  std::vector<robot::Link> links(lengths.size() + 1);
  std::vector<robot::Joint> joints;
  links[0].name = "base";
  robot::addCollisionShape(links[0], {robot::ShapeType::Box, at(0, 0, 0.05), Vec3(0.1, 0.1, 0.1), {}});
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    robot::Link& l = links[i + 1];
    l.name = "link" + std::to_string(i + 1);
    robot::addCollisionShape(l, {robot::ShapeType::Box, at(0.5 * lengths[i], 0, 0), Vec3(lengths[i], width, width), {}});
    robot::Joint j;
    j.name = "j" + std::to_string(i + 1);
    j.type = robot::JointType::Revolute;
    j.parent_link = int(i);
    j.child_link = int(i + 1);
    j.origin = i == 0 ? at(0, 0, 0.1) : at(lengths[i - 1], 0, 0);
    j.axis = Vec3::UnitZ();
    j.lower = -lim;
    j.upper = lim;
    joints.push_back(j);
  }
  return robot::RobotModel(std::move(links), std::move(joints), "planar chain");
}

/// A box obstacle, for both sides.
struct BoxObstacle {
  Vec3 size;
  Pose pose;
};

inline std::vector<ccd::Obstacle> ccdObstacles(const std::vector<BoxObstacle>& boxes) {
  std::vector<ccd::Obstacle> out;
  for (std::size_t i = 0; i < boxes.size(); ++i)
    out.push_back({ccd::Body::box(boxes[i].size), boxes[i].pose, "box" + std::to_string(i)});
  return out;
}

inline std::vector<TruthObstacle> truthObstacles(const std::vector<BoxObstacle>& boxes) {
  std::vector<TruthObstacle> out;
  for (const auto& b : boxes) out.push_back({boxMesh(b.size), b.pose});
  return out;
}

/// Tally of a suite's outcomes.
struct Tally {
  int contact = 0, free = 0, ambiguous = 0;
};

/// Checks one CCD answer against the ground truth (touch = δ / 10):
///  - the truth finds a touch → ours collides, and not later than the truth's touching time;
///  - ours reports Contact → the link really is within δ (FCL) at toc;
///  - ours reports Free → the truth finds no touch;
///  - the truth certifies a distance > 2δ all along → ours is Free.
inline void expectAgrees(const ccd::RobotCcdResult& ours, const TruthScene& truth, const std::vector<double>& q0,
                         const std::vector<double>& q1, double delta,
                         const std::vector<std::pair<int, int>>& pairs, Tally& tally, const std::string& what) {
  const TruthAnswer t = truth.firstTouch(q0, q1, delta / 10, pairs);
  EXPECT_NE(ours.status, ccd::CcdStatus::Unresolved) << what;
  if (t.touches) {
    ++tally.contact;
    EXPECT_TRUE(ours.collides) << what << ": truth touches at " << t.first << " (link " << t.link << ")";
    if (ours.collides) {
      EXPECT_LE(ours.toc, t.first + 1e-12) << what << ": toc later than the truth";
    }
  } else if (t.min_lower > 2 * delta) {
    ++tally.free;
    EXPECT_EQ(ours.status, ccd::CcdStatus::Free) << what << ": truth is free with margin " << t.min_lower;
  } else {
    ++tally.ambiguous;
  }
  if (ours.status == ccd::CcdStatus::Contact || ours.status == ccd::CcdStatus::InitialContact) {
    std::vector<double> q(q0.size());
    for (std::size_t i = 0; i < q.size(); ++i) q[i] = q0[i] + ours.toc * (q1[i] - q0[i]);
    ASSERT_GE(ours.link, 0) << what;
    const double d = truth.distance(q, ours.link, ours.other_link);
    EXPECT_LE(d, delta * (1 + 1e-6) + 1e-9) << what << ": reported contact, but the link is " << d << " away";
    // Witness points are meaningful when the bodies do not overlap (always so at a Contact).
    if (ours.status == ccd::CcdStatus::Contact) {
      EXPECT_LE((ours.point_a - ours.point_b).norm(), delta * (1 + 1e-6) + 1e-9) << what;
    }
  }
}

/// Queries the edge with both bound forms (limits unchecked) and checks each answer against
/// the truth (expectAgrees, with the checker's self pairs); the chord form's outcome is added
/// to `tally`. Returns the two results, chord first.
inline std::pair<ccd::RobotCcdResult, ccd::RobotCcdResult> expectBothFormsAgree(
    const ccd::RobotCcd& ccd, const TruthScene& truth, const std::vector<double>& q0, const std::vector<double>& q1,
    Tally& tally, const std::string& what) {
  ccd::RobotCcdResult results[2];
  for (int form = 0; form < 2; ++form) {
    ccd::RobotCcdOptions options;
    options.bound = form == 0 ? robot::BoundForm::Chord : robot::BoundForm::Trajectory;
    options.check_limits = false;
    results[form] = ccd.query(q0, q1, options);
    Tally ignored;
    expectAgrees(results[form], truth, q0, q1, options.tolerance, ccd.selfPairs(), form == 0 ? tally : ignored,
                 what + (form == 0 ? " (chord)" : " (trajectory)"));
  }
  return {results[0], results[1]};
}

}  // namespace cdist::robot_ccd_test
