// Convex hull (cdist::computeConvexHull): the hull is right — every input point lies inside
// it, every hull vertex is an input point, facets face outwards and form a closed surface —
// for random clouds and for every degenerate input (one point, duplicates, collinear,
// coplanar, nearly flat, far from the origin). Theorem 1 of the paper: DISP over the hull
// vertices equals DISP over all vertices, for random pose pairs on every model. The real
// models' hull sizes are compared with ../shared/meshes/README.md, and the full dragon's
// hull is timed.
#include <gtest/gtest.h>

#include <cdist/disp.hpp>
#include <cdist/error.hpp>
#include <cdist/hull.hpp>
#include <cdist/mesh.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include "support/mesh_paths.hpp"

namespace cdist {
namespace {

using testing::findRealMesh;
using testing::missingMeshMessage;
using testing::projectMesh;

Pose randomPose(std::mt19937_64& rng, double spread) {
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(-spread, spread);
  return makePose(Vec3(u(rng), u(rng), u(rng)), n(rng), n(rng), n(rng), n(rng));
}

std::vector<Vec3> randomCloud(std::mt19937_64& rng, std::size_t n, const Vec3& centre, const Vec3& scale) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3> p(n);
  for (auto& x : p) x = centre + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(scale);
  return p;
}

// Checks the structure of a hull of `points`.
void expectValidHull(const std::vector<Vec3>& points, const ConvexHull& hull) {
  ASSERT_EQ(hull.vertices.size(), hull.source_index.size());
  ASSERT_FALSE(hull.vertices.empty());
  for (std::size_t i = 0; i < hull.vertices.size(); ++i) {
    ASSERT_LT(hull.source_index[i], points.size());
    EXPECT_EQ(hull.vertices[i], points[hull.source_index[i]]);
  }
  // Adjacency: compressed, symmetric, no self loops.
  ASSERT_EQ(hull.neighbor_offsets.size(), hull.vertices.size() + 1);
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (std::uint32_t i = 0; i + 1 < hull.neighbor_offsets.size(); ++i)
    for (auto k = hull.neighbor_offsets[i]; k < hull.neighbor_offsets[i + 1]; ++k) {
      const auto j = hull.neighbors[k];
      ASSERT_LT(j, hull.vertices.size());
      EXPECT_NE(i, j);
      edges.insert({i, j});
    }
  for (const auto& [i, j] : edges) EXPECT_TRUE(edges.count({j, i})) << i << "-" << j << " is one-sided";
  if (hull.dimension != 3) {
    EXPECT_TRUE(hull.facets.empty());
    return;
  }
  ASSERT_EQ(hull.facets.size(), hull.facet_normals.size());
  if (hull.facets.empty()) return;  // Qhull's fallback (all distinct points), no structure
  const double size = modelSize(points);
  // A large model is checked on a sample of its points (every point up to 20,000, then about
  // 5,000), to keep this fast under the sanitizers.
  const std::size_t stride = points.size() <= 20000 ? 1 : 1 + points.size() / 5000;
  // Every point is inside every facet's plane; each normal is unit and agrees with the winding.
  for (std::size_t f = 0; f < hull.facets.size(); ++f) {
    const auto& t = hull.facets[f];
    const Vec3& n = hull.facet_normals[f];
    EXPECT_NEAR(n.norm(), 1.0, 1e-12);
    const Vec3 a = hull.vertices[t[0]], b = hull.vertices[t[1]], c = hull.vertices[t[2]];
    EXPECT_GE((b - a).cross(c - a).dot(n), 0.0) << "facet " << f << " winds clockwise";
    double worst = -1e300;
    for (std::size_t i = 0; i < points.size(); i += stride) worst = std::max(worst, n.dot(points[i] - a));
    EXPECT_LE(worst, 1e-9 * size) << "a point lies outside facet " << f;
  }
  // A closed triangulated surface of genus 0: every edge in two facets, V − E + F = 2.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (const auto& t : hull.facets)
    for (int k = 0; k < 3; ++k) ++uses[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
  for (const auto& [e, count] : uses) EXPECT_EQ(count, 2) << "edge " << e.first << "-" << e.second;
  EXPECT_EQ(static_cast<long>(hull.vertices.size()) - static_cast<long>(uses.size()) +
                static_cast<long>(hull.facets.size()),
            2);
  EXPECT_EQ(2 * uses.size(), edges.size());  // adjacency = facet edges
}

// Theorem 1: DISP over the hull vertices equals DISP over all points, for random pose pairs.
void expectTheorem1(const std::vector<Vec3>& points, const ConvexHull& hull, int pairs, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double size = std::max(modelSize(points), 1.0);
  double worst = 0;
  for (int i = 0; i < pairs; ++i) {
    const Pose q0 = randomPose(rng, size), q1 = randomPose(rng, size);
    const double all = dispBruteForce(points, q0, q1).disp;
    const double on_hull = dispBruteForce(hull.vertices, q0, q1).disp;
    worst = std::max(worst, std::abs(all - on_hull) / std::max(all, 1e-300));
    // The hull vertices are a subset: never more; and never less beyond rounding.
    EXPECT_LE(on_hull, all * (1 + 1e-15));
  }
  EXPECT_LE(worst, 1e-12);
}

TEST(Hull, SinglePoint) {
  const std::vector<Vec3> p = {Vec3(1, 2, 3)};
  const ConvexHull hull = computeConvexHull(p);
  EXPECT_EQ(hull.dimension, 0);
  EXPECT_EQ(hull.vertices.size(), 1u);
  expectValidHull(p, hull);
  expectTheorem1(p, hull, 200, 1);
}

TEST(Hull, ManyCopiesOfOnePoint) {
  const std::vector<Vec3> p(1000, Vec3(-4e6, 0.5, 7));
  const ConvexHull hull = computeConvexHull(p);
  EXPECT_EQ(hull.dimension, 0);
  EXPECT_EQ(hull.vertices.size(), 1u);
  expectValidHull(p, hull);
}

TEST(Hull, CollinearPointsGiveTheirEndPoints) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-3, 5);
  const Vec3 a(1, -2, 0.5), dir = Vec3(0.3, 0.9, -0.2).normalized();
  std::vector<Vec3> p;
  for (int i = 0; i < 500; ++i) p.push_back(a + u(rng) * dir);
  p.push_back(a - 3 * dir);
  p.push_back(a + 5 * dir);
  p.push_back(a + 5 * dir);  // a duplicate extreme
  const ConvexHull hull = computeConvexHull(p);
  EXPECT_EQ(hull.dimension, 1);
  ASSERT_EQ(hull.vertices.size(), 2u);
  const double t0 = (hull.vertices[0] - a).dot(dir), t1 = (hull.vertices[1] - a).dot(dir);
  EXPECT_NEAR(std::min(t0, t1), -3, 1e-12);
  EXPECT_NEAR(std::max(t0, t1), 5, 1e-12);
  expectValidHull(p, hull);
  expectTheorem1(p, hull, 500, 3);
}

