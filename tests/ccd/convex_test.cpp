// The convex fast paths of the CCD loop: closed convex meshes measured by their hulls
// (convex_surface.hpp), GJK's upper bound and slab direction (hull_gap.hpp), the motion
// bounds projected on a slab direction (slab_bound.hpp), and the loop on convex pairs
// against the ground truth (tests/ccd_truth), including degenerate cases.
#include <cdist/ccd/ccd.hpp>
#include <cdist/hull.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <random>
#include <vector>

#include "body_impl.hpp"
#include "convex_surface.hpp"
#include "ground_truth.hpp"
#include "hull_gap.hpp"
#include "slab_bound.hpp"
#include "test_helpers.hpp"

namespace cdist::ccd {
namespace {

using testing::boxMesh;
using testing::fclReferenceDistance;
using testing::kPi;
using testing::randomVec;

// The convex hull of `count` random points (a closed convex mesh, Qhull's triangulation).
Mesh hullMesh(std::mt19937_64& rng, int count, const Vec3& scale) {
  std::vector<Vec3> pts;
  for (int i = 0; i < count; ++i) pts.push_back(randomVec(rng).cwiseProduct(scale));
  const ConvexHull h = computeConvexHull(pts);
  Mesh m;
  m.vertices = h.vertices;
  m.triangles = h.facets;
  return m;
}

Pose at(const Vec3& p) {
  Pose q = Pose::Identity();
  q.translation() = p;
  return q;
}

bool isConvexSurface(const Mesh& m) { return Body::mesh(m).isClosedConvexMesh(); }

TEST(ConvexSurface, ClosedConvexMeshesAreRecognised) {
  std::mt19937_64 rng(1);
  EXPECT_TRUE(isConvexSurface(boxMesh(Vec3(1, 2, 3))));
  EXPECT_TRUE(isConvexSurface(testing::jaggedOctahedron(rng, 1.0)));
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(isConvexSurface(hullMesh(rng, 10 + 40 * k, Vec3(1, 0.5, 2))));
  // An unused vertex inside does not matter.
  Mesh extra = boxMesh(Vec3(1, 1, 1));
  extra.vertices.push_back(Vec3(0.1, 0, 0));
  EXPECT_TRUE(isConvexSurface(extra));
}

// Every triangle with its own three vertices, as STL files and many exporters store a mesh.
Mesh soupOf(const Mesh& m) {
  Mesh soup;
  for (const auto& t : m.triangles) {
    const std::uint32_t base = static_cast<std::uint32_t>(soup.vertices.size());
    for (std::uint32_t i : t) soup.vertices.push_back(m.vertices[i]);
    soup.triangles.push_back({base, base + 1, base + 2});
  }
  return soup;
}

// Subdivides every triangle into four (edge midpoints shared by both neighbours): a convex
// mesh whose new vertices lie inside faces and on edges of the hull, not at its corners.
Mesh subdivided(const Mesh& m) {
  Mesh out = m;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
  auto mid = [&](std::uint32_t i, std::uint32_t j) {
    const auto key = std::minmax(i, j);
    const auto it = midpoint.find(key);
    if (it != midpoint.end()) return it->second;
    out.vertices.push_back(0.5 * (m.vertices[i] + m.vertices[j]));
    return midpoint[key] = static_cast<std::uint32_t>(out.vertices.size() - 1);
  };
  out.triangles.clear();
  for (const auto& t : m.triangles) {
    const std::uint32_t ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
    out.triangles.push_back({t[0], ab, ca});
    out.triangles.push_back({ab, t[1], bc});
    out.triangles.push_back({ca, bc, t[2]});
    out.triangles.push_back({ab, bc, ca});
  }
  return out;
}

TEST(ConvexSurface, PrimitivesAreNotConvexMeshes) {
  EXPECT_FALSE(Body::box(Vec3(1, 1, 1)).isClosedConvexMesh());
  EXPECT_FALSE(Body::sphere(1).isClosedConvexMesh());
}

TEST(ConvexSurface, SoupsAndVerticesOnFacesAndEdgesAreRecognised) {
  std::mt19937_64 rng(4);
  const Mesh box = boxMesh(Vec3(1, 2, 3));
  EXPECT_TRUE(isConvexSurface(soupOf(box)));
  EXPECT_TRUE(isConvexSurface(subdivided(box)));
  EXPECT_TRUE(isConvexSurface(soupOf(subdivided(subdivided(box)))));
  for (int k = 0; k < 4; ++k) {
    const Mesh h = hullMesh(rng, 20 + 30 * k, Vec3(1, 0.5, 2));
    EXPECT_TRUE(isConvexSurface(soupOf(h)));
    EXPECT_TRUE(isConvexSurface(subdivided(h)));
  }
  // −0 and +0 are one coordinate.
  Mesh signed_zero = soupOf(boxMesh(Vec3(1, 1, 1), Vec3(0.5, 0.5, 0.5)));  // corners at 0 and 1
  for (std::size_t i = 0; i < 12; ++i)  // the copies in the first four triangles
    if (signed_zero.vertices[i].x() == 0.0) signed_zero.vertices[i].x() = -0.0;
  EXPECT_TRUE(isConvexSurface(signed_zero));
  // Soups that are not a cover stay general.
  Mesh open = soupOf(box);
  open.triangles.pop_back();
  EXPECT_FALSE(isConvexSurface(open));
  Mesh dented = soupOf(box);
  dented.vertices[0] *= 0.5;  // one copy of a corner moved inside
  EXPECT_FALSE(isConvexSurface(dented));
}

TEST(ConvexSurface, EverythingElseIsAGeneralMesh) {
  std::mt19937_64 rng(2);
  const Mesh box = boxMesh(Vec3(1, 1, 1));
  Mesh open = box;  // a hole
  open.triangles.pop_back();
  EXPECT_FALSE(isConvexSurface(open));
  Mesh flipped = box;  // one triangle facing inwards
  std::swap(flipped.triangles[3][0], flipped.triangles[3][1]);
  EXPECT_FALSE(isConvexSurface(flipped));
  Mesh twice = box;  // every face covered twice
  for (const auto& t : box.triangles) twice.triangles.push_back(t);
  EXPECT_FALSE(isConvexSurface(twice));
  Mesh dented = box;  // a vertex pushed in: not a hull vertex any more
  dented.vertices[0] *= 0.5;
  EXPECT_FALSE(isConvexSurface(dented));
  Mesh flat;  // a two-sided square: a flat hull
  flat.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  flat.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 2, 1}, {0, 3, 2}};
  EXPECT_FALSE(isConvexSurface(flat));
  Mesh split = box;  // an extra vertex in the middle of a face, the face fanned around it
  split.vertices.push_back(Vec3(0, 0, 0.5));
  split.triangles.pop_back(), split.triangles.pop_back();  // the z = + face {4,6,7},{4,7,5}
  const std::uint32_t c = 8;
  split.triangles.push_back({4, 6, c}), split.triangles.push_back({6, 7, c});
  split.triangles.push_back({7, 5, c}), split.triangles.push_back({5, 4, c});
  EXPECT_TRUE(isConvexSurface(split));  // the extra vertex is on the boundary
  Mesh sunk = split;  // the same fan with its centre a little inside: not on the boundary
  sunk.vertices[c] = Vec3(0, 0, 0.5 - 1e-6);
  EXPECT_FALSE(isConvexSurface(sunk));
  Mesh t_junction = box;  // a vertex in the middle of an edge that only one face uses
  t_junction.vertices.push_back(0.5 * (box.vertices[4] + box.vertices[7]));
  t_junction.triangles.pop_back(), t_junction.triangles.pop_back();
  t_junction.triangles.push_back({4, 6, c}), t_junction.triangles.push_back({6, 7, c});
  t_junction.triangles.push_back({7, 5, 4});
  EXPECT_FALSE(isConvexSurface(t_junction));
  Mesh near_copies = soupOf(box);  // copies 1e-7 apart are not welded: not a closed surface
  near_copies.vertices[0] += Vec3(1e-7, 0, 0);
  EXPECT_FALSE(isConvexSurface(near_copies));
  // A non-convex closed mesh (two boxes' union with a notch): the knot-like jagged shapes of
  // the other tests are covered by the loop tests; here a simple L of two boxes' vertices.
  Mesh l = boxMesh(Vec3(2, 1, 1), Vec3(0.5, 0, 0));
  const Mesh up = boxMesh(Vec3(1, 1, 2), Vec3(0, 0, 0.5));
  const std::uint32_t off = static_cast<std::uint32_t>(l.vertices.size());
  for (const Vec3& v : up.vertices) l.vertices.push_back(v);
  for (auto t : up.triangles) l.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  EXPECT_FALSE(isConvexSurface(l));
}

