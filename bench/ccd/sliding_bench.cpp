// Bodies sliding and spinning just above bumpy ground: what the near triangle pairs' slabs
// (CcdOptions::triangle_slabs, ccd/src/triangle_slabs.hpp) save.
//
// A dynamics engine asks for CCD every step for a body resting on, or gliding over, the
// ground. Near a mesh the plain loop then steps by the gap over the body's whole speed,
// though the body moves almost along the ground. Generated queries (fixed seed), for each
// real model present (bunny_lowres, dragon_res4, scaled to 0.6 across), a box, a capsule and a
// cylinder, over a height field of 64 × 64 cells (8,192 triangles, 8 × 8, bumps of 0.05): the
// body starts 2e-4, 1e-3 or 1e-2 above the ground and moves 0.02–0.5 along it (a slight
// vertical part) by linear + angular motion about its centre — not turning, spinning about a
// near-vertical axis (up to 1 rad), or tumbling about any axis (up to 0.5 rad); some run
// into a bump. Each query runs with the library's default options and again with
// triangle_slabs off (the fastest of three runs each), every answer checked against the ground
// truth (tests/ccd_truth: dense sampling with bisection).
// Reported per model and starting gap: loop turns and exact distance calls per query
// (median, p90), time per query (median, p90), contacts, missed collisions and late times of
// contact, and the median ratios off / on.
// Prints a Markdown table; --csv FILE also writes its rows as CSV (FILE appears only when the
// run completes).
// Usage: ccd_sliding_bench [QUERIES] [--csv FILE] [--help]   (QUERIES: per model and gap, default 30, at least 5)
#include <cdist/ccd/ccd.hpp>
#include <cdist/mesh.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "ccd/test_helpers.hpp"
#include "ccd_truth/ground_truth.hpp"
#include "csv_file.hpp"
#include "query_runs.hpp"
#include "support/mesh_paths.hpp"

using namespace cdist;
using namespace cdist::ccd;

namespace {

constexpr double kTolerance = 1e-4;
constexpr int kRepeats = 3;

struct Query {
  Motion a, b;
  truth::TruthScene truth;
};

struct Tally {
  std::vector<double> turns, calls, micros;
  int unresolved = 0, contacts = 0, missed = 0, late = 0;
};

Tally run(const CcdChecker& checker, const std::vector<Query>& queries, const std::vector<truth::TruthResult>& truths,
          bool slabs) {
  Tally t;
  CcdOptions o;
  o.tolerance = kTolerance;
  o.triangle_slabs = slabs;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    CcdResult r;
    double best = 1e300;
    for (int rep = 0; rep < kRepeats; ++rep) {  // the fastest of a few runs: the machine is shared
      const auto t0 = std::chrono::steady_clock::now();
      r = checker.query(queries[i].a, queries[i].b, o);
      best = std::min(best, std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    }
    t.micros.push_back(best);
    t.turns.push_back(r.iterations + r.reused_steps);
    t.calls.push_back(r.distance_calls);
    t.unresolved += r.status == CcdStatus::Unresolved;
    t.contacts += r.collides;
    if (truths[i].collides && !r.collides) ++t.missed;
    if (truths[i].collides && r.collides && r.toc > truths[i].toc_hi) ++t.late;
  }
  return t;
}

// The mesh scaled to `size` across (its bounding box's longest side), centred at the origin.
Mesh scaledAndCentred(Mesh m, double size) {
  Eigen::AlignedBox3d box;
  for (const Vec3& v : m.vertices) box.extend(v);
  const double s = size / box.sizes().maxCoeff();
  for (Vec3& v : m.vertices) v = (v - box.center()) * s;
  return m;
}

const char kUsage[] =
    "usage: ccd_sliding_bench [QUERIES] [--csv FILE] [--help]\n"
    "  QUERIES     queries per model and starting gap (default 30, at least 5)\n"
    "  --csv FILE  also write the table's rows as CSV to FILE\n";

}  // namespace

