// Self-collision edges: a robot moving on a straight joint-space segment, checked against
// itself (every non-adjacent link pair, as `cdist ccd-robot --self-collision` does), with no
// environment. Reports per model and bound form the time per edge (median, p90), loop turns
// and exact distance calls per edge, and missed collisions against the ground truth
// (tests/robot_ccd/robot_truth.hpp: FCL distances with a Lipschitz-certified bisection).
//
// Edges: q0 random within 0.8 of each joint's limits and free of self-contact, q1 = q0 +
// N(0, 1.2 rad) per joint (seed 2026). Pairs whose meshes touch in the zero configuration
// (the IRB 2400's linkage) are skipped, as a planner's disabled-collision list would; the
// UR5 is run a second time with the pairs its SRDF (MoveIt's) disables skipped instead. The
// two forms run one after the other on each edge, the first of them alternating.
//
// Prints a Markdown table; --csv FILE also writes its rows as CSV (a header line, one line per
// model and bound form; FILE appears only when the run completes).
//
// Usage: cdist_bench_self [--edges N] [--csv FILE] [--help]   (N: default 60 per model, at least 2)
#include <cdist/ccd/robot_ccd.hpp>
#include <cdist/robot/srdf.hpp>
#include <cdist/robot/urdf.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "random_joints.hpp"
#include "robot_truth.hpp"
#include "support/mesh_paths.hpp"
#include "csv_file.hpp"

using namespace cdist;

namespace {

struct Tally {
  std::vector<double> micros;
  long turns = 0, exact_calls = 0;
  int collides = 0, missed = 0, late = 0;
};

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[std::min(v.size() - 1, std::size_t(p * double(v.size() - 1) + 0.5))];
}

const char kUsage[] =
    "usage: cdist_bench_self [--edges N] [--csv FILE] [--help]\n"
    "  --edges N   random edges per model (default 60, at least 2)\n"
    "  --csv FILE  also write the table's rows as CSV to FILE\n";

}  // namespace

int main(int argc, char** argv) {
  int edges = 60;
  std::string csv_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (a == "--edges" && i + 1 < argc) {
      edges = std::max(2, std::atoi(argv[++i]));
    } else if (a == "--csv" && i + 1 < argc && argv[i + 1][0] != '\0') {
      csv_path = argv[++i];
    } else {
      std::fputs(kUsage, stderr);
      return 2;
    }
  }
  bench::CsvFile csv;
  if (!bench::openCsv(csv, csv_path, "cdist_bench_self",
                      "model,pairs_checked,bound,edges,median_us,p90_us,turns_per_edge,distance_calls_per_edge,"
                      "reported_colliding,truth_colliding,missed,late\n"))
    return 1;
  struct Spec {
    const char* label;
    const char* urdf;
    const char* srdf;  // nullptr: none
  };
  const Spec models[] = {{"Puma 560 (arm)", "puma560/puma560_description/urdf/puma560_robot_expanded.urdf", nullptr},
                         {"IRB 2400", "irb2400/urdf/irb2400.urdf", nullptr},
                         {"UR5", "ur5/urdf/ur5_robot.urdf", nullptr},
                         {"UR5 with its SRDF", "ur5/urdf/ur5_robot.urdf", "ur5/srdf/ur5.srdf"}};
  std::printf("Self-collision edges: %d per model; times per edge in µs\n\n", edges);
  std::printf("| model | pairs checked | bound | median | p90 | loop turns per edge | exact distance calls per edge | "
              "edges reported colliding | truth: colliding | missed | toc later than truth |\n");
  std::printf("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Spec& spec : models) {
    const std::string path = cdist::testing::findRealMesh(spec.urdf);
    const std::string srdf_path = spec.srdf ? cdist::testing::findRealMesh(spec.srdf) : "";
    if (path.empty() || (spec.srdf && srdf_path.empty())) {
      std::printf("| %s | skipped: %s |\n", spec.label,
                  cdist::testing::missingMeshMessage(path.empty() ? spec.urdf : spec.srdf).c_str());
      continue;
    }
    const robot::RobotModel model = robot::loadUrdf(path);
    const robot_ccd_test::TruthScene truth(model, {});
    ccd::SelfCollisionSetup setup;
    setup.enabled = true;
    if (spec.srdf) {
      ccd::applySrdf(setup, robot::loadSrdf(srdf_path, model), model);
    } else {
      const std::vector<double> zero(model.jointVectorSize(), 0.0);
      for (const auto& [a, b] : ccd::selfCollisionPairs(model, setup))
        if (truth.distance(zero, a, b) <= 1e-3) setup.skip.push_back({model.links()[a].name, model.links()[b].name});
    }
    const ccd::RobotCcd ccd(model, {}, setup);
    auto ws = ccd.makeWorkspace();
    std::mt19937_64 rng(2026);
    std::normal_distribution<double> N(0.0, 1.2);
    Tally tally[2];
    int truth_contacts = 0;
    for (int done = 0; done < edges;) {
      const auto q0 = robot_ccd_test::randomWithinLimits(model, rng, 0.8);
      if (truth.firstTouch(q0, q0, 1e-5, ccd.selfPairs()).touches) continue;
      auto q1 = q0;
      for (double& v : q1) v += N(rng);
      ++done;
      const auto t = truth.firstTouch(q0, q1, 1e-5, ccd.selfPairs());
      truth_contacts += t.touches;
      for (int turn = 0; turn < 2; ++turn) {
        const int form = (done + turn) % 2;  // alternate which form runs first (warm caches)
        ccd::RobotCcdOptions options;
        options.bound = form == 0 ? robot::BoundForm::Chord : robot::BoundForm::Trajectory;
        options.check_limits = false;
        const auto start = std::chrono::steady_clock::now();
        const auto r = ccd.query(q0.data(), q1.data(), ws, options);
        tally[form].micros.push_back(
            std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
        tally[form].turns += r.iterations;
        tally[form].exact_calls += r.distance_calls;
        tally[form].collides += r.collides;
        tally[form].missed += t.touches && !r.collides;
        tally[form].late += t.touches && r.collides && r.toc > t.first + 1e-12;
      }
    }
    for (int form = 0; form < 2; ++form) {
      const Tally& s = tally[form];
      std::printf("| %s | %zu | %s | %.1f | %.1f | %.1f | %.2f | %d | %d | %d | %d |\n", spec.label, ccd.selfPairs().size(),
                  form == 0 ? "displacement (chord)" : "trajectory length", percentile(s.micros, 0.5),
                  percentile(s.micros, 0.9), double(s.turns) / edges, double(s.exact_calls) / edges, s.collides,
                  truth_contacts, s.missed, s.late);
      if (csv.get())
        std::fprintf(csv.get(), "%s,%zu,%s,%d,%.9g,%.9g,%.9g,%.9g,%d,%d,%d,%d\n", spec.label, ccd.selfPairs().size(),
                     form == 0 ? "chord" : "trajectory", edges, percentile(s.micros, 0.5), percentile(s.micros, 0.9),
                     double(s.turns) / edges, double(s.exact_calls) / edges, s.collides, truth_contacts, s.missed, s.late);
    }
  }
  if (!bench::commitCsv(csv, csv_path, "cdist_bench_self")) return 1;
  return 0;
}