TEST(HullGap, UpperBoundDirectionAndOverlap) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int apart = 0;
  for (int k = 0; k < 200; ++k) {
    const Body a = Body::mesh(hullMesh(rng, 8 + k % 90, Vec3(1, 0.6, 0.3)));
    const Body b = k % 2 ? Body::box(Vec3(1.5, 0.4, 0.8)) : Body::mesh(hullMesh(rng, 60, Vec3(0.5, 0.5, 0.5)));
    const Pose qa = testing::randomPose(rng, 0.2);
    Pose qb = testing::randomPose(rng, 0.2);
    qb.translation() = randomVec(rng).normalized() * (0.5 + 3.0 * u(rng));
    std::uint32_t ha = 0, hb = 0;
    const detail::HullGap g = detail::hullGap(a.impl().hull_points, qa, b.impl().hull_points, qb,
                                              qa.translation() - qb.translation(), ha, hb);
    // Both are closed convex meshes (or a box), so the surfaces' distance is the hulls' when apart.
    const double ref = fclReferenceDistance(a, qa, b, qb);
    EXPECT_LE(g.lower, ref + 1e-12);
    if (ref > 1e-9) {
      ++apart;
      EXPECT_GE(g.upper, ref - 1e-9);
      EXPECT_LE(g.upper - g.lower, 1.001e-3 * g.upper + 1e-12);
      // The slab direction certifies the lower bound: scan every vertex.
      double min_a = 1e300, max_b = -1e300;
      for (const Vec3& p : a.dispModel().hull().vertices) min_a = std::min(min_a, g.direction.dot(qa * p));
      for (const Vec3& p : b.dispModel().hull().vertices) max_b = std::max(max_b, g.direction.dot(qb * p));
      EXPECT_NEAR(g.direction.norm(), 1.0, 1e-12);
      EXPECT_GE(min_a - max_b, g.lower - 1e-12);
    }
  }
  EXPECT_GT(apart, 100);
  // Concentric: GJK proves the overlap (upper 0).
  for (int k = 0; k < 20; ++k) {
    const Body a = Body::mesh(hullMesh(rng, 30, Vec3(1, 1, 1)));
    const Body b = Body::box(Vec3(0.5, 0.5, 0.5));
    std::uint32_t ha = 0, hb = 0;
    const detail::HullGap g = detail::hullGap(a.impl().hull_points, testing::randomPose(rng, 0.01),
                                              b.impl().hull_points, testing::randomPose(rng, 0.01), Vec3(1, 0, 0), ha, hb);
    EXPECT_EQ(g.upper, 0.0);
    EXPECT_EQ(g.lower, 0.0);
  }
}