int main(int argc, char** argv) {
  int n = 30;
  std::string csv_path;
  if (const int exit_code = bench::parseSizeAndCsv(argc, argv, kUsage, 5, n, csv_path); exit_code >= 0) return exit_code;
  bench::CsvFile csv;
  if (!bench::openCsv(csv, csv_path, "ccd_sliding_bench",
                      "model,gap,triangle_slabs,queries,turns_median,turns_p90,calls_median,calls_p90,us_median,us_p90,"
                      "unresolved,contacts,truth_contacts,missed,late,turns_ratio_off_over_on,us_ratio_off_over_on\n"))
    return 1;
  const Mesh ground_mesh = cdist::ccd::testing::bumpyGround(64, 8.0, 0.05);
  const Body ground = Body::mesh(ground_mesh);
  std::printf("Queries per model and gap: %d; tolerance %g; ground: %zu triangles; library defaults, with and without "
              "the triangle slabs; times: the fastest of %d runs.\n\n",
              n, kTolerance, ground_mesh.triangles.size(), kRepeats);
  std::printf("| model | gap | triangle slabs | turns median / p90 | exact distances median / p90 | µs median / p90 | "
              "contacts (truth) | missed | late | unresolved | median ratio off / on (turns, µs) |\n");
  std::printf("|---|---|---|---|---|---|---|---:|---:|---:|---|\n");
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // The bodies: the real models where present, and two primitives.
  struct Model {
    std::string name;
    Body body;
    truth::TruthBody truth;
  };
  std::vector<Model> models;
  for (const char* name : {"bunny_lowres.ply", "dragon_res4.ply"}) {
    const std::string path = cdist::testing::findRealMesh(name);
    if (path.empty()) {
      std::printf("| %s | skipped: %s |\n", name, cdist::testing::missingMeshMessage(name).c_str());
      continue;
    }
    const Mesh mesh = scaledAndCentred(loadMesh(path), 0.6);
    models.push_back({name, Body::mesh(mesh), truth::meshBody(mesh)});
  }
  const Vec3 box_sides(0.5, 0.4, 0.3);
  models.push_back({"box 0.5 × 0.4 × 0.3", Body::box(box_sides), truth::boxBody(box_sides)});
  models.push_back({"capsule r 0.15 length 0.4", Body::capsule(0.15, 0.4), truth::capsuleBody(0.15, 0.4)});
  models.push_back({"cylinder r 0.15 length 0.4", Body::cylinder(0.15, 0.4), truth::cylinderBody(0.15, 0.4)});
  for (const Model& model : models) {
    const char* name = model.name.c_str();
    const Body& body = model.body;
    const CcdChecker checker(body, ground);
    for (double gap : {2e-4, 1e-3, 1e-2}) {
      std::vector<Query> queries;
      std::vector<truth::TruthResult> truths;
      int truth_contacts = 0;
      for (int k = 0; k < n; ++k) {
        Pose start = makePose(Vec3(2 * u(rng), 2 * u(rng), 0.5), u(rng), u(rng), u(rng), u(rng));
        start = cdist::ccd::testing::placedAbove(body, ground, start, gap);
        const Vec3 c = start.translation();
        const double speed = 0.02 + 0.48 * (0.5 + 0.5 * u(rng));
        const Vec3 v = speed * Vec3(u(rng), u(rng), 0).normalized() + Vec3(0, 0, 0.02 * speed * u(rng));
        Vec3 w = Vec3::Zero();
        if (k % 3 == 1) w = (0.5 + 0.5 * u(rng)) * Vec3(0.2 * u(rng), 0.2 * u(rng), 1.0).normalized();
        if (k % 3 == 2) w = 0.5 * (0.5 + 0.5 * u(rng)) * cdist::ccd::testing::randomVec(rng).normalized();
        Query q;
        q.a = Motion::linearAngular(start, c, v, w);
        q.b = Motion::stationary(Pose::Identity());
        q.truth.a = model.truth, q.truth.a.pose = start, q.truth.a.motion = truth::linearAngularMotion(c, v, w);
        q.truth.b = truth::meshBody(ground_mesh), q.truth.b.motion = truth::staticMotion();
        truths.push_back(truth::groundTruth(q.truth));
        truth_contacts += truths.back().collides;
        queries.push_back(q);
      }
      const Tally on = run(checker, queries, truths, true), off = run(checker, queries, truths, false);
      const double turns_ratio = bench::percentile(off.turns, 0.5) / bench::percentile(on.turns, 0.5);
      const double us_ratio = bench::percentile(off.micros, 0.5) / bench::percentile(on.micros, 0.5);
      for (const Tally* t : {&on, &off}) {
        const bool is_on = t == &on;
        std::printf("| %s | %g | %s | %.0f / %.0f | %.0f / %.0f | %.0f / %.0f | %d (%d) | %d | %d | %d | ", name, gap,
                    is_on ? "on (default)" : "off", bench::percentile(t->turns, 0.5), bench::percentile(t->turns, 0.9),
                    bench::percentile(t->calls, 0.5), bench::percentile(t->calls, 0.9), bench::percentile(t->micros, 0.5),
                    bench::percentile(t->micros, 0.9), t->contacts, truth_contacts, t->missed, t->late, t->unresolved);
        if (is_on) std::printf("%.1f, %.1f |\n", turns_ratio, us_ratio);
        else std::printf(" |\n");
        if (csv.get()) {
          std::fprintf(csv.get(), "%s,%g,%s,%zu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%d,%d,%d,%d,", name, gap,
                       is_on ? "on" : "off", queries.size(), bench::percentile(t->turns, 0.5),
                       bench::percentile(t->turns, 0.9), bench::percentile(t->calls, 0.5), bench::percentile(t->calls, 0.9),
                       bench::percentile(t->micros, 0.5), bench::percentile(t->micros, 0.9), t->unresolved, t->contacts,
                       truth_contacts, t->missed, t->late);
          if (is_on) std::fprintf(csv.get(), "%.9g,%.9g\n", turns_ratio, us_ratio);
          else std::fprintf(csv.get(), ",\n");
        }
      }
    }
  }
  if (!bench::commitCsv(csv, csv_path, "ccd_sliding_bench")) return 1;
  return 0;
}
