// `cdist disp`: DISP between pairs of configurations of one rigid model (FORMATS.md).
#include <cdist/disp.hpp>
#include <cdist/error.hpp>
#include <cdist/mesh.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "model_file.hpp"
#include "option_value.hpp"
#include "output_file.hpp"
#include "pose_csv.hpp"
#include "timing.hpp"

namespace cdist::cli {
namespace {

struct DispOptions {
  std::string mesh;
  std::string poses;
  std::string method = "auto";
  std::string output;
  bool timing = false;
};

// The result CSV: header, then one row per pair in input order, 17 significant digits.
std::string formatResults(const RigidModel& model, const std::vector<DispResult>& results) {
  std::ostringstream out;
  out << std::setprecision(17);
  out << "disp,vertex_x,vertex_y,vertex_z\n";
  for (const DispResult& r : results) {
    const Vec3& v = model.vertices()[r.vertex];
    out << r.disp << ',' << v.x() << ',' << v.y() << ',' << v.z() << '\n';
  }
  return out.str();
}

int runDisp(const DispOptions& options) {
  const DispMethod method = parseOptionValue("--method", options.method, parseDispMethod);  // fail before any work
  checkOutput(options.output, {{"--mesh", options.mesh}, {"--poses", options.poses}});
  const Mesh mesh = loadMesh(options.mesh);
  const std::vector<PosePair> pairs = readPosePairs(options.poses);

  const double t0 = monotonicSeconds();
  const RigidModel model = rigidModelOf(mesh, options.mesh);
  const double preprocess_s = monotonicSeconds() - t0;

  std::vector<DispResult> results(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    results[i] = model.disp(pairs[i].q0, pairs[i].q1, method);
    // Finite inputs can still overflow: DISP is computed from squared lengths, which exceed
    // the double range for lengths beyond about 1e154. An "inf" row is no result.
    if (!std::isfinite(results[i].disp))
      throw Error(ErrorCode::NonFiniteValue,
                  options.poses + ":" + std::to_string(pairs[i].line) +
                      ": DISP overflows in double precision (translations or model coordinates beyond about 1e154)");
  }

  nlohmann::ordered_json timing;
  if (options.timing) {
    const BatchTiming t = timeBatch(
        [&] {
          double sum = 0.0;
          for (const PosePair& p : pairs) sum += model.disp(p.q0, p.q1, method).disp;
          return sum;
        },
        pairs.size());
    timing["method"] = toString(method);
    timing["queries"] = pairs.size();
    timing["ns_per_query_median"] = t.ns_per_query_median;
    timing["ns_per_query_p90"] = t.ns_per_query_p90;
    timing["preprocess_s"] = preprocess_s;
    timing["mesh_vertices"] = model.stats().vertices;
    timing["hull_vertices"] = model.stats().hull_vertices;
    // Extensions (FORMATS.md allows new keys): what auto resolved to, and how often the batch ran.
    timing["auto_method"] = toString(model.autoMethod());
    timing["repeats"] = t.repeats;
  }

  // Everything is computed: only now write, so a failure above leaves no output at all.
  writeResult(options.output, formatResults(model, results));
  if (options.timing) printTimingLine(timing.dump());
  return kExitOk;
}

const RegisterCommand kRegister{Command{[](CLI::App& top) {
  auto options = std::make_shared<DispOptions>();
  CLI::App* app = top.add_subcommand("disp", "DISP between pairs of configurations of one rigid model");
  app->footer(
      "PAIRS.csv holds one pair per line: 14 comma-separated numbers, the pose q0 (x,y,z,qw,qx,qy,qz)\n"
      "then the pose q1; lines starting with # and blank lines are skipped. Quaternions are scalar-first\n"
      "and normalised. stdout: CSV with the header disp,vertex_x,vertex_y,vertex_z, one row per pair in\n"
      "input order (the vertex realises the maximum, in the mesh's own coordinates).\n"
      "Exit status: 0 on success, 2 on bad usage or bad input.");
  app->add_option("--mesh", options->mesh, "the model: any file assimp reads (OBJ, STL, PLY, OFF, DAE, ...)")
      ->required();
  app->add_option("--poses", options->poses, "PAIRS.csv: the pose pairs")->required();
  app->add_option("--method", options->method, "auto|brute|hull|axis|walk|ssv (all give the same value)")
      ->capture_default_str();
  app->add_flag("--timing", options->timing,
                "after the results, print one JSON line of timings to stderr (the batch is repeated for >= 0.2 s)");
  app->add_option("--output", options->output,
                  "write the CSV to this file instead of stdout (atomically: the complete file or none)");
  return Subcommand{app, [options] { return runDisp(*options); }};
}}};

}  // namespace
}  // namespace cdist::cli