TEST(Hull, CoplanarPointsGiveAConvexPolygon) {
  // A tilted plane; a square grid (collinear points on its edges) plus random interior points.
  const Vec3 origin(3, -1, 2), u = Vec3(1, 2, 2).normalized(), v = u.cross(Vec3(0, 0, 1)).normalized();
  std::vector<Vec3> p;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j) p.push_back(origin + 0.2 * i * u + 0.2 * j * v);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> r(0, 2);
  for (int i = 0; i < 300; ++i) p.push_back(origin + r(rng) * u + r(rng) * v);
  const ConvexHull hull = computeConvexHull(p);
  EXPECT_EQ(hull.dimension, 2);
  // The square's corners, and perhaps some of its edge points: they are collinear only to the
  // rounding of the tilted coordinates, and a point that rounding puts outside the edge is kept
  // (a superset of the hull leaves every DISP exact; dropping points on a distance tolerance
  // is what let a slowly bending boundary lose its corners, see SlowlyBendingPolygon below).
  EXPECT_GE(hull.vertices.size(), 4u);
  EXPECT_LE(hull.vertices.size(), 40u);
  for (int corner : {0, 10, 110, 120}) {
    const bool found = std::find(hull.source_index.begin(), hull.source_index.end(), corner) != hull.source_index.end();
    EXPECT_TRUE(found) << "corner " << corner;
  }
  for (const Vec3& x : hull.vertices) {  // on the square's boundary
    const double a = (x - origin).dot(u), b = (x - origin).dot(v);
    EXPECT_LE(std::min({std::abs(a), std::abs(a - 2), std::abs(b), std::abs(b - 2)}), 1e-12);
  }
  expectValidHull(p, hull);
  for (std::uint32_t i = 0; i < hull.vertices.size(); ++i)
    EXPECT_EQ(hull.neighbor_offsets[i + 1] - hull.neighbor_offsets[i], 2u);
  expectTheorem1(p, hull, 500, 5);
}