// GJK started from the previous call's simplex (as the loop does along a motion) gives the
// same certified answers as a cold start: lower ≤ distance ≤ upper, tight; overlap proven.
TEST(HullGap, WarmStartAlongAMotion) {
  std::mt19937_64 rng(7);
  for (int k = 0; k < 12; ++k) {
    const Body a = Body::mesh(hullMesh(rng, 20 + 30 * k, Vec3(0.6, 0.4, 0.3)));
    const Body b = k % 2 ? Body::box(Vec3(2, 2, 0.3)) : Body::mesh(hullMesh(rng, 50, Vec3(0.7, 0.7, 0.2)));
    // A falls through B while spinning: apart, touching, overlapping, apart again.
    const Motion m = Motion::linearAngular(at(Vec3(0.1, 0, 1.5)), Vec3(0.1, 0, 1.5), Vec3(0, 0.2, -3),
                                           randomVec(rng).normalized() * (2 * kPi));
    std::uint32_t ha = 0, hb = 0;
    detail::GjkSimplex warm;
    int overlaps = 0;
    for (int i = 0; i <= 200; ++i) {
      const Pose qa = m.poseAt(i / 200.0);
      const detail::HullGap g = detail::hullGap(a.impl().hull_points, qa, b.impl().hull_points, Pose::Identity(),
                                                Vec3(0, 0, 1), ha, hb, &warm);
      EXPECT_GE(warm.n, 1);
      EXPECT_LE(warm.n, 4);
      const double ref = fclReferenceDistance(a, qa, b, Pose::Identity());
      EXPECT_LE(g.lower, ref + 1e-12) << k << " " << i;
      if (ref > 1e-6) {
        EXPECT_GE(g.upper, ref - 1e-9) << k << " " << i;
        EXPECT_LE(g.upper - g.lower, 1.001e-3 * g.upper + 1e-12) << k << " " << i;
      }
      // Overlapping hulls (both closed convex meshes or a box: the surfaces cross, FCL says 0).
      if (g.upper == 0.0) ++overlaps;
    }
    EXPECT_GT(overlaps, 0);
  }
}

// Dense sampling: no slab shrinks faster than its projected bounds, which never exceed the
// unprojected ones.
TEST(SlabBound, HoldsOverEverySubIntervalAndIsTighter) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 120; ++k) {
    const Body a = k % 3 ? Body::mesh(hullMesh(rng, 40, Vec3(1, 0.5, 0.2))) : Body::box(Vec3(0.4, 1, 0.2));
    const Body b = k % 2 ? Body::capsule(0.2, 0.7) : Body::sphere(0.3);
    const double angle_a = std::vector<double>{0.0, 0.3, kPi, 4 * kPi}[k % 4];
    const Motion ma = k % 5 == 0 ? Motion::screw(testing::randomPose(rng), randomVec(rng), randomVec(rng), angle_a, u(rng))
                                 : Motion::linearAngular(testing::randomPose(rng), randomVec(rng), randomVec(rng),
                                                         randomVec(rng).normalized() * angle_a);
    const Motion mb = k % 7 == 0 ? Motion::stationary(testing::randomPose(rng))
                                 : Motion::linearAngular(testing::randomPose(rng), randomVec(rng), randomVec(rng),
                                                         randomVec(rng).normalized() * (2 * kPi * u(rng)));
    const detail::SlabMotion sa(motionBound(a, ma), ma), sb(motionBound(b, mb), mb);
    const Vec3 d = randomVec(rng).normalized();
    MotionBound pa, pb;
    detail::slabBounds(sa, sb, d, pa, pb);
    const std::vector<Vec3> pts_a = testing::surfaceSample(a, rng, 300), pts_b = testing::surfaceSample(b, rng, 300);
    auto gapAt = [&](double t) {
      const Pose qa = ma.poseAt(t), qb = mb.poseAt(t);
      double min_a = 1e300, max_b = -1e300;
      for (const Vec3& p : pts_a) min_a = std::min(min_a, d.dot(qa * p));
      for (const Vec3& p : pts_b) max_b = std::max(max_b, d.dot(qb * p));
      return min_a - max_b;
    };
    const double t0 = 0.5 * u(rng);
    const double g0 = gapAt(t0);
    for (int i = 1; i <= 60; ++i) {
      const double s = (1.0 - t0) * i / 60.0;
      for (BoundKind kind : {BoundKind::Displacement, BoundKind::Trajectory}) {
        const double loss = pa(kind, s) + pb(kind, s);
        EXPECT_GE(gapAt(t0 + s), g0 - loss - 1e-9) << "case " << k << " s " << s;
        EXPECT_LE(loss, sa.bound(kind, s) + sb.bound(kind, s) + 1e-12);
      }
    }
  }
}

