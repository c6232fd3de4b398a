// Consecutive queries of one pair, as a dynamics engine makes them (one per time step): what
// handing each query the state the previous one ended with (CcdWarmStart) saves.
//
// For each pair, 24 paths: body A passes body B (static) at a random closest approach, from
// clearly apart to about a tenth of their size into each other, while turning at up to 0.6 rad
// per step; each path is cut into 60 steps, and each step is one query over [k/60, (k+1)/60].
// The same steps run cold (no warm start: every query starts from nothing) and warm (one
// CcdWarmStart per path). Reported: time per step (median, p90, mean — the mean is where the
// exact distances show), exact distance calls per step, and how often the two runs' answers
// differ (status, or time of contact by more than 10⁻³ of the step; a near miss within the
// tolerance may legitimately end either way). Prints a Markdown table; --csv FILE also writes
// its rows as CSV (a header line, one line per pair; FILE appears only when the run completes).
// Usage: ccd_warm_start_bench [PATHS] [--csv FILE] [--help]   (PATHS: per pair, default 24, at least 2)
#include <cdist/ccd/ccd.hpp>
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

constexpr int kSteps = 60;

using Run = bench::QueryRun;
using bench::percentile;

using bench::mean;

// The paths of one pair: A's linear + angular motion past B (at the origin).
std::vector<Motion> paths(double size, int count) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(-1, 1), u01(0, 1);
  std::vector<Motion> out;
  for (int i = 0; i < count; ++i) {
    Pose q0 = Pose(Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized());
    const double offset = size * (0.25 + 0.6 * u01(rng));  // centre line's distance from B's centre
    q0.translation() = Vec3(-1.5 * size, offset, 0.2 * size * u(rng));
    const Vec3 w = Vec3(u(rng), u(rng), u(rng)).normalized() * (0.6 * kSteps * u01(rng));
    out.push_back(Motion::linearAngular(q0, q0.translation(), Vec3(3.0 * size, 0, 0), w));
  }
  return out;
}

Run runSteps(const CcdChecker& checker, const std::vector<Motion>& motions, bool warm_start) {
  Run run;
  const Motion still = Motion::stationary(Pose::Identity());
  CcdOptions options;
  for (const Motion& m : motions) {
    CcdWarmStart warm;
    for (int k = 0; k < kSteps; ++k) {
      const Motion step = m.restricted(double(k) / kSteps, double(k + 1) / kSteps);
      const auto t0 = std::chrono::steady_clock::now();
      const CcdResult r = warm_start ? checker.query(step, still, options, warm) : checker.query(step, still, options);
      const auto t1 = std::chrono::steady_clock::now();
      run.micros.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      run.distance_calls += r.distance_calls;
      run.results.push_back(r);
    }
  }
  run.distance_calls /= double(run.results.size());
  return run;
}

struct Pair {
  std::string name;
  Body a, b;
};

const char kUsage[] =
    "usage: ccd_warm_start_bench [PATHS] [--csv FILE] [--help]\n"
    "  PATHS       paths per pair, 60 steps each (default 24, at least 2)\n"
    "  --csv FILE  also write the table's rows as CSV to FILE\n";

}  // namespace

int main(int argc, char** argv) {
  int count = 24;
  std::string csv_path;
  if (const int exit_code = bench::parseSizeAndCsv(argc, argv, kUsage, 2, count, csv_path); exit_code >= 0)
    return exit_code;
  bench::CsvFile csv;
  if (!bench::openCsv(csv, csv_path, "ccd_warm_start_bench",
                      "pair,paths,steps,cold_median_us,cold_p90_us,cold_mean_us,cold_distance_calls_per_step,"
                      "warm_median_us,warm_p90_us,warm_mean_us,warm_distance_calls_per_step,mean_cold_over_warm,"
                      "steps_in_contact,answers_differ\n"))
    return 1;
  std::vector<Pair> pairs;
  auto model = [](const char* name) {
    const std::string path = cdist::testing::findRealMesh(name);
    if (path.empty()) std::printf("skipped %s: %s\n", name, cdist::testing::missingMeshMessage(name).c_str());
    return path;
  };
  const std::string dragon = model("dragon_res4.ply"), bunny = model("bunny_lowres.ply"),
                    armadillo = model("armadillo.off");
  if (!dragon.empty() && !bunny.empty())
    pairs.push_back({"dragon_res4-bunny_lowres", Body::mesh(loadMesh(dragon)), Body::mesh(loadMesh(bunny))});
  if (!armadillo.empty()) {
    const Mesh m = loadMesh(armadillo);
    const double s = modelSize(m.vertices);
    pairs.push_back({"armadillo-box", Body::mesh(m), Body::box(Vec3(0.5 * s, 0.5 * s, 0.5 * s))});
  }
  pairs.push_back({"box-box", Body::box(Vec3(1.0, 0.3, 0.6)), Body::box(Vec3(0.8, 0.8, 0.8))});
  pairs.push_back({"capsule-box", Body::capsule(0.2, 1.0), Body::box(Vec3(0.8, 0.8, 0.8))});

  std::printf("| pair | steps | cold median µs | p90 | mean | exact calls per step | warm median µs | p90 | mean | "
              "exact calls per step | mean cold / warm | steps in contact | answers differ |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Pair& p : pairs) {
    const CcdChecker checker(p.a, p.b);
    const double size = 2 * std::max(p.a.boundingRadius(), p.b.boundingRadius());
    const std::vector<Motion> motions = paths(size, count);
    runSteps(checker, motions, true);  // warm-up (caches, page faults)
    const Run cold = runSteps(checker, motions, false), warm = runSteps(checker, motions, true);
    int differ = 0, contact = 0;
    for (std::size_t k = 0; k < cold.results.size(); ++k) {
      const CcdResult &c = cold.results[k], &w = warm.results[k];
      contact += c.collides;
      differ += c.status != w.status || (c.collides && std::abs(c.toc - w.toc) > 1e-3);
    }
    std::printf("| %s | %zu | %.1f | %.1f | %.1f | %.2f | %.1f | %.1f | %.1f | %.2f | %.2f | %d | %d |\n", p.name.c_str(),
                cold.results.size(), percentile(cold.micros, 0.5), percentile(cold.micros, 0.9), mean(cold.micros),
                cold.distance_calls, percentile(warm.micros, 0.5), percentile(warm.micros, 0.9), mean(warm.micros),
                warm.distance_calls, mean(cold.micros) / mean(warm.micros), contact, differ);
    if (csv.get())
      std::fprintf(csv.get(), "%s,%d,%zu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%d\n", p.name.c_str(), count,
                   cold.results.size(), percentile(cold.micros, 0.5), percentile(cold.micros, 0.9), mean(cold.micros),
                   cold.distance_calls, percentile(warm.micros, 0.5), percentile(warm.micros, 0.9), mean(warm.micros),
                   warm.distance_calls, mean(cold.micros) / mean(warm.micros), contact, differ);
  }
  if (!bench::commitCsv(csv, csv_path, "ccd_warm_start_bench")) return 1;
  return 0;
}