TEST(Hull, CoplanarRandomPolygon) {
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3> p;
  for (int i = 0; i < 2000; ++i) {
    const double x = u(rng), y = u(rng);
    p.emplace_back(x, y, 0.5 * x - 0.25 * y + 1);
  }
  const ConvexHull hull = computeConvexHull(p);
  EXPECT_EQ(hull.dimension, 2);
  expectValidHull(p, hull);
  expectTheorem1(p, hull, 500, 7);
}

TEST(Hull, DuplicatedTetrahedronCorners) {
  const Vec3 corners[] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::vector<Vec3> p;
  for (int i = 0; i < 400; ++i) p.push_back(corners[i % 4]);
  p.emplace_back(0.1, 0.1, 0.1);  // one interior point
  const ConvexHull hull = computeConvexHull(p);
  EXPECT_EQ(hull.dimension, 3);
  EXPECT_EQ(hull.vertices.size(), 4u);
  EXPECT_EQ(hull.facets.size(), 4u);
  expectValidHull(p, hull);
  expectTheorem1(p, hull, 500, 8);
}

TEST(Hull, RandomClouds) {
  std::mt19937_64 rng(9);
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE(trial);
    const auto p = randomCloud(rng, 10 + 100 * trial, Vec3(trial, -trial, 0.5), Vec3(1, 2, 0.5));
    const ConvexHull hull = computeConvexHull(p);
    EXPECT_EQ(hull.dimension, 3);
    expectValidHull(p, hull);
    expectTheorem1(p, hull, 100, 10 + trial);
  }
}

TEST(Hull, LargeCloudsThroughTheInteriorCulling) {
  // Above 4096 points the hull first discards points inside the polytope of 26 extremes;
  // every point must still be inside the result (checked for all 8,500 points).
  std::mt19937_64 rng(21);
  std::normal_distribution<double> n(0, 1);
  auto p = randomCloud(rng, 7000, Vec3(1, 2, 3), Vec3(3, 1, 0.5));
  for (int i = 0; i < 1500; ++i) p.push_back(Vec3(1, 2, 3) + 2.0 * Vec3(n(rng), n(rng), n(rng)).normalized());
  const ConvexHull hull = computeConvexHull(p);
  EXPECT_EQ(hull.dimension, 3);
  expectValidHull(p, hull);
  expectTheorem1(p, hull, 200, 22);
}

TEST(Hull, PointsOnASphereAreAllVertices) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0, 1);
  std::vector<Vec3> p(2000);
  for (auto& x : p) x = Vec3(n(rng), n(rng), n(rng)).normalized();
  const ConvexHull hull = computeConvexHull(p);
  EXPECT_EQ(hull.vertices.size(), p.size());
  expectValidHull(p, hull);
}