// The part of a slab direction d across a rotation axis nearly parallel to it: ‖d × axis‖,
// which sqrt(1 − (d·axis)²) rounded to 0 below tilts of about 1e-8 (then a body 1e5 from the
// axis moved 6e-4 along d unaccounted). Checked against long double for tilts 1e-13 … 1e-2.
TEST(SlabBound, ANearlyParallelAxisKeepsItsPartAcrossTheSlab) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 400; ++k) {
    const double tilt = std::pow(10.0, -13.0 + 11.0 * (0.5 + 0.5 * u(rng)));
    const Vec3 d = randomVec(rng).normalized();
    const Vec3 side = d.cross(randomVec(rng)).normalized();
    const Vec3 axis = (d + tilt * side).normalized();
    const Motion m = Motion::screw(Pose::Identity(), Vec3::Zero(), axis, 3.0, 0.0);
    MotionBound bound;
    bound.eta = 1e5, bound.omega = m.angle();
    const detail::SlabMotion sa(bound, m), sb(MotionBound{}, Motion::stationary(Pose::Identity()));
    MotionBound pa, pb;
    detail::slabBounds(sa, sb, d, pa, pb);
    // ‖P d‖ in long double, from the axis as the motion stores it.
    const Vec3 w = m.angularVelocity() / m.angle();
    const long double cx = (long double)d.y() * w.z() - (long double)d.z() * w.y();
    const long double cy = (long double)d.z() * w.x() - (long double)d.x() * w.z();
    const long double cz = (long double)d.x() * w.y() - (long double)d.y() * w.x();
    const long double across = std::sqrt(cx * cx + cy * cy + cz * cz) / std::sqrt((long double)w.squaredNorm());
    EXPECT_GE((long double)pa.eta, (long double)bound.eta * across) << "tilt " << tilt;
    EXPECT_LE(pa.eta, bound.eta * (tilt * (1 + 1e-9) + 1e-13)) << "tilt " << tilt;  // and tight
  }
}

// A box 1e5 from an axis tilted 6e-9 from the vertical, turning half a turn over a floor it
// starts 4.5e-4 above: the tilt brings it down by up to 6.5e-4 (the audit's scene). The slab
// levels used to prove it free; the first contact must be found, within δ, at no later time
// than where sampling first finds the box touching the floor.
TEST(SlabBound, AFarBodyTurningAboutANearlyVerticalAxisHitsTheFloor) {
  Mesh floor;
  floor.vertices = {Vec3(-1e4, -1.1e5, 0), Vec3(1.1e5, -1.1e5, 0), Vec3(1.1e5, 1.1e5, 0), Vec3(-1e4, 1.1e5, 0)};
  floor.triangles = {{0, 1, 2}, {0, 2, 3}};
  Mesh spiked = floor;  // a far spike: the hulls then overlap, and the triangle slabs step
  spiked.vertices.insert(spiked.vertices.end(), {Vec3(105000, 105000, 0), Vec3(105001, 105000, 0), Vec3(105000, 105000, 1000)});
  spiked.triangles.push_back({4, 5, 6});
  const Body box = Body::mesh(boxMesh(Vec3(1, 1, 0.5)));
  const Vec3 axis(5.8117593820653707e-09, -1.2883727549649099e-09, 1);
  const Motion turn = Motion::screw(testing::at(0, -1e5, 0.25044085494395052), Vec3::Zero(), axis, 3.14159, 0.0);
  const Motion still = Motion::stationary(Pose::Identity());
  CcdOptions o;
  o.tolerance = 1.5e-4;
  o.max_iterations = 100000;
  for (const Mesh& ground : {floor, spiked}) {
    const Body g = Body::mesh(ground);
    // Where sampling first finds the box touching the floor.
    double first = 2.0;
    for (int i = 0; i <= 4000 && first > 1; ++i)
      if (fclReferenceDistance(box, turn.poseAt(i / 4000.0), g, Pose::Identity()) <= 1e-9) first = i / 4000.0;
    ASSERT_LT(first, 1.0);
    const CcdResult r = CcdChecker(box, g).query(turn, still, o);
    EXPECT_TRUE(r.collides) << toString(r.status);
    EXPECT_LE(r.toc, first);
    EXPECT_LE(fclReferenceDistance(box, turn.poseAt(r.toc), g, Pose::Identity()), o.tolerance);
  }
}

// The step inversion on projected bounds (no velocity along the axis: Newton's method on a
// concave sum): feasible, and maximal to 1e-9 against bisection, for one or both rotating,
// below and past half a turn, with and without a closing speed.
TEST(SlabBound, StepInversionIsFeasibleAndMaximal) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    MotionBound a, b;
    a.eta = u(rng), a.omega = k % 3 ? 40 * u(rng) : 0.0, a.v_perp = k % 2 ? 3 * u(rng) : 0.0;
    b.eta = u(rng), b.omega = k % 5 ? 20 * u(rng) : 0.0;
    if (a.omega == 0) a.eta = 0;
    if (b.omega == 0) b.eta = 0;
    const double budget = 3 * u(rng) * u(rng) + 1e-9, max_delta = 0.2 + 0.8 * u(rng);
    const double step = maxStep(a, b, BoundKind::Displacement, budget, max_delta);
    auto f = [&](double d) { return a.displacement(d) + b.displacement(d); };
    ASSERT_LE(f(step), budget) << k;
    if (step < max_delta) {
      double lo = step, hi = max_delta;
      for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (f(mid) <= budget ? lo : hi) = mid;
      }
      EXPECT_LE(lo - step, 1e-9 * std::max(1.0, lo))
          << k << ": a " << a.eta << " " << a.omega << " " << a.v_perp << ", b " << b.eta << " " << b.omega << ", budget "
          << budget << ", max " << max_delta << ", step " << step;
    }
  }
}

struct ConvexCase {
  Body body;
  truth::TruthBody truth;
};

ConvexCase hullCase(std::mt19937_64& rng) {
  const Mesh m = hullMesh(rng, 80, Vec3(0.5, 0.35, 0.25));
  return {Body::mesh(m), truth::meshBody(m)};
}
ConvexCase boxCase(const Vec3& s) { return {Body::box(s), truth::boxBody(s)}; }

