// What building a CCD body costs: time per Body (the DISP model, FCL's geometry, the hull
// support points, the convex cover and, for meshes, FCL's BVH) and the memory each body
// holds, for the primitives and for meshes from a tetrahedron to the real models. A dynamics
// engine or a planner builds its bodies once, but it builds all of them: this is the price.
//
// Time: each build timed alone (steady_clock), median and p90 over as many builds as fit in
// about half a second (at least 3, at most 2,000). Memory: the bytes allocated with operator
// new (counted by this program's replacement of it, with malloc_usable_size) that up to HELD
// bodies (default 200) hold, per body, in KB — what std containers, Eigen and FCL's BVH
// allocate; not Qhull's scratch, which it frees.
// Usage: ccd_body_build_bench [HELD] [--csv FILE] [--help]
#include <cdist/ccd/body.hpp>
#include <cdist/mesh.hpp>

#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <new>
#include <string>
#include <vector>

#include "csv_file.hpp"
#include "support/mesh_paths.hpp"

using namespace cdist;
using namespace cdist::ccd;

namespace {

std::atomic<long long> g_live_bytes{0};

}  // namespace

// Counting replacements of the global operator new and delete (the sized and aligned forms
// forward to these two in libstdc++).
void* operator new(std::size_t size) {
  void* p = std::malloc(size ? size : 1);
  if (!p) throw std::bad_alloc();
  g_live_bytes += static_cast<long long>(malloc_usable_size(p));
  return p;
}
void operator delete(void* p) noexcept {
  if (!p) return;
  g_live_bytes -= static_cast<long long>(malloc_usable_size(p));
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }

namespace {

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double rank = p * double(v.size() - 1);
  const auto lo = static_cast<std::size_t>(rank);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (rank - double(lo)) * (v[hi] - v[lo]);
}

struct Row {
  std::string name;
  std::size_t triangles = 0, hull_vertices = 0;
  int builds = 0;
  double median_us = 0, p90_us = 0, kb_per_body = 0;
};

Row measure(const std::string& name, std::size_t triangles, int max_held, const std::function<Body()>& build) {
  Row row;
  row.name = name, row.triangles = triangles;
  std::vector<double> micros;
  double spent = 0;
  while (micros.size() < 3 || (spent < 0.5 && micros.size() < 2000)) {
    const auto t0 = std::chrono::steady_clock::now();
    const Body body = build();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    micros.push_back(1e6 * s), spent += s;
    row.hull_vertices = body.dispModel().hull().vertices.size();
  }
  row.builds = static_cast<int>(micros.size());
  row.median_us = percentile(micros, 0.5), row.p90_us = percentile(micros, 0.9);
  const int held = std::clamp(row.builds, 3, max_held);
  std::vector<Body> bodies;
  bodies.reserve(static_cast<std::size_t>(held));
  const long long before = g_live_bytes;
  for (int i = 0; i < held; ++i) bodies.push_back(build());
  row.kb_per_body = double(g_live_bytes - before) / held / 1024.0;
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  const char* usage =
      "usage: ccd_body_build_bench [HELD] [--csv FILE]\n"
      "  time per Body build (median, p90) and memory per body\n"
      "  (operator new bytes held by up to HELD bodies, default 200)\n";
  int held = 200;
  std::string csv_path;
  if (const int code = bench::parseSizeAndCsv(argc, argv, usage, 3, held, csv_path); code >= 0) return code;
  bench::CsvFile csv;
  const char* header = "body,triangles,hull_vertices,builds,median_us,p90_us,kb_per_body\n";
  if (!bench::openCsv(csv, csv_path, "ccd_body_build_bench", header)) return 1;
  std::vector<Row> rows;
  rows.push_back(measure("box", 0, held, [] { return Body::box(Vec3(1, 2, 3)); }));
  rows.push_back(measure("sphere", 0, held, [] { return Body::sphere(1); }));
  rows.push_back(measure("capsule", 0, held, [] { return Body::capsule(1, 2); }));
  rows.push_back(measure("cylinder", 0, held, [] { return Body::cylinder(1, 2); }));
  for (const char* file : {"tetrahedron.obj", "torus_knot.ply"}) {
    const Mesh mesh = loadMesh(testing::projectMesh(file));
    rows.push_back(measure(file, mesh.triangles.size(), held, [&] { return Body::mesh(mesh); }));
  }
  for (const char* file : {"bunny_lowres.ply", "dragon_res4.ply", "dragon_res3.ply", "bunny00.off"}) {
    const std::string path = testing::findRealMesh(file);
    if (path.empty()) {
      std::fprintf(stderr, "skipping %s: %s\n", file, testing::missingMeshMessage(file).c_str());
      continue;
    }
    const Mesh mesh = loadMesh(path);
    rows.push_back(measure(file, mesh.triangles.size(), held, [&] { return Body::mesh(mesh); }));
  }
  std::printf("| body | triangles | hull vertices | builds | median µs | p90 µs | KB per body |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& r : rows) {
    std::printf("| %s | %zu | %zu | %d | %.1f | %.1f | %.1f |\n", r.name.c_str(), r.triangles, r.hull_vertices, r.builds,
                r.median_us, r.p90_us, r.kb_per_body);
    if (csv.get())
      std::fprintf(csv.get(), "%s,%zu,%zu,%d,%.3f,%.3f,%.1f\n", r.name.c_str(), r.triangles, r.hull_vertices, r.builds,
                   r.median_us, r.p90_us, r.kb_per_body);
  }
  if (csv.get() && !csv.commit()) {
    std::fprintf(stderr, "ccd_body_build_bench: cannot write %s\n", csv_path.c_str());
    return 1;
  }
  return 0;
}
