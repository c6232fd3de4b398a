// The near triangle pairs' slabs (ccd/src/triangle_slabs.hpp): the step they allow keeps two
// meshes δ/2 apart, checked by sampling; and the loop that uses them agrees with the ground
// truth on bodies sliding and spinning just above bumpy ground.
#include <cdist/ccd/ccd.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>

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

// The slabs' step for A moving by ma and B by mb, from τ = 0: two meshes, or a mesh and a
// primitive either way round.
detail::TriangleSlabStep slabStep(const Body& a, const Motion& ma, const Body& b, const Motion& mb, BoundKind kind,
                                  double delta, int max_leaf_pairs = 1 << 20) {
  const MotionBound ba = motionBound(a, ma), bb = motionBound(b, mb);
  const detail::SlabMotion sa(ba, ma), sb(bb, mb);
  detail::TriangleSlabQuery q;
  q.bound_a = &ba, q.bound_b = &bb, q.slab_a = &sa, q.slab_b = &sb;
  q.kind = kind, q.delta = delta, q.margin = 1e-12;
  q.floor = 1e-9, q.target = 1.0, q.max_leaf_pairs = max_leaf_pairs;
  const bool mesh_a = a.kind() == ShapeKind::Mesh, mesh_b = b.kind() == ShapeKind::Mesh;
  if (mesh_a && mesh_b)
    return detail::triangleSlabStep(*a.impl().triangles, ma.start(), *b.impl().triangles, mb.start(), q);
  if (mesh_a) return detail::triangleShapeSlabStep(*a.impl().triangles, ma.start(), b.impl(), mb.start(), true, q);
  return detail::triangleShapeSlabStep(*b.impl().triangles, mb.start(), a.impl(), ma.start(), false, q);
}

// The promise, by dense sampling (the end included): δ/2 apart at every time of the step.
// Returns whether the step was above the floor.
bool checkStep(const Body& a, const Motion& ma, const Body& b, const Motion& mb, BoundKind kind, double delta,
               const std::string& what) {
  const detail::TriangleSlabStep step = slabStep(a, ma, b, mb, kind, delta);
  EXPECT_GE(step.step, 1e-9) << what;
  EXPECT_LE(step.step, 1.0) << what;
  if (!step.improved) return false;
  for (int i = 1; i <= 200; ++i) {
    const double tau = step.step * i / 200.0;
    const double d = testing::fclReferenceDistance(a, ma.poseAt(tau), b, mb.poseAt(tau));
    if (d < 0.5 * delta - 1e-9) {
      ADD_FAILURE() << what << ": distance " << d << " at tau " << tau << " of step " << step.step;
      return true;
    }
  }
  return true;
}

// Random sliding scenes of `body` over the ground (as A, or as B with the ground as A), both
// bounds: each step keeps them δ/2 apart. Returns how many steps were above the floor.
int checkSlidingSteps(const Body& body, const Body& ground, bool ground_first, int count, int seed) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  const double delta = 1e-4;
  int improved = 0;
  for (int k = 0; k < count; ++k) {
    const double gaps[] = {2 * delta, 5e-4, 2e-3, 1e-2};
    const SlideScene s =
        slideScene(rng, body, ground, gaps[k % 4], 0.05 + 0.2 * (k % 3), 0.5 * (k % 5), k % 4 == 3, k % 2 == 1);
    const Motion m_body = Motion::linearAngular(s.blob_start, s.center, s.velocity, s.angular);
    const Motion m_ground = s.ground_velocity.squaredNorm() > 0
                                ? Motion::linearAngular(s.ground_start, Vec3::Zero(), s.ground_velocity, s.ground_angular)
                                : Motion::stationary(s.ground_start);
    for (BoundKind kind : {BoundKind::Displacement, BoundKind::Trajectory}) {
      const std::string what = std::string(toString(body.kind())) + " scene " + std::to_string(k);
      improved += ground_first ? checkStep(ground, m_ground, body, m_body, kind, delta, what)
                               : checkStep(body, m_body, ground, m_ground, kind, delta, what);
    }
  }
  return improved;
}

TEST(TriangleSlabs, StepKeepsTheMeshesHalfTheToleranceApart) {
  std::mt19937_64 rng(41);
  const Body ground = Body::mesh(testing::bumpyGround(16, 2.5, 0.06)), body = Body::mesh(blob(rng, 0.3));
  // The slabs must do something on these scenes: most find a step above the floor.
  EXPECT_GT(checkSlidingSteps(body, ground, false, 64, 41), 60);
}

