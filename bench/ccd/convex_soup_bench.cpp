// Convex meshes stored as triangle soups (every triangle with its own three vertices, as STL
// files and many exporters write them): what recognising them as closed convex surfaces
// (ccd/src/convex_surface.hpp: copies welded, vertices on faces and edges allowed) saves.
//
// For each real model, the soup of its convex hull (scaled to unit size) falls past a box
// while spinning (linear + angular motion, 0–2π per query). The same queries run on the soup
// as recognised (the hull-only convex path) and on a copy with one vertex nudged by 1e-12
// (the same geometry, no longer closed: measured as a general mesh with FCL's BVH distance).
// Both answers are compared (status and time of contact); times are medians and p90 of one
// run. Prints a Markdown table; --csv FILE also writes its rows as CSV (a header line, one line
// per model; FILE appears only when the run completes).
// Usage: ccd_convex_soup_bench [QUERIES] [--csv FILE] [--help]   (QUERIES: per model, default 400, at least 10)
#include <cdist/ccd/ccd.hpp>
#include <cdist/hull.hpp>
#include <cdist/mesh.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "query_runs.hpp"
#include "support/mesh_paths.hpp"
#include "csv_file.hpp"

using namespace cdist;
using namespace cdist::ccd;

namespace {

Mesh soupOfHull(const std::vector<Vec3>& points) {
  const ConvexHull hull = computeConvexHull(points);
  Mesh soup;
  double extent = 0;
  for (const Vec3& v : hull.vertices) extent = std::max(extent, (v - hull.vertices[0]).norm());
  for (const auto& t : hull.facets) {
    const auto base = static_cast<std::uint32_t>(soup.vertices.size());
    for (std::uint32_t i : t) soup.vertices.push_back((hull.vertices[i] - hull.vertices[0]) / extent);
    soup.triangles.push_back({base, base + 1, base + 2});
  }
  return soup;
}

using Run = bench::QueryRun;
using bench::percentile;

Run runQueries(const Body& a, int queries) {
  const CcdChecker checker(a, Body::box(Vec3(4, 4, 0.3)));
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(-1, 1);
  Run run;
  for (int k = 0; k < queries; ++k) {
    Pose q0 = Pose::Identity();
    q0.translation() = Vec3(u(rng), u(rng), 2.0);
    const Vec3 w = Vec3(u(rng), u(rng), u(rng)).normalized() * (M_PI * (1 + u(rng)));
    const Motion ma = Motion::linearAngular(q0, q0.translation(), Vec3(u(rng), u(rng), -2.0 - u(rng)), w);
    const auto t0 = std::chrono::steady_clock::now();
    const CcdResult r = checker.query(ma, Motion::stationary(Pose::Identity()));
    const auto t1 = std::chrono::steady_clock::now();
    run.micros.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    run.distance_calls += r.distance_calls;
    run.results.push_back(r);
  }
  run.distance_calls /= queries;
  return run;
}

const char kUsage[] =
    "usage: ccd_convex_soup_bench [QUERIES] [--csv FILE] [--help]\n"
    "  QUERIES     queries per model (default 400, at least 10)\n"
    "  --csv FILE  also write the table's rows as CSV to FILE\n";

}  // namespace

int main(int argc, char** argv) {
  int queries = 400;
  std::string csv_path;
  if (const int exit_code = bench::parseSizeAndCsv(argc, argv, kUsage, 10, queries, csv_path); exit_code >= 0)
    return exit_code;
  bench::CsvFile csv;
  if (!bench::openCsv(csv, csv_path, "ccd_convex_soup_bench",
                      "model,soup_vertices,soup_triangles,recognised_convex,queries,convex_median_us,convex_p90_us,"
                      "convex_distance_calls_per_query,general_median_us,general_p90_us,"
                      "general_distance_calls_per_query,speedup,answers_differ\n"))
    return 1;
  std::printf("| model | soup vertices (triangles) | recognised convex | median µs | p90 µs | exact distance calls per query | "
              "general-mesh median µs | p90 µs | exact distance calls per query | speedup (medians) | answers differ |\n");
  std::printf("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const char* name : {"bunny00.off", "armadillo.off", "dragon_res3.ply", "dragon.ply"}) {
    const std::string path = cdist::testing::findRealMesh(name);
    if (path.empty()) {
      std::printf("| %s | skipped: %s |\n", name, cdist::testing::missingMeshMessage(name).c_str());
      continue;
    }
    const Mesh soup = soupOfHull(loadMesh(path).vertices);
    Mesh nudged = soup;
    nudged.vertices[0].x() += 1e-12;
    const Body convex = Body::mesh(soup), general = Body::mesh(nudged);
    const Run fast = runQueries(convex, queries), slow = runQueries(general, queries);
    int differ = 0;  // status, or time of contact beyond the two loops' tolerance
    for (int k = 0; k < queries; ++k)
      differ += fast.results[k].status != slow.results[k].status ||
                std::abs(fast.results[k].toc - slow.results[k].toc) > 1e-3;
    std::printf("| %s | %zu (%zu) | %s | %.1f | %.1f | %.2f | %.1f | %.1f | %.2f | %.1f | %d of %d |\n", name,
                soup.vertices.size(), soup.triangles.size(), convex.isClosedConvexMesh() ? "yes" : "no",
                percentile(fast.micros, 0.5), percentile(fast.micros, 0.9), fast.distance_calls,
                percentile(slow.micros, 0.5), percentile(slow.micros, 0.9), slow.distance_calls,
                percentile(slow.micros, 0.5) / percentile(fast.micros, 0.5), differ, queries);
    if (csv.get())
      std::fprintf(csv.get(), "%s,%zu,%zu,%s,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d\n", name, soup.vertices.size(),
                   soup.triangles.size(), convex.isClosedConvexMesh() ? "yes" : "no", queries, percentile(fast.micros, 0.5),
                   percentile(fast.micros, 0.9), fast.distance_calls, percentile(slow.micros, 0.5),
                   percentile(slow.micros, 0.9), slow.distance_calls,
                   percentile(slow.micros, 0.5) / percentile(fast.micros, 0.5), differ);
  }
  if (!bench::commitCsv(csv, csv_path, "ccd_convex_soup_bench")) return 1;
  return 0;
}
