// The Gauss-map walk (§4.3) returns the largest distance of a hull vertex to a line exactly:
// the same value as a scan of every hull vertex (relative 1e-12), for each strategy (the
// silhouette walk, the silhouette bands, and Auto), on random lines and on the degenerate
// ones that break naive walking — lines parallel to facets (exactly, as a cube seen along an
// axis), through vertices, along edges, along coordinate axes — for hulls with many coplanar
// facets, flat and lower-dimensional hulls, duplicates, and the real models (also through
// RigidModel, DispMethod::Walk against dispBruteForce). Every dimension-3 hull must be walked
// (not scanned), and no query may fall back to a scan. The dragon timing is printed, not
// asserted.
#include <cdist/disp.hpp>
#include <cdist/hull.hpp>
#include <cdist/mesh.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <thread>
#include <time.h>

#include "../../src/core/gauss_walk.hpp"
#include "support/mesh_paths.hpp"

using namespace cdist;
using detail::Candidate;
using detail::GaussMapWalk;
using detail::WalkStats;
using detail::WalkStrategy;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Reference: every hull vertex, the same formula the walk uses.
Candidate scanLine(const std::vector<Vec3>& p, const Vec3& a, const Vec3& w) {
  Candidate best;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 r = p[i] - a;
    const double along = r.dot(w);
    const double d = r.squaredNorm() - along * along;
    if (d > best.value) best.value = d, best.index = static_cast<std::uint32_t>(i);
  }
  return best;
}

double distanceSq(const Vec3& p, const Vec3& a, const Vec3& w) {
  const Vec3 r = p - a;
  const double along = r.dot(w);
  return r.squaredNorm() - along * along;
}

Vec3 randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> N;
  for (;;) {
    const Vec3 v(N(rng), N(rng), N(rng));
    if (v.norm() > 1e-3) return v.normalized();
  }
}

// What the queries on one hull did, per strategy.
struct Tally {
  std::size_t queries = 0, evaluated = 0, scanned = 0;
  double worst_relative = 0;
};

const WalkStrategy kStrategies[] = {WalkStrategy::Walk, WalkStrategy::Bands, WalkStrategy::Auto};
const char* const kStrategyNames[] = {"walk", "bands", "auto"};

// Runs one query against the scan `ref`; records a failure with the line's description.
void check(const GaussMapWalk& walk, const ConvexHull& hull, const Vec3& a, const Vec3& w, const Candidate& ref,
           const char* strategy, const char* what, Tally& tally) {
  WalkStats stats;
  const Candidate got = walk.maxDistanceToLineSq(a, w, &stats);
  ++tally.queries;
  tally.evaluated += stats.evaluated;
  tally.scanned += stats.scanned ? 1 : 0;
  const double scale = std::max(ref.value, 1e-300);
  const double rel = std::abs(got.value - ref.value) / scale;
  tally.worst_relative = std::max(tally.worst_relative, rel);
  ASSERT_LE(rel, 1e-12) << strategy << ", " << what << ": walk " << got.value << " scan " << ref.value << " line a=(" << a.transpose()
                        << ") w=(" << w.transpose() << ")";
  ASSERT_LT(got.index, hull.vertices.size()) << strategy << ", " << what;
  // The index returned realises the value returned (to rounding of the evaluation order).
  ASSERT_LE(std::abs(got.value - distanceSq(hull.vertices[got.index], a, w)), 1e-14 * scale)
      << strategy << ", " << what;
}