// Checks one query against the ground truth: never free when it collides, never late, the
// reported toc within δ; and free only if the truth is free.
// Returns the answer checked (a default-constructed one when the bodies touch at τ = 0, which
// is skipped).
CcdResult checkAgainstTruth(const CcdChecker& checker, const ConvexCase& a, const ConvexCase& b, const Pose& qa,
                            const Vec3& c, const Vec3& v, const Vec3& w, const Motion& mb, const truth::TruthMotion& tmb,
                            const Pose& qb, BoundKind kind, const std::string& what) {
  truth::TruthScene ts;
  ts.a = a.truth;
  ts.a.pose = qa;
  ts.a.motion = truth::linearAngularMotion(c, v, w);
  ts.b = b.truth;
  ts.b.pose = qb;
  ts.b.motion = tmb;
  bool contact0 = false;
  truth::separationAt(ts, 0.0, &contact0);
  if (contact0) return CcdResult{};
  const truth::TruthResult tr = truth::groundTruth(ts);
  CcdOptions o;
  o.bound = kind;
  o.tolerance = 1e-4;
  const CcdResult r = checker.query(Motion::linearAngular(qa, c, v, w), mb, o);
  EXPECT_NE(r.status, CcdStatus::Unresolved) << what;
  if (tr.collides) {
    EXPECT_TRUE(r.collides) << what;
    if (r.collides) {
      EXPECT_LE(r.toc, tr.toc_hi) << what;
    }
  }
  if (r.collides) {
    // The distance at toc by the ground truth's own measure (boxes as triangles, both GJK
    // solvers for round shapes): FCL's GJK alone overestimates thin capsules near a box
    // (0.017 for a true 5e-5 was seen).
    const double d = truth::separationAt(ts, r.toc, nullptr);
    EXPECT_LE(d, o.tolerance + 1e-9) << what;
    // The witnesses are a pair of points of the bodies within the tolerance of each other.
    EXPECT_LE((r.point_b - r.point_a).norm(), o.tolerance * (1 + 1e-9)) << what << ": witnesses";
  } else {
    EXPECT_FALSE(tr.collides) << what;
  }
  return r;
}

// A random hull and a box, each above a 3 × 3 × 0.4 slab: the first pairs of the loop tests.
std::vector<std::pair<ConvexCase, ConvexCase>> slabPairs(std::mt19937_64& rng) {
  std::vector<std::pair<ConvexCase, ConvexCase>> pairs;
  pairs.push_back({hullCase(rng), boxCase(Vec3(3, 3, 0.4))});
  pairs.push_back({boxCase(Vec3(0.8, 0.5, 0.3)), boxCase(Vec3(3, 3, 0.4))});
  return pairs;
}

TEST(ConvexLoop, AgreesWithTheGroundTruth) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::pair<ConvexCase, ConvexCase>> pairs = slabPairs(rng);
  pairs.push_back({{Body::capsule(0.2, 0.6), truth::capsuleBody(0.2, 0.6)}, boxCase(Vec3(3, 3, 0.4))});
  pairs.push_back({{Body::sphere(0.3), truth::sphereBody(0.3)}, hullCase(rng)});
  pairs.push_back({hullCase(rng), hullCase(rng)});
  // Convex meshes recognised after welding (a soup) or with vertices on faces and edges.
  const Mesh soup = soupOf(subdivided(hullMesh(rng, 40, Vec3(0.5, 0.35, 0.25))));
  ASSERT_TRUE(isConvexSurface(soup));
  pairs.push_back({{Body::mesh(soup), truth::meshBody(soup)}, boxCase(Vec3(3, 3, 0.4))});
  const double angles[] = {0.0, kPi / 4, kPi, 4 * kPi};
  int n = 0;
  for (const auto& [a, b] : pairs) {
    const CcdChecker checker(a.body, b.body);
    for (double angle : angles)
      for (int k = 0; k < 4; ++k) {
        // A falls past / onto B with a sideways drift, spinning about its origin; B static or
        // turning slowly.
        const Vec3 c0(1.2 * (u(rng) - 0.5), 1.2 * (u(rng) - 0.5), 0.7 + 0.8 * u(rng));
        const Vec3 v(2.0 * (u(rng) - 0.5), 2.0 * (u(rng) - 0.5), -(0.3 + 1.5 * u(rng)));
        const Vec3 w = angle > 0 ? Vec3(randomVec(rng).normalized() * angle) : Vec3::Zero();
        Pose qa = testing::randomPose(rng);
        qa.translation() = c0;
        const bool b_moves = k % 2;
        const Vec3 wb = b_moves ? Vec3(0, 0, 0.5) : Vec3::Zero();
        const Motion mb = b_moves ? Motion::linearAngular(Pose::Identity(), Vec3::Zero(), Vec3(0, 0, 0.1), wb)
                                  : Motion::stationary(Pose::Identity());
        const truth::TruthMotion tmb = b_moves ? truth::linearAngularMotion(Vec3::Zero(), Vec3(0, 0, 0.1), wb)
                                               : truth::staticMotion();
        for (BoundKind kind : {BoundKind::Displacement, BoundKind::Trajectory})
          checkAgainstTruth(checker, a, b, qa, c0, v, w, mb, tmb, Pose::Identity(), kind,
                            "pair " + std::to_string(n) + " angle " + std::to_string(angle) + " k " + std::to_string(k));
      }
    ++n;
  }
}