TEST(Hull, NearlyFlatInput) {
  // Thickness down to 1e-11 of the extent: still a solid; 1e-15: treated as flat (the
  // threshold is 1e-13 of the extent).
  std::mt19937_64 rng(12);
  // In between (1e-12, 3e-13: about the flatness threshold) either answer is right, as long
  // as the hull is valid and DISP over it is exact.
  for (double thickness : {1e-3, 1e-6, 1e-9, 1e-11, 1e-12, 3e-13, 1e-15, 0.0}) {
    SCOPED_TRACE(thickness);
    const auto p = randomCloud(rng, 1000, Vec3(0.3, 0.2, 0.1), Vec3(1, 1, thickness));
    const ConvexHull hull = computeConvexHull(p);
    if (thickness >= 1e-11) {
      EXPECT_EQ(hull.dimension, 3);
    } else if (thickness <= 1e-15) {
      EXPECT_EQ(hull.dimension, 2);
    }
    expectValidHull(p, hull);
    expectTheorem1(p, hull, 300, 13);
  }
}

// The largest gap, over many directions d, between max d·p over the points and over the hull
// vertices, relative to the model's size: 0 when no vertex was lost.
double supportGap(const std::vector<Vec3>& points, const ConvexHull& hull, std::mt19937_64& rng,
                  const std::vector<Vec3>& extra_directions = {}) {
  std::normal_distribution<double> n;
  std::vector<Vec3> dirs = extra_directions;
  for (int k = 0; k < 200; ++k) dirs.push_back(Vec3(n(rng), n(rng), n(rng)).normalized());
  double worst = 0;
  for (const Vec3& d : dirs) {
    double all = -1e300, on_hull = -1e300;
    for (const Vec3& p : points) all = std::max(all, d.dot(p));
    for (const Vec3& v : hull.vertices) on_hull = std::max(on_hull, d.dot(v));
    worst = std::max(worst, all - on_hull);
  }
  return worst / modelSize(points);
}

// Slabs barely thicker than the flatness threshold: Qhull returned hulls of these that missed
// rim vertices by up to 1e-3 of the size (exit code 0); they are now stretched across first.
// A circle of 3000 points jittered off its plane, turned; and an exactly planar ring moved
// 3000 away, which the translation's rounding alone makes 3-d.
TEST(Hull, ThinSlabsKeepEveryRimVertex) {
  std::mt19937_64 rng(40);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (double thickness : {1.05e-13, 1.5e-13, 2e-13, 3e-13, 1e-12, 1e-9, 1e-7}) {
    for (int seed = 0; seed < 3; ++seed) {
      const Mat3 turn = randomPose(rng, 0.0).linear();
      std::vector<Vec3> p, in_plane;
      for (int k = 0; k < 3000; ++k) {
        const double a = 2 * M_PI * k / 3000;
        p.push_back(turn * Vec3(std::cos(a), std::sin(a), thickness * u(rng)));
      }
      for (int k = 0; k < 64; ++k) in_plane.push_back(turn * Vec3(std::cos(0.1 * k), std::sin(0.1 * k), 0));
      const ConvexHull hull = computeConvexHull(p);
      SCOPED_TRACE("thickness " + std::to_string(thickness) + " seed " + std::to_string(seed));
      EXPECT_LE(supportGap(p, hull, rng, in_plane), 1e-13) << hull.vertices.size() << " vertices";
      expectValidHull(p, hull);
      expectTheorem1(p, hull, 50, 41);
    }
  }
  for (int seed = 0; seed < 6; ++seed) {
    const Vec3 offset = randomPose(rng, 0.0).linear() * Vec3(3000, 0, 0);
    const Mat3 turn = randomPose(rng, 0.0).linear();
    std::vector<Vec3> p;
    for (int k = 0; k < 3000; ++k) p.push_back(offset + turn * Vec3(std::cos(2 * M_PI * k / 3000), std::sin(2 * M_PI * k / 3000), 0));
    const ConvexHull hull = computeConvexHull(p);
    SCOPED_TRACE("ring 3000 away, seed " + std::to_string(seed));
    EXPECT_LE(supportGap(p, hull, rng), 1e-13);
    expectTheorem1(p, hull, 50, 42);
  }
}