// All line families on one point set, for every strategy: `random_lines` random lines plus
// the special ones. `must_walk`: the hull is of dimension 3 and must not be scanned.
void checkAllLines(const std::vector<Vec3>& points, const std::string& name, int random_lines = 10000,
                   bool must_walk = true) {
  SCOPED_TRACE(name);
  const ConvexHull hull = computeConvexHull(points);
  const GaussMapWalk walks[] = {GaussMapWalk(hull, kStrategies[0]), GaussMapWalk(hull, kStrategies[1]),
                                GaussMapWalk(hull, kStrategies[2])};
  if (must_walk) {
    ASSERT_EQ(hull.dimension, 3);
    ASSERT_TRUE(walks[0].walks()) << "a dimension-3 hull must be walked, not scanned";
    ASSERT_FALSE(walks[0].usesBands());
    ASSERT_TRUE(walks[1].usesBands());
    ASSERT_EQ(walks[0].strategy(), WalkStrategy::Walk);
    ASSERT_EQ(walks[1].strategy(), WalkStrategy::Bands);
    // Auto: the bands unless they (or a sample of their cells) average more than half the
    // hull, or the hull is tiny; else a scan.
    const double h = double(hull.vertices.size());
    const bool small = walks[1].bands().averageBand() <= 0.5 * h &&
                       detail::SilhouetteBands::sampledAverage(hull, walks[1].bands().cells()) <= 0.5 * h && h >= 16;
    ASSERT_EQ(walks[2].strategy(), small ? WalkStrategy::Bands : WalkStrategy::Scan);
  } else {
    for (const auto& walk : walks) {
      ASSERT_FALSE(walk.walks());
      ASSERT_EQ(walk.strategy(), WalkStrategy::Scan);
    }
  }
  const std::uint64_t fallbacks = GaussMapWalk::scanFallbacks();
  std::mt19937_64 rng(std::hash<std::string>{}(name));
  std::normal_distribution<double> N;
  Vec3 lo = hull.vertices[0], hi = lo;
  for (const auto& p : hull.vertices) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Vec3 mid = 0.5 * (lo + hi);
  const double size = std::max((hi - lo).norm(), 1e-9);
  auto randomPoint = [&] { return Vec3(mid + size * Vec3(N(rng), N(rng), N(rng))); };
  std::uniform_int_distribution<std::size_t> pick(0, hull.vertices.size() - 1);
  Tally tally[3];
  auto checkAll = [&](const Vec3& a, const Vec3& w, const char* what) {
    const Candidate ref = scanLine(hull.vertices, a, w);
    for (int k = 0; k < 3 && !::testing::Test::HasFatalFailure(); ++k)
      check(walks[k], hull, a, w, ref, kStrategyNames[k], what, tally[k]);
  };

  for (int i = 0; i < random_lines; ++i) {
    checkAll(randomPoint(), randomUnit(rng), "random line");
    if (::testing::Test::HasFatalFailure()) return;
  }
  // Along the coordinate axes and the diagonals of the axis planes, through random points
  // and through vertices.
  std::vector<Vec3> axes;
  for (int i = 0; i < 3; ++i)
    for (double s : {1.0, -1.0}) {
      Vec3 e = Vec3::Zero();
      e[i] = s;
      axes.push_back(e);
      Vec3 d = e;
      d[(i + 1) % 3] = 1.0;
      axes.push_back(d.normalized());
    }
  for (const Vec3& w : axes)
    for (int i = 0; i < 50; ++i) {
      checkAll(i % 2 ? randomPoint() : hull.vertices[pick(rng)], w, "axis line");
      if (::testing::Test::HasFatalFailure()) return;
    }
  for (int i = 0; i < 1000; ++i) {
    checkAll(hull.vertices[pick(rng)], randomUnit(rng), "line through a vertex");
    if (::testing::Test::HasFatalFailure()) return;
  }
  // Along hull edges (through both end points).
  for (int i = 0; i < 1000 && !hull.neighbors.empty(); ++i) {
    const std::size_t v = pick(rng);
    const std::uint32_t b = hull.neighbor_offsets[v], e = hull.neighbor_offsets[v + 1];
    if (b == e) continue;
    const Vec3 dir = hull.vertices[hull.neighbors[b + rng() % (e - b)]] - hull.vertices[v];
    checkAll(hull.vertices[v], dir.normalized(), "line along an edge");
    if (::testing::Test::HasFatalFailure()) return;
  }
  // Parallel to facets: along a facet's edge through a random point, and n × random.
  for (int i = 0; i < 1000 && !hull.facets.empty(); ++i) {
    const std::size_t f = rng() % hull.facets.size();
    const auto& t = hull.facets[f];
    const Vec3 along_edge = (hull.vertices[t[(i / 2) % 3]] - hull.vertices[t[(i / 2 + 1) % 3]]).normalized();
    const Vec3 in_plane = hull.facet_normals[f].cross(randomUnit(rng)).normalized();
    checkAll(i % 2 ? randomPoint() : hull.vertices[t[0]], i % 4 < 2 ? along_edge : in_plane,
             "line parallel to a facet");
    if (::testing::Test::HasFatalFailure()) return;
  }
  // Far from the model (small rotations put the screw axis there): the float scan of the
  // bands up to 10^6 model sizes, a double-precision scan beyond (float_leaves.hpp).
  for (double far : {1e2, 1e4, 3e5, 3e6, 1e8}) {
    for (int i = 0; i < 100; ++i) {
      checkAll(Vec3(mid + far * size * randomUnit(rng)), randomUnit(rng), "far line");
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
  EXPECT_EQ(GaussMapWalk::scanFallbacks(), fallbacks) << "some walks fell back to a scan";
  for (int k = 0; k < 3; ++k) {
    if (must_walk && walks[k].strategy() != WalkStrategy::Scan) {
      EXPECT_EQ(tally[k].scanned, 0u) << kStrategyNames[k];
    }
    std::printf("[walk] %-30s hull %5zu vertices, %5zu lines, %-5s%s %6.1f vertices evaluated per line, worst rel %.1e\n",
                name.c_str(), hull.vertices.size(), tally[k].queries, kStrategyNames[k],
                walks[k].strategy() == WalkStrategy::Scan ? " (scan)" : "       ",
                double(tally[k].evaluated) / double(tally[k].queries), tally[k].worst_relative);
  }
}

std::vector<Vec3> gaussianCloud(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N;
  std::vector<Vec3> p(n);
  for (auto& v : p) v = Vec3(N(rng), 0.5 * N(rng), 2 * N(rng));
  return p;
}

std::vector<Vec3> cubeCorners(double half = 1.0) {
  std::vector<Vec3> p;
  for (int i = 0; i < 8; ++i) p.emplace_back(i & 1 ? half : -half, i & 2 ? half : -half, i & 4 ? half : -half);
  return p;
}

// A regular n-gon prism (rings = 2) or a stack of rings (a cylinder-like hull whose sides
// are subdivided into many coplanar facets), axis along z.
std::vector<Vec3> prism(int sides, int rings, double radius = 1.0, double height = 2.0) {
  std::vector<Vec3> p;
  for (int r = 0; r < rings; ++r)
    for (int k = 0; k < sides; ++k) {
      const double t = 2 * kPi * k / sides;
      p.emplace_back(radius * std::cos(t), radius * std::sin(t), height * r / (rings - 1));
    }
  return p;
}

}  // namespace

TEST(GaussMapWalk, RandomClouds) {
  checkAllLines(gaussianCloud(2000, 1), "gaussian cloud 2000");
  checkAllLines(gaussianCloud(20, 2), "gaussian cloud 20");
  std::mt19937_64 rng(3);
  std::vector<Vec3> sphere(3000);
  for (auto& v : sphere) v = randomUnit(rng);  // every point is a hull vertex
  checkAllLines(sphere, "points on a sphere 3000");
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<Vec3> box(5000);
  for (auto& v : box) v = Vec3(U(rng), U(rng), U(rng));
  checkAllLines(box, "uniform in a box 5000");
}

TEST(GaussMapWalk, CubeSeenAlongItsAxes) {
  // Axis-aligned lines make n·ω exactly 0 on four facets: the symbolic perturbation decides.
  checkAllLines(cubeCorners(), "cube");
  // A cube with points on its faces and edges (Qhull keeps the eight corners).
  std::vector<Vec3> lattice;
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; j <= 4; ++j)
      for (int k = 0; k <= 4; ++k) lattice.emplace_back(i - 2.0, j - 2.0, k - 2.0);
  checkAllLines(lattice, "cube lattice 5x5x5");
  // Octahedron: the axes pass through vertices.
  checkAllLines({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}, "octahedron");
  checkAllLines({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, "tetrahedron");
}

TEST(GaussMapWalk, PrismsAndCylindersWithCoplanarFacets) {
  for (int sides : {3, 4, 7, 64, 256}) checkAllLines(prism(sides, 2), "prism " + std::to_string(sides));
  checkAllLines(prism(64, 9), "cylinder 64 sides x 9 rings");
  checkAllLines(prism(128, 3, 1.0, 50.0), "tall cylinder 128 x 3");
  // A cone (one vertex of degree 200) and a bipyramid (two).
  auto cone = prism(200, 2);
  cone.resize(200);
  cone.emplace_back(0, 0, 3);
  checkAllLines(cone, "cone 200");
  cone.emplace_back(0, 0, -3);
  checkAllLines(cone, "bipyramid 200");
  // A prism with its axis along a generic direction (coplanar facets, no exact zeros).
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  auto tilted = prism(32, 4);
  for (auto& p : tilted) p = R * p + Vec3(5, -3, 2);
  checkAllLines(tilted, "tilted cylinder 32 x 4");
}

TEST(GaussMapWalk, Duplicates) {
  auto cloud = gaussianCloud(300, 4);
  const auto copy = cloud;
  for (int k = 0; k < 3; ++k) cloud.insert(cloud.end(), copy.begin(), copy.end());
  checkAllLines(cloud, "gaussian cloud x4 duplicates");
  auto cube = cubeCorners();
  for (int k = 0; k < 5; ++k) {
    const auto corners = cubeCorners();
    cube.insert(cube.end(), corners.begin(), corners.end());
  }
  checkAllLines(cube, "cube x6 duplicates");
}

TEST(GaussMapWalk, FarFromTheOrigin) {
  auto cloud = gaussianCloud(500, 5);
  for (auto& p : cloud) p += Vec3(1e3, -2e3, 5e2);
  checkAllLines(cloud, "cloud at 1e3");
}

TEST(GaussMapWalk, LowerDimensionalHulls) {
  // No facets: these are scanned, and must still give the scan's value.
  std::vector<Vec3> polygon;
  for (int k = 0; k < 40; ++k) polygon.emplace_back(std::cos(2 * kPi * k / 40), std::sin(2 * kPi * k / 40), 0.5);
  polygon.emplace_back(0, 0, 0.5);  // an interior point
  checkAllLines(polygon, "flat polygon 40", 10000, false);
  checkAllLines({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, "flat square", 10000, false);
  checkAllLines({{0, 0, 0}, {1, 2, 3}, {0.5, 1, 1.5}, {2, 4, 6}}, "segment", 10000, false);
  checkAllLines({{1, 2, 3}}, "single point", 10000, false);
  checkAllLines({{1, 2, 3}, {1, 2, 3}, {1, 2, 3}}, "repeated point", 10000, false);
  EXPECT_EQ(computeConvexHull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}).dimension, 2);
  EXPECT_EQ(computeConvexHull({{0, 0, 0}, {1, 1, 1}}).dimension, 1);
}

