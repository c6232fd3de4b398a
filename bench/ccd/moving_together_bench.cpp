// Bodies that move together, or a small body near the axis of a spinning one: what the
// relative-motion bound (CcdOptions::relative_motion, ccd/src/relative_bound.hpp) saves.
//
// Three families of generated queries (fixed seed), each run with the library's default
// options and again with relative_motion off, every answer checked against the ground truth
// (tests/ccd_truth: dense sampling with bisection):
//  - stack:   a box resting a few tolerances above another, both moved by a rigid-body
//             integrator's velocities of one body (v_B = v_A + ω × (c_B − c_A), each turning
//             about its own centre, up to 0.5 rad), B sometimes turning slightly faster (a tilt
//             that may bring its corner down: a contact);
//  - carrier: a gripper (box) and the part it holds (the bunny, a mesh) carried from one pose
//             to another, each body's motion given as `screw_to` between its own two poses (so
//             the two screws are the same motion given about different points), up to π;
//  - fork:    a fork (a mesh: two prongs 1 apart joined by a bridge) spinning 2π–20π about
//             its axis over a pin (a capsule) standing near that axis (0.02–0.3 from it)
//             between the prongs, just below the bridge, as a socket turns over a bolt: the
//             pin is inside the fork's convex hull, so the hull slabs cannot separate them.
// Reported per family and setting: loop turns per query (iterations + reused steps; median,
// p90), time per query (median, p90), unresolved answers (budget: the default 10,000 turns),
// missed collisions and late times of contact against the ground truth.
// Prints a Markdown table; --csv FILE also writes its rows as CSV (a header line, one line per
// family and setting; FILE appears only when the run completes).
// Usage: ccd_moving_together_bench [QUERIES] [--csv FILE] [--help]   (QUERIES: per family, default 100, at least 10)
#include <cdist/ccd/ccd.hpp>
#include <cdist/mesh.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "ccd/test_helpers.hpp"
#include "ccd_truth/ground_truth.hpp"
#include "query_runs.hpp"
#include "support/mesh_paths.hpp"
#include "csv_file.hpp"

using namespace cdist;
using namespace cdist::ccd;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTolerance = 1e-4;

// One generated query: the bodies (with their ground-truth twins) and motions.
struct Query {
  const CcdChecker* checker = nullptr;
  Motion a, b;
  truth::TruthScene truth;
};

struct Tally {
  std::vector<double> turns, micros;
  int unresolved = 0, missed = 0, late = 0, contacts = 0;
};

Tally run(const std::vector<Query>& queries, const std::vector<truth::TruthResult>& truths, bool relative) {
  Tally t;
  CcdOptions o;
  o.tolerance = kTolerance;
  o.relative_motion = relative;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const Query& q = queries[i];
    const auto t0 = std::chrono::steady_clock::now();
    const CcdResult r = q.checker->query(q.a, q.b, o);
    const auto t1 = std::chrono::steady_clock::now();
    t.micros.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    t.turns.push_back(r.iterations + r.reused_steps);
    t.unresolved += r.status == CcdStatus::Unresolved;
    t.contacts += r.status == CcdStatus::Contact || r.status == CcdStatus::InitialContact;
    if (truths[i].collides && !r.collides) ++t.missed;
    if (truths[i].collides && r.collides && r.toc > truths[i].toc_hi) ++t.late;
  }
  return t;
}

Pose at(const Vec3& p) { return Pose(Eigen::Translation3d(p)); }

// Appends the closed box mesh [lo, hi] (testing::boxMesh) to m.
void addBox(Mesh& m, const Vec3& lo, const Vec3& hi) {
  const Mesh box = cdist::ccd::testing::boxMesh(hi - lo, 0.5 * (lo + hi));
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), box.vertices.begin(), box.vertices.end());
  for (const auto& t : box.triangles) m.triangles.push_back({base + t[0], base + t[1], base + t[2]});
}

const char kUsage[] =
    "usage: ccd_moving_together_bench [QUERIES] [--csv FILE] [--help]\n"
    "  QUERIES     queries per family (default 100, at least 10)\n"
    "  --csv FILE  also write the table's rows as CSV to FILE\n";

}  // namespace

