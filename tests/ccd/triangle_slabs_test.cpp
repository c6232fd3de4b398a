// The near triangle pairs' slabs (ccd/src/triangle_slabs.hpp): the step they allow keeps two
// meshes δ/2 apart, checked by sampling; and the loop that uses them agrees with the ground
// truth on bodies sliding and spinning just above bumpy ground.
#include <cdist/ccd/ccd.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>

#include "body_impl.hpp"
#include "ground_truth.hpp"
#include "test_helpers.hpp"
#include "triangle_slabs.hpp"

namespace cdist::ccd {
namespace {

using testing::kPi;

// A closed blob: a UV sphere of radius about r with a jittered surface (non-convex).
Mesh blob(std::mt19937_64& rng, double r) {
  std::uniform_real_distribution<double> jitter(0.85, 1.1);
  const int rings = 8, sectors = 12;
  Mesh m;
  m.vertices.emplace_back(0, 0, r * jitter(rng));
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < sectors; ++j) {
      const double th = kPi * i / rings, ph = 2 * kPi * j / sectors, s = r * jitter(rng);
      m.vertices.emplace_back(s * std::sin(th) * std::cos(ph), s * std::sin(th) * std::sin(ph), s * std::cos(th));
    }
  m.vertices.emplace_back(0, 0, -r * jitter(rng));
  const auto south = static_cast<std::uint32_t>(m.vertices.size() - 1);
  auto ring = [&](int i, int j) { return static_cast<std::uint32_t>(1 + (i - 1) * sectors + (j % sectors)); };
  for (int j = 0; j < sectors; ++j) {
    m.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
    m.triangles.push_back({south, ring(rings - 1, j + 1), ring(rings - 1, j)});
    for (int i = 1; i + 1 < rings; ++i) {
      m.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  return m;
}

// A scene of the blob moving just above the ground: mostly along it, turning at `spin` rad
// per unit of τ about a random axis (mostly the vertical unless `tumble`), sometimes with the
// ground moving too. The centre of rotation is the blob's centre, or beside it (below).
struct SlideScene {
  Pose blob_start, ground_start = Pose::Identity();
  Vec3 center, velocity, angular;
  Vec3 ground_velocity = Vec3::Zero(), ground_angular = Vec3::Zero();
};

SlideScene slideScene(std::mt19937_64& rng, const Body& blob_body, const Body& ground, double gap, double speed,
                      double spin, bool ground_moves, bool tumble) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SlideScene s;
  Pose start = makePose(Vec3(0.6 * u(rng), 0.6 * u(rng), 0.5), u(rng), u(rng), u(rng), u(rng));
  s.blob_start = testing::placedAbove(blob_body, ground, start, gap);
  s.center = s.blob_start.translation();
  s.velocity = speed * Vec3(u(rng), u(rng), 0.05 * u(rng));
  // About the vertical (a top), or any axis (rolling, tumbling): then the rotation moves the
  // near points along the normal, which the slabs must count.
  // Every third tumbling scene turns about a horizontal axis through a point 0.5 to the side
  // (a lever): the near points then move along the ground's normal at about 0.5 |ω|.
  const Vec3 axis = tumble ? testing::randomVec(rng) : Vec3(0.2 * u(rng), 0.2 * u(rng), 1.0);
  s.angular = spin * axis.normalized() * (u(rng) > 0 ? 1 : -1);
  if (tumble && u(rng) < -1.0 / 3) {
    const Vec3 side = Vec3(u(rng), u(rng), 0).normalized();
    s.center += 0.5 * side;
    s.angular = spin * Vec3::UnitZ().cross(side) * (u(rng) > 0 ? 1 : -1);
  }
  if (ground_moves) {
    s.ground_velocity = 0.3 * speed * Vec3(u(rng), u(rng), 0.0);
    s.ground_angular = Vec3(0, 0, 0.2 * spin * u(rng));
  }
  return s;
}

TEST(TriangleSlabs, StepKeepsTheMeshesHalfTheToleranceApart) {
  std::mt19937_64 rng(41);
  const Mesh ground_mesh = testing::bumpyGround(16, 2.5, 0.06), blob_mesh = blob(rng, 0.3);
  const Body ground = Body::mesh(ground_mesh), body = Body::mesh(blob_mesh);
  const double delta = 1e-4;
  int improved = 0, checked = 0;
  for (int k = 0; k < 64; ++k) {
    const double gaps[] = {2 * delta, 5e-4, 2e-3, 1e-2};
    const SlideScene s =
        slideScene(rng, body, ground, gaps[k % 4], 0.05 + 0.2 * (k % 3), 0.5 * (k % 5), k % 4 == 3, k % 2 == 1);
    const Motion ma = Motion::linearAngular(s.blob_start, s.center, s.velocity, s.angular);
    const Motion mb = s.ground_velocity.squaredNorm() > 0
                          ? Motion::linearAngular(s.ground_start, Vec3::Zero(), s.ground_velocity, s.ground_angular)
                          : Motion::stationary(s.ground_start);
    const MotionBound ba = motionBound(body, ma), bb = motionBound(ground, mb);
    const detail::SlabMotion sa(ba, ma), sb(bb, mb);
    for (BoundKind kind : {BoundKind::Displacement, BoundKind::Trajectory}) {
      detail::TriangleSlabQuery q;
      q.bound_a = &ba, q.bound_b = &bb, q.slab_a = &sa, q.slab_b = &sb;
      q.kind = kind, q.delta = delta, q.margin = 1e-12;
      q.floor = 1e-9, q.target = 1.0, q.max_leaf_pairs = 1 << 20;
      const detail::TriangleSlabStep step =
          detail::triangleSlabStep(*body.impl().triangles, ma.start(), *ground.impl().triangles, mb.start(), q);
      ASSERT_GE(step.step, q.floor);
      ASSERT_LE(step.step, q.target);
      if (!step.improved) continue;
      ++improved;
      // The promise: δ/2 apart at every time of the step. Dense samples, the end included.
      for (int i = 1; i <= 200; ++i) {
        const double tau = step.step * i / 200.0;
        const double d = testing::fclReferenceDistance(body, ma.poseAt(tau), ground, mb.poseAt(tau));
        ++checked;
        ASSERT_GE(d, 0.5 * delta - 1e-9) << "scene " << k << " tau " << tau << " of step " << step.step;
      }
    }
  }
  // The slabs must do something on these scenes: most find a step above the floor.
  EXPECT_GT(improved, 60);
  EXPECT_GT(checked, 0);
}

// A box sliding 1e-3 above a flat floor towards a wall 0.75 ahead: the floor's slabs do not
// close at all, so the wall — further away than the plain step would ever look — sets the
// step, exactly its gap less δ/2.
TEST(TriangleSlabs, AWallAheadSetsTheStepOfABoxSlidingOnAFloor) {
  Mesh room;
  room.vertices = {Vec3(-2, -2, 0), Vec3(2, -2, 0), Vec3(2, 2, 0), Vec3(-2, 2, 0)};
  room.triangles = {{0, 1, 2}, {0, 2, 3}};
  const Mesh wall = testing::boxMesh(Vec3(0.1, 2, 1), Vec3(1.0, 0, 0.5));
  for (const auto& t : wall.triangles) {
    const auto base = static_cast<std::uint32_t>(room.vertices.size());
    for (int i = 0; i < 3; ++i) room.vertices.push_back(wall.vertices[t[static_cast<std::size_t>(i)]]);
    room.triangles.push_back({base, base + 1, base + 2});
  }
  const double delta = 1e-4, gap = 1e-3;
  const Body box = Body::mesh(testing::boxMesh(Vec3(0.4, 0.4, 0.4))), ground = Body::mesh(room);
  const Motion ma = Motion::linearAngular(testing::at(0, 0, 0.2 + gap), Vec3(0, 0, 0.2 + gap), Vec3(1, 0, 0), Vec3::Zero());
  const Motion mb = Motion::stationary(Pose::Identity());
  const MotionBound ba = motionBound(box, ma), bb = motionBound(ground, mb);
  const detail::SlabMotion sa(ba, ma), sb(bb, mb);
  detail::TriangleSlabQuery q;
  q.bound_a = &ba, q.bound_b = &bb, q.slab_a = &sa, q.slab_b = &sb;
  q.delta = delta, q.margin = 1e-12, q.floor = 1e-9, q.target = 1.0, q.max_leaf_pairs = 1 << 20;
  const detail::TriangleSlabStep step =
      detail::triangleSlabStep(*box.impl().triangles, ma.start(), *ground.impl().triangles, mb.start(), q);
  ASSERT_TRUE(step.improved);
  const double wall_gap = 0.95 - 0.2;
  EXPECT_LE(step.step, wall_gap - 0.5 * delta);
  EXPECT_GE(step.step, wall_gap - 0.5 * delta - 1e-9);
  // The plain step of the same distance is the floor gap's worth.
  EXPECT_LT(maxStep(ba, bb, BoundKind::Displacement, gap - 0.5 * delta, 1.0), 1e-3);
  EXPECT_NEAR(testing::fclReferenceDistance(box, ma.poseAt(step.step), ground, Pose::Identity()), 0.5 * delta, 1e-9);
}

TEST(TriangleSlabs, GivesUpAtTheFloorAndWithinThePairBudget) {
  std::mt19937_64 rng(42);
  const Body ground = Body::mesh(testing::bumpyGround(16, 2.5, 0.06)), body = Body::mesh(blob(rng, 0.3));
  const SlideScene s = slideScene(rng, body, ground, 1e-3, 0.2, 0.5, false, false);
  const Motion ma = Motion::linearAngular(s.blob_start, s.center, s.velocity, s.angular);
  const Motion mb = Motion::stationary(s.ground_start);
  const MotionBound ba = motionBound(body, ma), bb = motionBound(ground, mb);
  const detail::SlabMotion sa(ba, ma), sb(bb, mb);
  detail::TriangleSlabQuery q;
  q.bound_a = &ba, q.bound_b = &bb, q.slab_a = &sa, q.slab_b = &sb;
  q.delta = 1e-4, q.margin = 1e-12, q.floor = 1e-9, q.target = 1.0, q.max_leaf_pairs = 1 << 20;
  const auto& ta = *body.impl().triangles;
  const auto& tb = *ground.impl().triangles;
  const detail::TriangleSlabStep free_run = detail::triangleSlabStep(ta, ma.start(), tb, mb.start(), q);
  ASSERT_TRUE(free_run.improved);
  ASSERT_GT(free_run.leaf_pairs, 2);
  // A floor above what the slabs allow: the floor comes back, not improved.
  q.floor = 1.5 * free_run.step;
  q.target = 1.0;
  const detail::TriangleSlabStep floored = detail::triangleSlabStep(ta, ma.start(), tb, mb.start(), q);
  EXPECT_FALSE(floored.improved);
  EXPECT_EQ(floored.step, q.floor);
  // Fewer pairs allowed than the search needs: it stops there, at the floor.
  q.floor = 1e-9, q.max_leaf_pairs = 2;
  const detail::TriangleSlabStep capped = detail::triangleSlabStep(ta, ma.start(), tb, mb.start(), q);
  EXPECT_FALSE(capped.improved);
  EXPECT_EQ(capped.step, q.floor);
  EXPECT_LE(capped.leaf_pairs, 2);
}

// The loop with the slabs (the default) and without, against the ground truth: bodies sliding
// and spinning 2e-4 … 1e-2 above bumpy ground (free, or running into a bump), the ground
// sometimes moving too.
TEST(TriangleSlabs, SlidingOverBumpyGroundAgreesWithTheGroundTruth) {
  std::mt19937_64 rng(43);
  const Mesh ground_mesh = testing::bumpyGround(16, 2.5, 0.06), blob_mesh = blob(rng, 0.3);
  const Body ground = Body::mesh(ground_mesh), body = Body::mesh(blob_mesh);
  const CcdChecker checker(body, ground);
  int hits = 0, frees = 0, slab_steps = 0, turns_with = 0, turns_without = 0;
  for (int k = 0; k < 36; ++k) {
    const double gaps[] = {2e-4, 1e-3, 1e-2};
    const SlideScene s =
        slideScene(rng, body, ground, gaps[k % 3], 0.1 + 0.3 * (k % 4), 1.5 * (k % 3), k % 5 == 4, k % 2 == 1);
    truth::TruthScene ts;
    ts.a = truth::meshBody(blob_mesh), ts.a.pose = s.blob_start;
    ts.a.motion = truth::linearAngularMotion(s.center, s.velocity, s.angular);
    ts.b = truth::meshBody(ground_mesh), ts.b.pose = s.ground_start;
    const bool ground_moves = s.ground_velocity.squaredNorm() > 0;
    ts.b.motion = ground_moves ? truth::linearAngularMotion(Vec3::Zero(), s.ground_velocity, s.ground_angular)
                               : truth::staticMotion();
    const truth::TruthResult tr = truth::groundTruth(ts);
    const Motion ma = Motion::linearAngular(s.blob_start, s.center, s.velocity, s.angular);
    const Motion mb = ground_moves ? Motion::linearAngular(s.ground_start, Vec3::Zero(), s.ground_velocity, s.ground_angular)
                                   : Motion::stationary(s.ground_start);
    (tr.collides ? hits : frees) += 1;
    for (BoundKind kind : {BoundKind::Displacement, BoundKind::Trajectory}) {
      for (bool slabs : {true, false}) {
        CcdOptions o;
        o.bound = kind;
        o.triangle_slabs = slabs;
        const CcdResult r = checker.query(ma, mb, o);
        (slabs ? turns_with : turns_without) += r.iterations;
        slab_steps += r.triangle_slab_steps;
        ASSERT_NE(r.status, CcdStatus::Unresolved) << k;
        ASSERT_EQ(r.collides, tr.collides) << "scene " << k << " slabs " << slabs;
        if (r.collides) {
          EXPECT_LE(r.toc, tr.toc_hi) << k;
          EXPECT_LE(truth::separationAt(ts, r.toc, nullptr), o.tolerance + 1e-9) << k;
        }
        if (!slabs) {
          EXPECT_EQ(r.triangle_slab_steps, 0);
        }
      }
    }
  }
  EXPECT_GT(hits, 3);
  EXPECT_GT(frees, 3);
  EXPECT_GT(slab_steps, 0);
  // What the slabs are for (a count, not a time): fewer loop turns on these scenes.
  EXPECT_LT(turns_with, turns_without);
  std::printf("turns with slabs %d, without %d; hits %d, frees %d\n", turns_with, turns_without, hits, frees);
}

}  // namespace
}  // namespace cdist::ccd