TEST(GaussMapWalk, DimensionThreeWithoutFacetsIsScanned) {
  // The fallback for a dimension-3 hull that Qhull could not triangulate.
  ConvexHull hull = computeConvexHull(gaussianCloud(100, 6));
  hull.facets.clear();
  hull.facet_normals.clear();
  const GaussMapWalk walk(hull);
  EXPECT_FALSE(walk.walks());
  EXPECT_FALSE(walk.usesBands());
  std::mt19937_64 rng(7);
  Tally tally;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 a = Vec3(0.1, 0.2, 0.3) * (i % 7), w = randomUnit(rng);
    check(walk, hull, a, w, scanLine(hull.vertices, a, w), "auto", "no facets", tally);
  }
  EXPECT_EQ(tally.scanned, tally.queries);
}

TEST(GaussMapWalk, DirectionsOutsideTheContractAreScanned) {
  const ConvexHull hull = computeConvexHull(gaussianCloud(200, 10));
  const GaussMapWalk walk(hull);
  for (const Vec3& w : {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(std::nan(""), 0, 1)}) {
    WalkStats stats;
    const Candidate got = walk.maxDistanceToLineSq(Vec3(0.1, 0.2, 0.3), w, &stats);
    EXPECT_TRUE(stats.scanned);
    const Candidate ref = scanLine(hull.vertices, Vec3(0.1, 0.2, 0.3), w);
    if (std::isfinite(ref.value)) {
      EXPECT_EQ(got.value, ref.value);
    }
  }
}

