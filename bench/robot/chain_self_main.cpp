// Self-collision on long chains: the cost of one edge query of a serial chain of N box links
// (N = 6 … 48, every non-adjacent link pair checked, no environment) — a snake robot, a long
// manipulator, or the many pairs of a humanoid. How the query scales with N is set by the pairs
// it settles on their bounding balls at τ = 0 (N²/2 of them) and by the loops of the pairs
// that come close.
//
// Usage: cdist_bench_chain_self [EDGES] [--csv FILE]
// EDGES (default 100, at least 10) edges per row, of two kinds: short (a planner's local step:
// q0 + U(−0.1, 0.1) rad per joint) and long (q1 = U(−1.5, 1.5) rad per joint); q0 bends each
// joint by U(−0.6, 0.6) rad (fixed seed: every run and every commit see the same edges).
// Links are 0.3 × 0.06 × 0.06 boxes 0.34 apart (or three boxes that split each, for N = 6 … 24);
// the joints turn about z and y in turn.
// Answers are not checked against a ground truth here (tests/robot_ccd does that, e.g.
// SelfPairsFarApartAtTheStartThatMeetLateAgreeWithGroundTruth); the table reports how many
// edges collide so that runs can be compared.
// Output: a human table on stdout and, with --csv, one row per (N, edge kind).
#include <cdist/ccd/robot_ccd.hpp>
#include <cdist/robot/urdf.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "csv_file.hpp"
#include "edge_timing.hpp"

using namespace cdist;

namespace {

constexpr const char* kUsage =
    "usage: cdist_bench_chain_self [EDGES] [--csv FILE]\n"
    "  self-collision edge queries (robot CCD, chord bound) of chains of 6 ... 48 box links; EDGES per row (default 100)\n";

// A link's collision geometry: one 0.3 × 0.06 × 0.06 box along x, or `elements` boxes that
// split it (the element pairs of a link pair then share the pair's loop).
std::string linkBoxes(int elements) {
  std::ostringstream s;
  for (int e = 0; e < elements; ++e)
    s << "<collision><origin xyz=\"" << 0.3 * (e + 0.5) / elements << " 0 0\"/><geometry><box size=\"" << 0.3 / elements
      << " 0.06 0.06\"/></geometry></collision>";
  return s.str();
}

std::string chainUrdf(int links, int elements) {
  std::ostringstream s;
  const std::string box = linkBoxes(elements);
  s << "<robot name=\"chain\"><link name=\"l0\">" << box << "</link>";
  for (int i = 1; i < links; ++i) {
    s << "<link name=\"l" << i << "\">" << box << "</link>"
      << "<joint name=\"j" << i << "\" type=\"revolute\"><parent link=\"l" << i - 1 << "\"/><child link=\"l" << i
      << "\"/><origin xyz=\"0.34 0 0\"/><axis xyz=\"0 " << i % 2 << " " << 1 - i % 2
      << "\"/><limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint>";
  }
  s << "</robot>";
  return s.str();
}

struct Row {
  int links = 0, elements = 1, pairs = 0;
  bench::EdgeRow timed;
};

}  // namespace

int main(int argc, char** argv) {
  int edges = 100;
  std::string csv_path;
  if (const int code = bench::parseSizeAndCsv(argc, argv, kUsage, 10, edges, csv_path); code >= 0) return code;
  bench::CsvFile csv;
  if (!bench::openCsv(csv, csv_path, "cdist_bench_chain_self",
                      "links,elements_per_link,self_pairs,edges,kind,us_median,us_p90,colliding,loop_turns_per_edge,"
                      "pairs_settled_by_balls_per_edge,distance_calls_per_edge\n"))
    return 1;
  std::vector<Row> rows;
  const std::pair<int, int> chains[] = {{6, 1}, {12, 1}, {24, 1}, {48, 1}, {6, 3}, {12, 3}, {24, 3}};
  for (const auto& [links, elements] : chains) {
    ccd::SelfCollisionSetup self;
    self.enabled = true;
    const ccd::RobotCcd checker(robot::loadUrdfString(chainUrdf(links, elements), "chain.urdf"), {}, self);
    ccd::RobotCcd::Workspace ws = checker.makeWorkspace();
    for (const char* kind : {"short", "long"}) {
      Row row;
      row.timed = bench::timeEdges(checker, ws, kind, edges, 11, 0.6, 1.5);
      row.links = links, row.elements = elements, row.pairs = int(checker.selfPairs().size());
      rows.push_back(row);
      if (csv.get())
        std::fprintf(csv.get(), "%d,%d,%d,%d,%s,%.3f,%.3f,%d,%.1f,%.1f,%.2f\n", links, elements, row.pairs, edges, kind,
                     row.timed.median(), row.timed.p90(), row.timed.colliding, row.timed.turns, row.timed.balls,
                     row.timed.calls);
    }
  }
  std::printf("Chains of N box links, self-collision, %d edges per row (robot CCD, chord bound, δ = 1e-4)\n\n", edges);
  std::printf("| links | elements / link | self pairs | edges | median µs | p90 µs | colliding | loop turns / edge | settled by balls / edge | distance calls / edge |\n");
  std::printf("|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& r : rows)
    std::printf("| %d | %d | %d | %s | %.1f | %.1f | %d | %.1f | %.1f | %.2f |\n", r.links, r.elements, r.pairs, r.timed.kind.c_str(),
                r.timed.median(), r.timed.p90(), r.timed.colliding, r.timed.turns, r.timed.balls, r.timed.calls);
  return bench::commitCsv(csv, csv_path, "cdist_bench_chain_self") ? 0 : 1;
}