TEST(TriangleSlabs, StepKeepsAPrimitiveAndTheGroundHalfTheToleranceApart) {
  const Body ground = Body::mesh(testing::bumpyGround(16, 2.5, 0.06));
  int seed = 60;
  for (const Body& shape : {Body::box(Vec3(0.4, 0.3, 0.25)), Body::capsule(0.12, 0.4), Body::sphere(0.2),
                            Body::cylinder(0.15, 0.3)}) {
    for (bool ground_first : {false, true}) {
      SCOPED_TRACE(std::string(toString(shape.kind())) + (ground_first ? " as B" : " as A"));
      EXPECT_GT(checkSlidingSteps(shape, ground, ground_first, 24, seed++), 15);
    }
  }
}

// A box sliding 1e-3 above a flat floor towards a wall 0.75 ahead: the floor's slabs do not
// close at all, so the wall — further away than the plain step would ever look — sets the
// step, exactly its gap less δ/2. The box as a mesh and as a primitive, either way round.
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
  const double delta = 1e-4, gap = 1e-3, wall_gap = 0.95 - 0.2;
  const Body ground = Body::mesh(room);
  const Motion slide = Motion::linearAngular(testing::at(0, 0, 0.2 + gap), Vec3(0, 0, 0.2 + gap), Vec3(1, 0, 0), Vec3::Zero());
  const Motion still = Motion::stationary(Pose::Identity());
  for (const Body& box : {Body::mesh(testing::boxMesh(Vec3(0.4, 0.4, 0.4))), Body::box(Vec3(0.4, 0.4, 0.4))}) {
    for (bool ground_first : {false, true}) {
      SCOPED_TRACE(std::string(toString(box.kind())) + (ground_first ? " as B" : " as A"));
      const detail::TriangleSlabStep step = ground_first
                                                ? slabStep(ground, still, box, slide, BoundKind::Displacement, delta)
                                                : slabStep(box, slide, ground, still, BoundKind::Displacement, delta);
      ASSERT_TRUE(step.improved);
      EXPECT_LE(step.step, wall_gap - 0.5 * delta);
      EXPECT_GE(step.step, wall_gap - 0.5 * delta - 1e-9);
      EXPECT_NEAR(testing::fclReferenceDistance(box, slide.poseAt(step.step), ground, Pose::Identity()), 0.5 * delta,
                  1e-9);
    }
  }
  // The plain step of the same distance is the floor gap's worth.
  const Body box = Body::box(Vec3(0.4, 0.4, 0.4));
  EXPECT_LT(maxStep(motionBound(box, slide), motionBound(ground, still), BoundKind::Displacement, gap - 0.5 * delta, 1.0),
            1e-3);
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
  EXPECT_TRUE(capped.over_budget);
  EXPECT_EQ(capped.step, q.floor);
  EXPECT_LE(capped.leaf_pairs, 2);
  // The same for a primitive: the pair budget counts its triangles.
  const Body box = Body::box(Vec3(0.4, 0.3, 0.25));
  const SlideScene t = slideScene(rng, box, ground, 1e-3, 0.2, 0.5, false, false);
  const Motion mt = Motion::linearAngular(t.blob_start, t.center, t.velocity, t.angular);
  EXPECT_TRUE(slabStep(box, mt, ground, mb, BoundKind::Displacement, 1e-4).improved);
  const detail::TriangleSlabStep box_capped = slabStep(box, mt, ground, mb, BoundKind::Displacement, 1e-4, 1);
  EXPECT_TRUE(box_capped.over_budget);
  EXPECT_FALSE(box_capped.improved);
}

// The loop with the slabs (the default) and without, against the ground truth: `body` sliding
// and spinning 2e-4 … 1e-2 above bumpy ground (free, or running into a bump), the ground
// sometimes moving too; with `ground_first` the ground is the checker's body A. Returns the
// loop turns with and without the slabs, the truth's hits and frees, the slabs' steps.
struct SlidingTally {
  int turns_with = 0, turns_without = 0, hits = 0, frees = 0, slab_steps = 0;
};