TEST(GaussMapWalk, BrokenSurfaceIsScannedNotWalked) {
  // Facets that do not close up (one removed) must not be walked: walking such a surface
  // could miss the farthest vertex.
  ConvexHull hull = computeConvexHull(gaussianCloud(100, 8));
  hull.facets.pop_back();
  hull.facet_normals.pop_back();
  EXPECT_FALSE(GaussMapWalk(hull).walks());
  EXPECT_FALSE(GaussMapWalk(hull, WalkStrategy::Bands).usesBands());
}

TEST(GaussMapWalk, VisitsFarFewerVerticesThanTheHull) {
  // The point of walking: on 3,000 points of a sphere the silhouette (walk) and the band of
  // the direction's cell (bands) are small fractions of the hull.
  std::mt19937_64 rng(9);
  std::vector<Vec3> sphere(3000);
  for (auto& v : sphere) v = randomUnit(rng);
  const ConvexHull hull = computeConvexHull(sphere);
  const GaussMapWalk walk(hull, WalkStrategy::Walk), bands(hull);
  ASSERT_TRUE(bands.usesBands());
  std::size_t walked = 0, banded = 0;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 w = randomUnit(rng);
    WalkStats stats;
    walk.maxDistanceToLineSq(Vec3::Zero(), w, &stats);
    ASSERT_FALSE(stats.scanned);
    walked += stats.evaluated;
    bands.maxDistanceToLineSq(Vec3::Zero(), w, &stats);
    ASSERT_FALSE(stats.scanned);
    banded += stats.evaluated;
  }
  EXPECT_LT(walked / 1000.0, 0.1 * hull.vertices.size());
  EXPECT_LT(banded / 1000.0, 0.25 * hull.vertices.size());
}