// A polygon whose boundary bends very slowly: 2000 points on an arc of 1.6e-10 rad, every one
// a corner, with the arc's centre and one more point. The planar hull's collinearity test used
// a distance tolerance that let a chain of pops drift: it kept 3 of the 2002 corners (a DISP
// error of 1.6e-10 of the size, 160× the contract's).
TEST(Hull, SlowlyBendingPolygonKeepsItsCorners) {
  std::vector<Vec3> p{Vec3(0, 0, 0)};
  const double phi0 = 6.1145878974796739;
  for (int k = 0; k < 2000; ++k) p.push_back(Vec3(std::cos(phi0 + k * 0.8e-13), std::sin(phi0 + k * 0.8e-13), 0));
  p.push_back(Vec3(2.2325472138656268, 0.38885722562146868, 0));
  const ConvexHull hull = computeConvexHull(p);
  EXPECT_EQ(hull.dimension, 2);
  expectValidHull(p, hull);
  std::mt19937_64 rng(43);
  // The directions across the arc, where a lost corner shows.
  std::vector<Vec3> across;
  for (int k = 0; k < 64; ++k) {
    const double a = phi0 + 1.6e-10 * k / 63.0;
    across.push_back(Vec3(std::cos(a), std::sin(a), 0));
  }
  EXPECT_LE(supportGap(p, hull, rng, across), 1e-13) << hull.vertices.size() << " vertices";
}

TEST(Hull, NearlyCollinearInput) {
  std::mt19937_64 rng(14);
  for (double width : {1e-6, 1e-10, 1e-15}) {
    SCOPED_TRACE(width);
    const auto p = randomCloud(rng, 500, Vec3(-1, 2, 3), Vec3(2, width, width));
    const ConvexHull hull = computeConvexHull(p);
    expectValidHull(p, hull);
    expectTheorem1(p, hull, 300, 15);
  }
}

TEST(Hull, SmallModelFarFromTheOrigin) {
  // The same cloud at the origin and moved by ~1e6 (and by 1e9) has the same hull vertices.
  std::mt19937_64 rng(16);
  const auto local = randomCloud(rng, 800, Vec3::Zero(), Vec3(1e-2, 2e-2, 5e-3));
  const ConvexHull reference = computeConvexHull(local);
  std::set<std::uint32_t> want(reference.source_index.begin(), reference.source_index.end());
  for (const Vec3& offset : {Vec3(1e6, -2e6, 3e6), Vec3(-1e9, 1e9, 1e9)}) {
    SCOPED_TRACE(offset.transpose());
    std::vector<Vec3> far(local.size());
    for (std::size_t i = 0; i < local.size(); ++i) far[i] = local[i] + offset;
    const ConvexHull hull = computeConvexHull(far);
    EXPECT_EQ(hull.dimension, 3);
    expectValidHull(far, hull);
    if (offset.norm() < 1e8) {  // at 1e9 rounding of the shifted input itself may alter ties
      EXPECT_EQ(std::set<std::uint32_t>(hull.source_index.begin(), hull.source_index.end()), want);
    }
    expectTheorem1(far, hull, 300, 17);
  }
}

TEST(Hull, FarFlatAndFarCollinear) {
  std::mt19937_64 rng(18);
  const Vec3 offset(2e6, 1e6, -3e6);
  const auto flat = randomCloud(rng, 500, offset, Vec3(1e-3, 1e-3, 0));
  const ConvexHull h2 = computeConvexHull(flat);
  EXPECT_EQ(h2.dimension, 2);
  expectValidHull(flat, h2);
  expectTheorem1(flat, h2, 300, 19);
  // Exactly collinear in double: 2e6 + k/1024 is representable.
  std::vector<Vec3> line;
  for (int i = 0; i < 100; ++i) line.push_back(offset + Vec3(1, 1, 1) * (i / 1024.0));
  const ConvexHull h1 = computeConvexHull(line);
  EXPECT_EQ(h1.dimension, 1);
  expectTheorem1(line, h1, 300, 20);
}