SlidingTally checkSlidingAgainstTruth(const Body& body, const truth::TruthBody& body_truth, bool ground_first, int count,
                                      int seed) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  const Mesh ground_mesh = testing::bumpyGround(16, 2.5, 0.06);
  const Body ground = Body::mesh(ground_mesh);
  const CcdChecker checker = ground_first ? CcdChecker(ground, body) : CcdChecker(body, ground);
  int hits = 0, frees = 0, slab_steps = 0, turns_with = 0, turns_without = 0;
  for (int k = 0; k < count; ++k) {
    const double gaps[] = {2e-4, 1e-3, 1e-2};
    const SlideScene s =
        slideScene(rng, body, ground, gaps[k % 3], 0.1 + 0.3 * (k % 4), 1.5 * (k % 3), k % 5 == 4, k % 2 == 1);
    truth::TruthScene ts;
    truth::TruthBody& moving = ground_first ? ts.b : ts.a;
    truth::TruthBody& floor = ground_first ? ts.a : ts.b;
    moving = body_truth, moving.pose = s.blob_start;
    moving.motion = truth::linearAngularMotion(s.center, s.velocity, s.angular);
    floor = truth::meshBody(ground_mesh), floor.pose = s.ground_start;
    const bool ground_moves = s.ground_velocity.squaredNorm() > 0;
    floor.motion = ground_moves ? truth::linearAngularMotion(Vec3::Zero(), s.ground_velocity, s.ground_angular)
                                : truth::staticMotion();
    const truth::TruthResult tr = truth::groundTruth(ts);
    const Motion m_body = Motion::linearAngular(s.blob_start, s.center, s.velocity, s.angular);
    const Motion m_ground = ground_moves
                                ? Motion::linearAngular(s.ground_start, Vec3::Zero(), s.ground_velocity, s.ground_angular)
                                : Motion::stationary(s.ground_start);
    (tr.collides ? hits : frees) += 1;
    for (BoundKind kind : {BoundKind::Displacement, BoundKind::Trajectory}) {
      for (bool slabs : {true, false}) {
        CcdOptions o;
        o.bound = kind;
        o.triangle_slabs = slabs;
        const CcdResult r = ground_first ? checker.query(m_ground, m_body, o) : checker.query(m_body, m_ground, o);
        (slabs ? turns_with : turns_without) += r.iterations;
        slab_steps += r.triangle_slab_steps;
        EXPECT_NE(r.status, CcdStatus::Unresolved) << k;
        // Never free on a hit; a contact where the truth finds none only within δ.
        if (tr.collides) {
          EXPECT_TRUE(r.collides) << "scene " << k << " slabs " << slabs;
        } else if (r.collides) {
          EXPECT_LE(tr.min_distance, o.tolerance) << "scene " << k << " slabs " << slabs;
        }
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
  std::printf("turns with slabs %d, without %d; hits %d, frees %d\n", turns_with, turns_without, hits, frees);
  return {turns_with, turns_without, hits, frees, slab_steps};
}

TEST(TriangleSlabs, SlidingOverBumpyGroundAgreesWithTheGroundTruth) {
  std::mt19937_64 rng(43);
  const Mesh blob_mesh = blob(rng, 0.3);
  const SlidingTally t = checkSlidingAgainstTruth(Body::mesh(blob_mesh), truth::meshBody(blob_mesh), false, 36, 43);
  EXPECT_GT(t.hits, 3);
  EXPECT_GT(t.frees, 3);
  EXPECT_GT(t.slab_steps, 0);
  // What the slabs are for (a count, not a time): fewer loop turns on these scenes.
  EXPECT_LT(t.turns_with, t.turns_without);
}

// The same with each primitive gliding over the mesh ground, as A and as B.
TEST(TriangleSlabs, PrimitivesSlidingOverBumpyGroundAgreeWithTheGroundTruth) {
  struct Shape {
    Body body;
    truth::TruthBody truth;
  };
  const Shape shapes[] = {{Body::box(Vec3(0.4, 0.3, 0.25)), truth::boxBody(Vec3(0.4, 0.3, 0.25))},
                          {Body::capsule(0.12, 0.4), truth::capsuleBody(0.12, 0.4)},
                          {Body::sphere(0.2), truth::sphereBody(0.2)},
                          {Body::cylinder(0.15, 0.3), truth::cylinderBody(0.15, 0.3)}};
  SlidingTally all;
  int seed = 50;
  for (const Shape& shape : shapes) {
    for (bool ground_first : {false, true}) {
      SCOPED_TRACE(std::string(toString(shape.body.kind())) + (ground_first ? " as B" : " as A"));
      const SlidingTally t = checkSlidingAgainstTruth(shape.body, shape.truth, ground_first, 12, seed++);
      EXPECT_GT(t.slab_steps, 0);
      all.turns_with += t.turns_with, all.turns_without += t.turns_without, all.hits += t.hits, all.frees += t.frees;
    }
  }
  EXPECT_GT(all.hits, 8);
  EXPECT_GT(all.frees, 8);
  EXPECT_LT(all.turns_with, all.turns_without);
}

}  // namespace
}  // namespace cdist::ccd