TEST(GaussMapWalk, AutoScansWhereTheSilhouetteIsMostOfTheHull) {
  // A prism seen from a random direction shows half of each rim: bands cannot be small, and
  // a plain scan beats both the walk and the bands there.
  const ConvexHull hull = computeConvexHull(prism(256, 2));
  EXPECT_EQ(GaussMapWalk(hull).strategy(), WalkStrategy::Scan);
  EXPECT_TRUE(GaussMapWalk(hull).walks());
  // The bands give up beyond their memory budget.
  EXPECT_FALSE(detail::SilhouetteBands(hull, 16, 1000).valid());
  EXPECT_TRUE(detail::SilhouetteBands(hull, 16).valid());
}

TEST(GaussMapWalk, ConcurrentQueriesAgreeWithSerialOnes) {
  // Queries are const and share nothing mutable: two threads get the serial answers.
  std::mt19937_64 rng(13);
  std::vector<Vec3> sphere(2000);
  for (auto& v : sphere) v = randomUnit(rng);
  const ConvexHull hull = computeConvexHull(sphere);
  for (WalkStrategy strategy : kStrategies) {
    const GaussMapWalk walk(hull, strategy);
    const int n = 4000;
    std::vector<Vec3> as(n), ws(n);
    for (int i = 0; i < n; ++i) as[i] = 0.5 * randomUnit(rng), ws[i] = randomUnit(rng);
    std::vector<double> serial(n), parallel(n);
    for (int i = 0; i < n; ++i) serial[i] = walk.maxDistanceToLineSq(as[i], ws[i]).value;
    auto work = [&](int first) {
      for (int i = first; i < n; i += 2) parallel[i] = walk.maxDistanceToLineSq(as[i], ws[i]).value;
    };
    std::thread t0(work, 0), t1(work, 1);
    t0.join(), t1.join();
    EXPECT_EQ(serial, parallel);
  }
}