int main(int argc, char** argv) {
  int n = 100;
  std::string csv_path;
  if (const int exit_code = bench::parseSizeAndCsv(argc, argv, kUsage, 10, n, csv_path); exit_code >= 0)
    return exit_code;
  bench::CsvFile csv;
  if (!bench::openCsv(csv, csv_path, "ccd_moving_together_bench",
                      "family,relative_motion,queries,turns_median,turns_p90,us_median,us_p90,unresolved,contacts,"
                      "truth_contacts,missed,late,turns_ratio_off_over_on,us_ratio_off_over_on\n"))
    return 1;
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto unit = [&] { return Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized(); };

  // Bodies.
  const Vec3 base_sides(1.0, 1.0, 0.5), top_sides(0.6, 0.4, 0.3), gripper_sides(0.3, 0.3, 0.3);
  const CcdChecker stack(Body::box(base_sides), Body::box(top_sides));
  const std::string bunny_path = cdist::testing::findRealMesh("bunny_lowres.ply");
  Mesh part = bunny_path.empty() ? Mesh{} : loadMesh(bunny_path);
  // The bunny scaled to about 0.5 across, its lowest point at z = 0 of its own frame.
  double lo = 1e300, extent = 0;
  for (const Vec3& v : part.vertices) lo = std::min(lo, v.z());
  for (const Vec3& v : part.vertices) extent = std::max(extent, (v - part.vertices[0]).norm());
  for (Vec3& v : part.vertices) v = (v - Vec3(0, 0, lo)) * (0.5 / std::max(extent, 1e-300));
  std::unique_ptr<CcdChecker> carrier;
  if (!part.vertices.empty()) carrier = std::make_unique<CcdChecker>(Body::box(gripper_sides), Body::mesh(part));
  // The fork: a bridge 1.2 × 0.2 × 0.1 on top of two prongs reaching down to z = −0.4.
  Mesh fork;
  addBox(fork, Vec3(-0.6, -0.1, 0.3), Vec3(0.6, 0.1, 0.4));
  addBox(fork, Vec3(-0.6, -0.1, -0.4), Vec3(-0.5, 0.1, 0.3));
  addBox(fork, Vec3(0.5, -0.1, -0.4), Vec3(0.6, 0.1, 0.3));
  const double pin_radius = 0.03, pin_length = 0.4;
  const CcdChecker fork_pin(Body::mesh(fork), Body::capsule(pin_radius, pin_length));

  std::vector<std::pair<std::string, std::vector<Query>>> families(3);
  families[0].first = "stack", families[1].first = "carrier", families[2].first = "fork";
  for (int k = 0; k < n; ++k) {
    {  // stack
      Query q;
      q.checker = &stack;
      const double gap = kTolerance * (2 + 48 * u(rng));
      const Pose qa = at(Vec3(u(rng), u(rng), u(rng)));
      const Pose qb = at(qa.translation() + Vec3(0.4 * (u(rng) - 0.5), 0.6 * (u(rng) - 0.5), 0.25 + 0.15 + gap));
      const Vec3 w = unit() * (0.5 * u(rng)), v = unit() * (1 + 2 * u(rng));
      const Vec3 wb = w + (k % 4 == 0 ? Vec3(0.1 * u(rng), 0, 0) : Vec3::Zero());
      const Vec3 vb = v + w.cross(qb.translation() - qa.translation());
      q.a = Motion::linearAngular(qa, qa.translation(), v, w);
      q.b = Motion::linearAngular(qb, qb.translation(), vb, wb);
      q.truth.a = truth::boxBody(base_sides), q.truth.a.pose = qa;
      q.truth.a.motion = truth::linearAngularMotion(qa.translation(), v, w);
      q.truth.b = truth::boxBody(top_sides), q.truth.b.pose = qb;
      q.truth.b.motion = truth::linearAngularMotion(qb.translation(), vb, wb);
      families[0].second.push_back(q);
    }
    if (carrier) {  // carrier: the part held below the gripper, a few tolerances apart
      Query q;
      q.checker = carrier.get();
      const double gap = kTolerance * (2 + 48 * u(rng));
      Pose qa = at(Vec3(u(rng), u(rng), u(rng)));
      qa.linear() = Eigen::AngleAxisd(2 * kPi * u(rng), unit()).toRotationMatrix();
      // The part's frame: below the gripper's bottom face (z = −0.15), upside down.
      Pose held = at(Vec3(0, 0, -0.15 - gap));
      held.linear() = Eigen::AngleAxisd(kPi, Vec3::UnitX()).toRotationMatrix();
      const Pose qb = qa * held;
      Pose move = at(unit() * (2 * u(rng)));
      move.linear() = Eigen::AngleAxisd(kPi * u(rng), unit()).toRotationMatrix();
      const Pose qa1 = move * qa, qb1 = qa1 * held;
      q.a = Motion::screwTo(qa, qa1), q.b = Motion::screwTo(qb, qb1);
      q.truth.a = truth::boxBody(gripper_sides), q.truth.a.pose = qa, q.truth.a.motion = truth::screwToMotion(qa, qa1);
      q.truth.b = truth::meshBody(part), q.truth.b.pose = qb, q.truth.b.motion = truth::screwToMotion(qb, qb1);
      families[1].second.push_back(q);
    }
    {  // fork: it spins about z; the pin's top is just below the bridge (z = 0.3)
      Query q;
      q.checker = &fork_pin;
      const double angle = 2 * kPi * (1 + 9 * u(rng)), offset = 0.02 + 0.28 * u(rng);
      const double clearance = kTolerance * (2 + 98 * u(rng));
      const Pose qb = at(Vec3(offset, 0, 0.3 - clearance - pin_radius - 0.5 * pin_length));
      q.a = Motion::screw(Pose::Identity(), Vec3::Zero(), Vec3::UnitZ(), angle, 0.0);
      q.b = Motion::stationary(qb);
      q.truth.a = truth::meshBody(fork), q.truth.a.motion = truth::screwMotion(Vec3::Zero(), Vec3::UnitZ(), angle, 0.0);
      q.truth.b = truth::capsuleBody(pin_radius, pin_length), q.truth.b.pose = qb;
      families[2].second.push_back(q);
    }
  }

  std::printf("Queries per family: %d; tolerance %g; library defaults (displacement bound, swept sets, distance "
              "reuse), with and without the relative-motion bound.\n\n",
              n, kTolerance);
  std::printf("| family | relative motion | turns median | turns p90 | µs median | µs p90 | unresolved | contacts | "
              "truth: contacts | missed | late | median ratio off / on (turns, µs) |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n");
  for (const auto& [name, queries] : families) {
    if (queries.empty()) {
      std::printf("| %s | skipped: %s |\n", name.c_str(), cdist::testing::missingMeshMessage("bunny_lowres.ply").c_str());
      continue;
    }
    std::vector<truth::TruthResult> truths;
    int truth_contacts = 0;
    for (const Query& q : queries) {
      truths.push_back(truth::groundTruth(q.truth));
      truth_contacts += truths.back().collides;
    }
    const Tally on = run(queries, truths, true), off = run(queries, truths, false);
    for (const Tally* t : {&on, &off}) {
      const bool is_on = t == &on;
      std::printf("| %s | %s | %.0f | %.0f | %.1f | %.1f | %d | %d | %d | %d | %d | ", name.c_str(), is_on ? "on (default)" : "off",
                  bench::percentile(t->turns, 0.5), bench::percentile(t->turns, 0.9), bench::percentile(t->micros, 0.5),
                  bench::percentile(t->micros, 0.9), t->unresolved, t->contacts, truth_contacts, t->missed, t->late);
      if (is_on)
        std::printf("%.1f, %.1f |\n", bench::percentile(off.turns, 0.5) / bench::percentile(on.turns, 0.5),
                    bench::percentile(off.micros, 0.5) / bench::percentile(on.micros, 0.5));
      else
        std::printf(" |\n");
      if (csv.get()) {
        std::fprintf(csv.get(), "%s,%s,%zu,%.9g,%.9g,%.9g,%.9g,%d,%d,%d,%d,%d,", name.c_str(), is_on ? "on" : "off",
                     queries.size(), bench::percentile(t->turns, 0.5), bench::percentile(t->turns, 0.9),
                     bench::percentile(t->micros, 0.5), bench::percentile(t->micros, 0.9), t->unresolved, t->contacts,
                     truth_contacts, t->missed, t->late);
        if (is_on)  // the ratios, as in the table: on the "on" row only
          std::fprintf(csv.get(), "%.9g,%.9g\n", bench::percentile(off.turns, 0.5) / bench::percentile(on.turns, 0.5),
                       bench::percentile(off.micros, 0.5) / bench::percentile(on.micros, 0.5));
        else
          std::fprintf(csv.get(), ",\n");
      }
    }
  }
  if (!bench::commitCsv(csv, csv_path, "ccd_moving_together_bench")) return 1;
  return 0;
}