// Bodies spinning fast (2π to 20π) about an axis through them next to an obstacle at about
// their own radius: the swept-set certificate (swept_core.hpp) settles many in one turn; every
// answer is checked against the ground truth, including B turning too (two swept sets).
TEST(ConvexLoop, SweptSetCertificatesAgreeWithTheGroundTruth) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::pair<ConvexCase, ConvexCase>> pairs = slabPairs(rng);
  pairs.push_back({{Body::capsule(0.2, 0.6), truth::capsuleBody(0.2, 0.6)}, hullCase(rng)});
  const Mesh soup = soupOf(hullMesh(rng, 30, Vec3(0.5, 0.3, 0.3)));
  pairs.push_back({{Body::mesh(soup), truth::meshBody(soup)}, boxCase(Vec3(3, 3, 0.4))});
  int settled = 0, checked = 0;
  int n = 0;
  for (const auto& [a, b] : pairs) {
    const CcdChecker checker(a.body, b.body);
    const double radius = a.body.boundingRadius();
    for (int k = 0; k < 16; ++k) {
      // A's centre above B's top face (z = 0.2 for the slab) by 0.6–1.6 of its radius, spinning about a
      // random axis through a point near its centre, drifting slowly; B static or turning.
      const Vec3 c0(0.3 * (u(rng) - 0.5), 0.3 * (u(rng) - 0.5), 0.2 + radius * (0.6 + u(rng)));
      const Vec3 v(0.05 * (u(rng) - 0.5), 0.05 * (u(rng) - 0.5), -0.05 * u(rng));
      const Vec3 w = Vec3(randomVec(rng).normalized() * (2 * kPi * (1 + 9 * u(rng))));
      Pose qa = testing::randomPose(rng);
      qa.translation() = c0 + 0.05 * radius * randomVec(rng);
      const bool b_moves = k % 3 == 2;
      const Vec3 wb = b_moves ? Vec3(0, 0, 0.3) : Vec3::Zero();
      const Motion mb = b_moves ? Motion::linearAngular(Pose::Identity(), Vec3::Zero(), Vec3::Zero(), wb)
                                : Motion::stationary(Pose::Identity());
      const truth::TruthMotion tmb = b_moves ? truth::linearAngularMotion(Vec3::Zero(), Vec3::Zero(), wb)
                                             : truth::staticMotion();
      for (BoundKind kind : {BoundKind::Displacement, BoundKind::Trajectory}) {
        const CcdResult r = checkAgainstTruth(checker, a, b, qa, c0, v, w, mb, tmb, Pose::Identity(), kind,
                                              "pair " + std::to_string(n) + " k " + std::to_string(k));
        checked += r.iterations > 0;
        settled += r.status == CcdStatus::Free && r.swept_checks > 0 && r.iterations <= 2;
      }
    }
    ++n;
  }
  EXPECT_GT(checked, 60);
  EXPECT_GT(settled, 10) << "the certificate should settle a good share of these spins";
}

// A spin whose first hull slab already proves the whole interval free (the slab is wider
// than anything the turning body can reach across it) settles in one turn without trying the
// swept-set certificate, which would only cost a GJK there.
TEST(ConvexLoop, ASlabThatSettlesTheIntervalNeedsNoSweptSet) {
  std::mt19937_64 rng(12);
  const ConvexCase box = boxCase(Vec3(0.8, 0.5, 0.3)), slab = boxCase(Vec3(3, 3, 0.4));
  const CcdChecker checker(box.body, slab.body);
  const double radius = box.body.boundingRadius();
  for (int k = 0; k < 8; ++k) {
    const Vec3 c0(0, 0, 0.2 + 3.5 * radius);  // the top face is at z = 0.2: a gap > 2 radii
    const Vec3 w = randomVec(rng).normalized() * (20 * kPi);
    Pose qa = testing::randomPose(rng);
    qa.translation() = c0;
    const CcdResult r = checker.query(Motion::linearAngular(qa, c0, Vec3::Zero(), w), Motion::stationary(Pose::Identity()));
    EXPECT_EQ(r.status, CcdStatus::Free) << k;
    EXPECT_EQ(r.iterations, 1) << k;
    EXPECT_EQ(r.swept_checks, 0) << k;
  }
}

TEST(ConvexLoop, TouchingAtTheStartIsInitialContact) {
  const CcdChecker boxes(Body::box(Vec3(1, 1, 1)), Body::box(Vec3(3, 3, 1)));
  // Resting exactly on the top face (distance 0), then lifted away.
  const Motion a = Motion::linearAngular(at(Vec3(0.3, 0, 1.0)), Vec3(0.3, 0, 1.0), Vec3(0, 0, 1), Vec3(0, 0, 2));
  const CcdResult r = boxes.query(a, Motion::stationary(Pose::Identity()), CcdOptions{});
  EXPECT_EQ(r.status, CcdStatus::InitialContact);
  EXPECT_EQ(r.toc, 0.0);
  // A closed convex mesh overlapping a box at τ = 0.
  const CcdChecker mesh_box(Body::mesh(boxMesh(Vec3(1, 1, 1))), Body::box(Vec3(3, 3, 1)));
  EXPECT_EQ(mesh_box.query(Motion::stationary(at(Vec3(0, 0, 0.7))), Motion::stationary(Pose::Identity()), CcdOptions{}).status,
            CcdStatus::InitialContact);
  // A closed convex mesh entirely inside a solid box touches it (FCL: primitives are solids).
  EXPECT_EQ(mesh_box.query(Motion::stationary(at(Vec3(0, 0, 0))), Motion::stationary(Pose::Identity()), CcdOptions{}).status,
            CcdStatus::InitialContact);
}