// ---- the real models ------------------------------------------------------------------

namespace {

Pose randomPose(std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> N;
  return makePose(Vec3(N(rng), N(rng), N(rng)) * scale, N(rng), N(rng), N(rng), N(rng));
}

void checkRealModel(const std::string& name, int poses) {
  const std::string path = cdist::testing::findRealMesh(name);
  if (path.empty()) GTEST_SKIP() << cdist::testing::missingMeshMessage(name);
  const Mesh mesh = loadMesh(path);
  const RigidModel model(mesh, RigidModelOptions{false});
  ASSERT_EQ(model.hull().dimension, 3);
  const std::uint64_t fallbacks = GaussMapWalk::scanFallbacks();
  // The walk itself, on random lines against the hull scan.
  checkAllLines(model.hull().vertices, name + " (hull)", 10000);
  // Through RigidModel: DISP by walking equals DISP by definition.
  std::mt19937_64 rng(11);
  const double size = modelSize(mesh.vertices);
  for (int i = 0; i < poses; ++i) {
    const Pose q0 = randomPose(rng, size), q1 = randomPose(rng, size);
    const DispResult ref = dispBruteForce(mesh.vertices, q0, q1);
    const DispResult got = model.disp(q0, q1, DispMethod::Walk);
    ASSERT_NEAR(got.disp, ref.disp, 1e-12 * std::max(ref.disp, size)) << name << " pose pair " << i;
    ASSERT_NEAR(dispBruteForce({mesh.vertices[got.vertex]}, q0, q1).disp, ref.disp, 1e-12 * std::max(ref.disp, size));
  }
  EXPECT_EQ(GaussMapWalk::scanFallbacks(), fallbacks);
}

}  // namespace

TEST(GaussMapWalkRealModels, DragonRes4) { checkRealModel("dragon_res4.ply", 1000); }
TEST(GaussMapWalkRealModels, BunnyLowres) { checkRealModel("bunny_lowres.ply", 1000); }
TEST(GaussMapWalkRealModels, Hand) { checkRealModel("hand.off", 1000); }
TEST(GaussMapWalkRealModels, Armadillo) { checkRealModel("armadillo.off", 300); }
TEST(GaussMapWalkRealModels, Fandisk) { checkRealModel("fandisk.off", 300); }
TEST(GaussMapWalkRealModels, Dragon) { checkRealModel("dragon.ply", 100); }