TEST(Hull, RejectsEmptyAndNonFinite) {
  try {
    computeConvexHull({});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::EmptyModel);
  }
  for (double bad : {std::nan(""), HUGE_VAL}) {
    try {
      computeConvexHull({Vec3(0, 0, 0), Vec3(1, bad, 0)});
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::NonFiniteValue);
      EXPECT_NE(std::string(e.what()).find("point 1"), std::string::npos) << e.what();
    }
  }
}

// Every project model, degenerate ones included.
TEST(Hull, ProjectModels) {
  const std::pair<const char*, int> models[] = {
      {"tetrahedron.obj", 3}, {"cube.off", 3},      {"cube.stl", 3},           {"flat_square.obj", 2},
      {"segment.obj", 1},     {"point.ply", 0},     {"repeated_point.obj", 0}, {"duplicates.ply", 3},
      {"torus_knot.ply", 3},  {"cloud.ply", 3},     {"cloud.obj", 3},          {"multi_object.obj", 3},
      {"scene.dae", 3},       {"scene.gltf", 3},    {"far_knot.obj", 3}};
  std::uint64_t seed = 100;
  for (const auto& [name, dimension] : models) {
    SCOPED_TRACE(name);
    const Mesh mesh = loadMesh(projectMesh(name));
    const ConvexHull hull = computeConvexHull(mesh.vertices);
    EXPECT_EQ(hull.dimension, dimension);
    expectValidHull(mesh.vertices, hull);
    expectTheorem1(mesh.vertices, hull, 300, ++seed);
  }
}

// Hull sizes of the real models against ../shared/meshes/README.md (measured there with Qhull).
TEST(Hull, RealModelsMatchTheReadme) {
  const std::pair<const char*, std::size_t> models[] = {{"dragon.ply", 2536},     {"bunny00.off", 2632},
                                                        {"armadillo.off", 557},   {"dragon_res2.ply", 925},
                                                        {"dragon_res3.ply", 373}};
  int found = 0;
  std::uint64_t seed = 200;
  for (const auto& [name, count] : models) {
    const std::string path = findRealMesh(name);
    if (path.empty()) continue;
    ++found;
    SCOPED_TRACE(name);
    const Mesh mesh = loadMesh(path);
    const auto start = std::chrono::steady_clock::now();
    const ConvexHull hull = computeConvexHull(mesh.vertices);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("[ hull     ] %-16s %7zu vertices -> %5zu hull vertices in %.4f s\n", name, mesh.vertices.size(),
                hull.vertices.size(), seconds);
    EXPECT_EQ(hull.vertices.size(), count);
    expectValidHull(mesh.vertices, hull);
    expectTheorem1(mesh.vertices, hull, 25, ++seed);
  }
  if (found == 0) GTEST_SKIP() << missingMeshMessage("dragon.ply");
}

TEST(Hull, WorksWithoutAFreeFileDescriptor) {
  // The hull used to open /dev/null for Qhull's messages and close what it got: in a process
  // that had used up its file descriptors that was fclose(nullptr), a crash.
  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_NOFILE, &saved), 0);
  rlimit low = saved;
  low.rlim_cur = std::min<rlim_t>(saved.rlim_cur, 64);
  ASSERT_EQ(setrlimit(RLIMIT_NOFILE, &low), 0);
  std::vector<int> taken;
  for (int fd; (fd = open("/dev/null", O_RDONLY)) >= 0;) taken.push_back(fd);
  const std::vector<Vec3> points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(0.1, 0.1, 0.1)};
  const ConvexHull hull = computeConvexHull(points);
  for (int fd : taken) close(fd);
  setrlimit(RLIMIT_NOFILE, &saved);
  EXPECT_FALSE(taken.empty());
  EXPECT_EQ(hull.vertices.size(), 4u);
  EXPECT_EQ(hull.facets.size(), 4u);
}

}  // namespace
}  // namespace cdist