TEST(ConvexLoop, ABoxInsideAClosedConvexMeshTouchesItOnlyWhenLeaving) {
  // A mesh is a surface: a box floating inside a closed 4 × 4 × 4 cube mesh does not touch it;
  // moving at speed 3 along x, its face x = 0.25 meets the wall x = 2 at τ = 1.75 / 3.
  const CcdChecker checker(Body::box(Vec3(0.5, 0.5, 0.5)), Body::mesh(boxMesh(Vec3(4, 4, 4))));
  for (BoundKind kind : {BoundKind::Displacement, BoundKind::Trajectory}) {
    CcdOptions o;
    o.bound = kind;
    const Motion a = Motion::linearAngular(Pose::Identity(), Vec3::Zero(), Vec3(3, 0, 0), Vec3::Zero());
    const CcdResult r = checker.query(a, Motion::stationary(Pose::Identity()), o);
    EXPECT_EQ(r.status, CcdStatus::Contact);
    EXPECT_LE(r.toc, 1.75 / 3);
    EXPECT_GE(r.toc, 1.75 / 3 - o.tolerance / 3 - 1e-9);
    // Staying inside, spinning 4 turns: free (the corner reaches 0.433 < 2).
    const Motion spin = Motion::linearAngular(Pose::Identity(), Vec3::Zero(), Vec3(0.5, 0, 0), Vec3(0, 8 * kPi, 0));
    EXPECT_EQ(checker.query(spin, Motion::stationary(Pose::Identity()), o).status, CcdStatus::Free);
  }
}

// A cube whose faces are fans about their centres, one centre pushed in by 1.7e-6 (within the
// 1e-9 × size that recognises a closed convex mesh): the loop decided contact on the hull
// alone and reported it 2.2e-6 from the mesh at δ = 6e-7 (an audit, 2026-12-25). The mesh's
// deviation from its hull now counts: contact within δ of the mesh itself.
TEST(ConvexLoop, ANearlyConvexMeshIsInContactOnlyWithinTheTolerance) {
  const double side = 1000, h = 0.5 * side, tolerance = 6e-7;
  for (double dent : {0.0, 1e-8, 1.7e-6}) {
    SCOPED_TRACE(dent);
    Mesh cube;
    for (int i = 0; i < 8; ++i) cube.vertices.push_back(Vec3(i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h));
    const int quads[6][4] = {{1, 3, 7, 5}, {0, 4, 6, 2}, {2, 6, 7, 3}, {0, 1, 5, 4}, {4, 5, 7, 6}, {0, 2, 3, 1}};
    for (int f = 0; f < 6; ++f) {
      Vec3 centre = Vec3::Zero();
      for (int k = 0; k < 4; ++k) centre += 0.25 * cube.vertices[quads[f][k]];
      if (f == 0) centre.x() -= dent;  // the +x face
      cube.vertices.push_back(centre);
      const auto c = static_cast<std::uint32_t>(cube.vertices.size() - 1);
      for (int k = 0; k < 4; ++k)
        cube.triangles.push_back({std::uint32_t(quads[f][k]), std::uint32_t(quads[f][(k + 1) % 4]), c});
    }
    const Body mesh = Body::mesh(cube);
    EXPECT_TRUE(mesh.isClosedConvexMesh());
    // A small box flies at the +x face's centre.
    const Body box = Body::box(Vec3(1, 1, 1));
    const CcdChecker checker(mesh, box);
    const Pose start = makePose(Vec3(h + 500.5, 0, 0), 1, 0, 0, 0);
    CcdOptions options;
    options.tolerance = tolerance;
    const CcdResult r = checker.query(Motion::stationary(Pose::Identity()),
                                      Motion::linearAngular(start, start.translation(), Vec3(-1000, 0, 0), Vec3::Zero()),
                                      options);
    ASSERT_EQ(r.status, CcdStatus::Contact);
    // The face's centre is dent − x behind the box's face, x = h + 0.5 − 1000 toc offset.
    const double distance = (start.translation().x() - 1000 * r.toc - 0.5) - (h - dent);
    EXPECT_LE(distance, tolerance) << "toc " << r.toc;
    EXPECT_GE(distance, 0.0) << "toc " << r.toc;
  }
}

TEST(ConvexLoop, PureTranslationHeadOnTakesTwoTurns) {
  // The slab bound of a pure translation is exact: one step to δ/2, then the contact.
  const CcdChecker checker(Body::mesh(boxMesh(Vec3(1, 1, 1))), Body::box(Vec3(1, 1, 1)));
  const Motion a = Motion::linearAngular(at(Vec3(-3, 0, 0)), Vec3(-3, 0, 0), Vec3(4, 0, 0), Vec3::Zero());
  const CcdResult r = checker.query(a, Motion::stationary(Pose::Identity()), CcdOptions{});
  EXPECT_EQ(r.status, CcdStatus::Contact);
  EXPECT_LE(r.toc, 0.5);
  EXPECT_GE(r.toc, 0.5 - 1e-4 / 4 - 1e-12);
  EXPECT_LE(r.iterations, 3);
  EXPECT_EQ(r.distance_calls, 0);
  EXPECT_NEAR(r.normal.x(), 1.0, 1e-6);
}