// Not an assertion: how long a query takes by walking and by scanning the hull, printed.
TEST(GaussMapWalkTiming, DragonNanosecondsPerQuery) {
  const std::string path = cdist::testing::findRealMesh("dragon.ply");
  if (path.empty()) GTEST_SKIP() << cdist::testing::missingMeshMessage("dragon.ply");
  const RigidModel model(loadMesh(path), RigidModelOptions{false});
  ConvexHull hull = model.hull();
  Vec3 lo = hull.vertices[0], hi = lo;
  for (const auto& p : hull.vertices) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  for (auto& p : hull.vertices) p -= 0.5 * (lo + hi);  // centred, as RigidModel builds it
  const GaussMapWalk walk(hull, WalkStrategy::Walk), bands(hull, WalkStrategy::Bands);
  std::mt19937_64 rng(12);
  std::normal_distribution<double> N;
  const int n = 20000;
  std::vector<Vec3> as(n), ws(n);
  const double size = (hi - lo).norm();
  for (int i = 0; i < n; ++i) as[i] = size * Vec3(N(rng), N(rng), N(rng)), ws[i] = randomUnit(rng);
  // Structure-of-arrays scan, as RigidModel's axis method does it.
  std::vector<double> x, y, z;
  for (const auto& p : hull.vertices) x.push_back(p.x()), y.push_back(p.y()), z.push_back(p.z());
  auto soaScan = [&](const Vec3& a, const Vec3& w) {
    Candidate best;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double rx = x[i] - a[0], ry = y[i] - a[1], rz = z[i] - a[2];
      const double along = rx * w[0] + ry * w[1] + rz * w[2];
      const double d = rx * rx + ry * ry + rz * rz - along * along;
      if (d > best.value) best.value = d, best.index = static_cast<std::uint32_t>(i);
    }
    return best;
  };
  // CPU time of this thread: the machine may be shared, and wall time would count the others.
  auto nanoseconds = [] {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return 1e9 * double(t.tv_sec) + double(t.tv_nsec);
  };
  auto nsPerQuery = [&](auto&& query) {
    double best = 1e300;
    for (int round = 0; round < 3; ++round) {
      const double t0 = nanoseconds();
      double sum = 0;
      for (int i = 0; i < n; ++i) sum += query(as[i], ws[i]).value;
      best = std::min(best, (nanoseconds() - t0) / n);
      EXPECT_GT(sum, 0);
    }
    return best;
  };
  const double t_walk = nsPerQuery([&](const Vec3& a, const Vec3& w) { return walk.maxDistanceToLineSq(a, w); });
  const double t_bands = nsPerQuery([&](const Vec3& a, const Vec3& w) { return bands.maxDistanceToLineSq(a, w); });
  const double t_scan = nsPerQuery(soaScan);
  std::size_t walked = 0, banded = 0;
  for (int i = 0; i < 2000; ++i) {
    WalkStats stats;
    walk.maxDistanceToLineSq(as[i], ws[i], &stats);
    walked += stats.evaluated;
    bands.maxDistanceToLineSq(as[i], ws[i], &stats);
    banded += stats.evaluated;
  }
  std::printf("[walk timing] dragon.ply, %zu hull vertices, ns per query (best of 3 x %d):\n"
              "[walk timing]   hull scan %6.0f\n"
              "[walk timing]   walk      %6.0f  (%.1f silhouette vertices)  scan/walk  %.1fx\n"
              "[walk timing]   bands     %6.0f  (%.1f band vertices)        scan/bands %.1fx\n",
              hull.vertices.size(), n, t_scan, t_walk, walked / 2000.0, t_scan / t_walk, t_bands, banded / 2000.0,
              t_scan / t_bands);
  double sink = 0;
  // And end to end through RigidModel (screw decomposition included).
  std::vector<Pose> poses(2001);
  for (auto& q : poses) q = randomPose(rng, size);
  for (DispMethod m : {DispMethod::Walk, DispMethod::Axis, DispMethod::Hull, DispMethod::Ssv}) {
    double best = 1e300;
    for (int round = 0; round < 3; ++round) {
      const double t0 = nanoseconds();
      for (std::size_t i = 0; i + 1 < poses.size(); ++i) sink += model.disp(poses[i], poses[i + 1], m).disp;
      best = std::min(best, (nanoseconds() - t0) / 2000);
    }
    std::printf("[walk timing] dragon.ply RigidModel::disp %-5s %6.0f ns/query\n", toString(m), best);
  }
  EXPECT_GT(sink, 0);
}
