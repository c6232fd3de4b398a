// The per-pair conservative-advancement loop of cdist::robot_ccd (ccd/robot/advance.hpp)
// driven directly, with an exact-distance stand-in, to reach the branch that the real
// distances of these scenes never take: the computed distance exceeds δ but no certified
// lower bound exceeds δ/2, so the pair cannot step and must be reported unresolved at once
// (a possible collision), never free.
#include <cdist/ccd/robot_ccd.hpp>
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "advance.hpp"
#include "robot_ccd_test_util.hpp"

using namespace cdist;
using namespace cdist::robot_ccd_test;
using ccd::CcdChecker;
using ccd::CcdStatus;
using ccd::RobotCcd;
using ccd::RobotCcdOptions;
using ccd::Separation;
namespace loop = ccd::detail::robot_loop;

namespace {

// The 0.1 m cube as a mesh without its far (+x) face: not a closed convex surface, so the
// loop cannot decide contact on the hulls alone and must ask the exact distance.
std::vector<ccd::Obstacle> openCube(const Pose& pose) {
  Mesh m = boxMesh(Vec3::Constant(0.1));
  std::vector<std::array<std::uint32_t, 3>> kept;
  for (const auto& t : m.triangles)
    if (!(m.vertices[t[0]].x() > 0 && m.vertices[t[1]].x() > 0 && m.vertices[t[2]].x() > 0)) kept.push_back(t);
  m.triangles = kept;
  return {{ccd::Body::mesh(m), pose, "open cube"}};
}

// The planar chain with its tip link (link3, reaching x = 1.3 at q = 0) `gap` short of a
// 0.1 m cube on the x axis; the segment turns the first joint by 0.5 rad. `closed`: the
// cube is a box primitive (both bodies convex: the hulls decide), else an open mesh.
struct TipScene {
  explicit TipScene(double gap, bool closed = true)
      : model(planarChain()),
        ccd(model, closed ? ccdObstacles({{Vec3::Constant(0.1), at(1.3 + 0.05 + gap, 0, 0.1)}})
                          : openCube(at(1.3 + 0.05 + gap, 0, 0.1))),
        unit(3, 0, -1, 0, CcdChecker(ccd.linkShapes(3)[0].body, ccd.environment()[0].body)),
        ws(ccd.makeWorkspace()) {}
  robot::RobotModel model;
  RobotCcd ccd;
  RobotCcd::Impl::Unit unit;
  RobotCcd::Workspace ws;
  const double q0[3] = {0, 0, 0};
  const double q1[3] = {0.5, 0, 0};
};

// A workspace holds its robot's segment bounds: another robot's would let the loop step by
// that robot's η (a colliding segment came out free, or the query read past its arrays).
TEST(RobotCcdLoop, AWorkspaceOfAnotherRobotIsRefused) {
  TipScene near(0.01), other(0.02);
  const double q0[3] = {0, 0, 0}, q1[3] = {0.5, 0, 0};
  EXPECT_NO_THROW(near.ccd.query(q0, q1, near.ws));
  RobotCcd::Workspace own(near.ccd.robotDisp());  // built on the same robot: fine
  EXPECT_NO_THROW(near.ccd.query(q0, q1, own));
  try {
    near.ccd.query(q0, q1, other.ws);
    ADD_FAILURE() << "accepted another robot's workspace";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
    EXPECT_NE(std::string(e.what()).find("made for another robot"), std::string::npos) << e.what();
  }
}

TEST(RobotCcdLoop, LooseLowerBoundCannotStepAndIsUnresolvedAtOnce) {
  const RobotCcdOptions options;  // δ = 1e-4
  const double delta = options.tolerance;
  TipScene scene(0.3 * delta, /*closed=*/false);
  // A distance whose value says "more than δ" but whose certified lower bound is 0.2 δ (as a
  // GJK path with a loose certificate can): with the hulls' slab at 0.3 δ and the balls
  // looser still, nothing certifies δ/2, so no step is allowed.
  int calls = 0;
  auto loose = [&](const Pose&, const Pose&, bool) {
    ++calls;
    Separation s;
    s.upper = 1.5 * delta;
    s.lower = 0.2 * delta;
    return s;
  };
  loop::Counters count;
  loop::Witness closest;
  const loop::LoopEnd end = loop::advance(scene.ccd, scene.unit, scene.q0, scene.q1, scene.ws.bound, options, 1.0,
                                          count, closest, loose);
  EXPECT_EQ(end.status, CcdStatus::Unresolved);
  EXPECT_EQ(end.time, 0.0);  // the last time proven safe
  EXPECT_EQ(calls, 1);       // reported at once, no spinning
  EXPECT_EQ(count.distance_calls, 1);
  EXPECT_EQ(count.iterations, 1);
  EXPECT_EQ(count.slab_checks, 0);
  EXPECT_EQ(end.contact.link, 3);
  EXPECT_EQ(end.contact.obstacle, 0);

  // The same scene with the real distance (0.3 δ ≤ δ): initial contact.
  const auto r = scene.ccd.query(std::vector<double>{0, 0, 0}, std::vector<double>{0.5, 0, 0}, options);
  EXPECT_EQ(r.status, CcdStatus::InitialContact);
}

TEST(RobotCcdLoop, HonestDistanceStepsOnTheHullsFarFromContact) {
  // The tip's arc (radius ≤ 1.3003 m about joint 1) stays 5 cm inside the cube's near face
  // (x = 1.35 at y = 0): the hulls' slab (exact for two boxes) or the balls carry every
  // turn, and no exact distance is computed at all.
  const RobotCcdOptions options;
  TipScene scene(0.05);
  int calls = 0;
  auto counted = [&](const Pose& qa, const Pose& qb, bool containment) {
    ++calls;
    return scene.unit.distance(qa, qb, containment);
  };
  loop::Counters count;
  loop::Witness closest;
  const loop::LoopEnd end = loop::advance(scene.ccd, scene.unit, scene.q0, scene.q1, scene.ws.bound, options, 1.0,
                                          count, closest, counted);
  EXPECT_EQ(end.status, CcdStatus::Free);
  EXPECT_EQ(calls, count.distance_calls);
  EXPECT_GT(count.slab_checks + count.ball_checks, 0);
  EXPECT_EQ(count.distance_calls, 0);
}

}  // namespace

namespace {

TEST(RobotCcdLoop, TwoConvexBodiesAreDecidedOnTheHullsAlone) {
  // Box link against box obstacle 0.3 δ apart: GJK's iterate is the boxes' distance, so the
  // loop reports the contact without an exact distance (the stand-in would say "far").
  const RobotCcdOptions options;
  TipScene scene(0.3 * options.tolerance);
  int calls = 0;
  auto far = [&](const Pose&, const Pose&, bool) {
    ++calls;
    Separation s;
    s.upper = s.lower = 1.0;
    return s;
  };
  loop::Counters count;
  loop::Witness closest;
  const loop::LoopEnd end = loop::advance(scene.ccd, scene.unit, scene.q0, scene.q1, scene.ws.bound, options, 1.0,
                                          count, closest, far);
  EXPECT_EQ(end.status, CcdStatus::InitialContact);
  EXPECT_EQ(calls, 0);
  EXPECT_NEAR(end.contact.distance, 0.3 * options.tolerance, 1e-3 * options.tolerance);
  EXPECT_NEAR((end.contact.b - end.contact.a).norm(), end.contact.distance, 1e-3 * options.tolerance);
}

}  // namespace