TEST(ConvexLoop, SinglePointAndFlatHulls) {
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // A sphere (its point set is one point) and a two-sided flat square (flat hull: a general
  // mesh) falling onto a box, against the ground truth.
  Mesh flat;
  flat.vertices = {Vec3(-0.4, -0.4, 0), Vec3(0.4, -0.4, 0), Vec3(0.4, 0.4, 0), Vec3(-0.4, 0.4, 0)};
  flat.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 2, 1}, {0, 3, 2}};
  const std::vector<ConvexCase> movers = {{Body::sphere(0.3), truth::sphereBody(0.3)},
                                          {Body::mesh(flat), truth::meshBody(flat)}};
  const ConvexCase ground = boxCase(Vec3(3, 3, 0.4));
  for (const ConvexCase& m : movers) {
    const CcdChecker checker(m.body, ground.body);
    for (double angle : {0.0, kPi / 2, 6 * kPi})
      for (int k = 0; k < 3; ++k) {
        const Vec3 c0(u(rng) - 0.5, u(rng) - 0.5, 0.6 + u(rng));
        const Vec3 v(u(rng) - 0.5, u(rng) - 0.5, -(0.4 + 1.2 * u(rng)));
        const Vec3 w = randomVec(rng).normalized() * angle;
        Pose qa = testing::randomPose(rng);
        qa.translation() = c0;
        checkAgainstTruth(checker, m, ground, qa, c0, v, w, Motion::stationary(Pose::Identity()), truth::staticMotion(),
                          Pose::Identity(), BoundKind::Displacement, "angle " + std::to_string(angle));
      }
  }
}

// Primitives with zero sizes — a point, a segment (as a capsule, a box and a cylinder), a
// rectangle, a disc — moving onto a box and past a hull, and as the static body under a
// falling hull, against the ground truth.
// Contacts decided on the hulls report witnesses within the tolerance: GJK's closest points
// when they are the closest pair it met, else the closer pair of support vertices that decided
// the contact (a ball or capsule grazing a thin plate's corner: GJK's iterate was up to 3× the
// tolerance away while a vertex pair was within it).
TEST(ConvexLoop, ContactWitnessesAreWithinTheTolerance) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double delta = 1e-5;
  int contacts = 0;
  for (int k = 0; k < 600; ++k) {
    const Body plate = Body::box(Vec3(1e-4, 0.02, 0.02));
    const Body mover = k % 2 ? Body::sphere(0.02) : Body::capsule(0.01, 0.03);
    const CcdChecker checker(mover, plate);
    Pose qb = testing::randomPose(rng);
    qb.translation() = Vec3::Zero();
    // Aimed at a point near a corner or edge of the plate, from 0.1 away.
    const Vec3 target = qb * Vec3(5e-5 * u(rng), 0.01 * (1 + 0.3 * u(rng)) * (u(rng) > 0 ? 1 : -1),
                                  0.01 * (1 + 0.3 * u(rng)) * (u(rng) > 0 ? 1 : -1));
    const Vec3 from = target + 0.1 * randomVec(rng).normalized();
    Pose qa = testing::randomPose(rng);
    qa.translation() = from;
    const Motion ma = Motion::linearAngular(qa, from, 1.2 * (target - from), Vec3(u(rng), u(rng), u(rng)));
    CcdOptions o;
    o.tolerance = delta;
    const CcdResult r = checker.query(ma, Motion::stationary(qb), o);
    if (r.status != CcdStatus::Contact) continue;
    ++contacts;
    EXPECT_LE((r.point_b - r.point_a).norm(), delta * (1 + 1e-9)) << "case " << k;
  }
  EXPECT_GT(contacts, 200);
}

TEST(ConvexLoop, ZeroSizedPrimitivesAgreeWithTheGroundTruth) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::vector<ConvexCase> degenerate = {
      {Body::sphere(0), truth::sphereBody(0)},
      {Body::capsule(0, 0.6), truth::capsuleBody(0, 0.6)},
      {Body::capsule(0.2, 0), truth::capsuleBody(0.2, 0)},
      boxCase(Vec3(0.8, 0.5, 0)),
      boxCase(Vec3(0, 0, 0.6)),
      boxCase(Vec3(0, 0, 0)),
      {Body::cylinder(0.3, 0), truth::cylinderBody(0.3, 0)},
      {Body::cylinder(0, 0.5), truth::cylinderBody(0, 0.5)}};
  const ConvexCase ground = boxCase(Vec3(3, 3, 0.4));
  const ConvexCase hull = hullCase(rng);
  int n = 0;
  for (const ConvexCase& d : degenerate) {
    // (mover, obstacle): the degenerate body falling onto the slab and past the hull, and
    // the hull falling onto it.
    const std::vector<std::pair<const ConvexCase*, const ConvexCase*>> pairs = {{&d, &ground}, {&d, &hull}, {&hull, &d}};
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      const auto [a, b] = pairs[p];
      const CcdChecker checker(a->body, b->body);
      for (double angle : {0.0, kPi / 2, 6 * kPi})
        for (int k = 0; k < 3; ++k) {
          const Vec3 c0(0.8 * (u(rng) - 0.5), 0.8 * (u(rng) - 0.5), 0.6 + u(rng));
          const Vec3 v(u(rng) - 0.5, u(rng) - 0.5, -(0.4 + 1.5 * u(rng)));
          const Vec3 w = angle > 0 ? Vec3(randomVec(rng).normalized() * angle) : Vec3::Zero();
          Pose qa = testing::randomPose(rng);
          qa.translation() = c0;
          for (BoundKind kind : {BoundKind::Displacement, BoundKind::Trajectory})
            checkAgainstTruth(checker, *a, *b, qa, c0, v, w, Motion::stationary(Pose::Identity()), truth::staticMotion(),
                              Pose::Identity(), kind,
                              "degenerate " + std::to_string(n) + " pair " + std::to_string(p) + " angle " +
                                  std::to_string(angle) + " k " + std::to_string(k) + " bound " + std::to_string(int(kind)));
        }
    }
    ++n;
  }
}

}  // namespace
}  // namespace cdist::ccd
