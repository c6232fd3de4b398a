// What a batch call costs against a plain loop over the same queries, by batch size: a
// dynamics engine's step hands ccdBatch anything from one pair to thousands.
//
// Two workloads, each a set of independent one-step queries (linear + angular motions, as an
// integrator makes them): `cheap`, a box dropping towards a slab at up to 3 turns per step
// (about a microsecond per query), and `mesh`, the torus knot (meshes/torus_knot.ply) tumbling
// past a second one (tens of microseconds, some exact mesh distances). For batch sizes 1 … 4096
// it times, interleaved, a plain loop of query() calls and ccdBatch() with every hardware
// thread (median of `rounds` rounds each), and prints the ratio batch / loop: below 1 the
// batch gains, above 1 it loses. Uses only the public API.
// Usage: ccd_batch_bench [--rounds N] [--csv FILE]
#include <cdist/ccd/ccd.hpp>
#include <cdist/mesh.hpp>

#include "support/box_drops.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

using namespace cdist;
using namespace cdist::ccd;

namespace {

constexpr double kPi = 3.14159265358979323846;

Pose at(double x, double y, double z) { return Pose(Eigen::Translation3d(x, y, z)); }

// The knot (bounding radius about 1.4 in its units) passing a copy of itself at the origin.
std::vector<CcdQuery> passes(std::mt19937_64& rng, std::size_t count) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<CcdQuery> queries;
  for (std::size_t i = 0; i < count; ++i) {
    const Pose start = at(-3.0, 0.6 * u(rng), 0.6 * u(rng));
    queries.push_back({Motion::linearAngular(start, start.translation(), Vec3(3.0 + 0.5 * u(rng), 0, 0),
                                             Vec3(u(rng), u(rng), 2 * kPi * u(rng))),
                       Motion::stationary(at(0, 0, 0))});
  }
  return queries;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int rounds = 31;
  std::string csv_path;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--rounds") && i + 1 < argc) rounds = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--csv") && i + 1 < argc) csv_path = argv[++i];
    else if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::printf("usage: ccd_batch_bench [--rounds N] [--csv FILE]\n");
      return 0;
    } else {
      std::fprintf(stderr, "usage: ccd_batch_bench [--rounds N] [--csv FILE]\n");
      return 2;
    }
  }
  const Mesh knot = loadMesh(std::string(CDIST_SOURCE_DIR) + "/meshes/torus_knot.ply");
  struct Workload {
    const char* name;
    CcdChecker checker;
    std::vector<CcdQuery> queries;
  };
  std::mt19937_64 rng(5);
  std::vector<Workload> workloads;
  workloads.push_back({"cheap", CcdChecker(Body::box(Vec3(0.4, 0.3, 0.2)), Body::box(Vec3(3, 3, 0.1))), testing::boxDrops(rng, 4096)});
  workloads.push_back({"mesh", CcdChecker(Body::mesh(knot), Body::mesh(knot)), passes(rng, 4096)});

  std::FILE* csv = csv_path.empty() ? nullptr : std::fopen(csv_path.c_str(), "w");
  if (!csv_path.empty() && !csv) {
    std::fprintf(stderr, "ccd_batch_bench: cannot write %s\n", csv_path.c_str());
    return 1;
  }
  if (csv) std::fprintf(csv, "workload,batch,loop_us,batch_us,ratio\n");
  std::printf("hardware threads: %u; median of %d rounds, µs per batch\n\n", std::thread::hardware_concurrency(), rounds);
  std::printf("| workload | batch | plain loop µs | ccdBatch µs | ccdBatch / loop |\n|---|---:|---:|---:|---:|\n");
  for (auto& w : workloads) {
    for (std::size_t n : {1u, 2u, 4u, 8u, 16u, 64u, 256u, 1024u, 4096u}) {
      std::vector<CcdResult> out(n);
      std::vector<double> loop_us, batch_us;
      for (int round = 0; round < rounds; ++round) {
        auto t0 = std::chrono::steady_clock::now();
        ccdBatch(w.checker, w.queries.data(), n, out.data());
        auto t1 = std::chrono::steady_clock::now();
        for (std::size_t i = 0; i < n; ++i) out[i] = w.checker.query(w.queries[i].a, w.queries[i].b);
        auto t2 = std::chrono::steady_clock::now();
        batch_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
        loop_us.push_back(std::chrono::duration<double, std::micro>(t2 - t1).count());
      }
      const double l = median(loop_us), b = median(batch_us);
      std::printf("| %s | %zu | %.1f | %.1f | %.2f |\n", w.name, n, l, b, b / l);
      if (csv) std::fprintf(csv, "%s,%zu,%.3f,%.3f,%.4f\n", w.name, n, l, b, b / l);
    }
  }
  if (csv && std::fclose(csv) != 0) {
    std::fprintf(stderr, "ccd_batch_bench: cannot write %s\n", csv_path.c_str());
    return 1;
  }
  return 0;
}
