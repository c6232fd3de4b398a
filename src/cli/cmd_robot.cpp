// `cdist joints` and `cdist disp-robot`: articulated models from URDF (FORMATS.md).
// Compiled only when the CLI links cdist::robot (which defines CDIST_HAS_ROBOT).
#ifdef CDIST_HAS_ROBOT

#include <cdist/error.hpp>
#include <cdist/robot/robot_disp.hpp>
#include <cdist/robot/urdf.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "command.hpp"
#include "option_value.hpp"
#include "package_options.hpp"
#include "output_file.hpp"
#include "pose_csv.hpp"
#include "quote.hpp"
#include "timing.hpp"

namespace cdist::cli {
namespace {

using robot::CullBound;
using robot::CullOrder;
using robot::RobotDisp;
using robot::RobotDispMethod;

struct RobotOptions {
  std::string urdf;
  std::vector<std::string> packages;  // NAME=DIR
  std::string joints;                 // PAIRS.csv
  std::string method = "auto";
  std::string cull_order = "by_bound";
  std::string cull_bound = "box";
  std::string output;
  bool timing = false;
};

robot::CullOptions cullOptions(const RobotOptions& options) {
  robot::CullOptions c;
  for (auto o : {CullOrder::ByBound, CullOrder::FarFirst, CullOrder::BaseFirst})
    if (options.cull_order == toString(o)) c.order = o;
  if (options.cull_order != toString(c.order))
    throw Error(ErrorCode::InvalidArgument,
                "unknown --cull-order " + quoted(options.cull_order) + " (expected by_bound, far_first or base_first)");
  bool known = false;
  for (auto b : {CullBound::SphereBox, CullBound::Box, CullBound::Sphere})
    if (options.cull_bound == toString(b)) c.bound = b, known = true;
  if (!known)
    throw Error(ErrorCode::InvalidArgument,
                "unknown --cull-bound " + quoted(options.cull_bound) + " (expected sphere_box, box or sphere)");
  return c;
}

int runJoints(const RobotOptions& options) {
  const robot::RobotModel model = robot::loadUrdf(options.urdf, urdfPackageOptions(options.packages));
  std::ostringstream out;
  // One name per line: a name holding a line break is escaped (as in messages).
  for (int j : model.actuatedJoints()) out << escapeControl(model.joints()[j].name) << '\n';
  writeResult("", out.str());  // a failed write to stdout is an error, as for the other commands
  return kExitOk;
}

int runDispRobot(const RobotOptions& options) {
  const RobotDispMethod method =
      parseOptionValue("--method", options.method, robot::parseRobotDispMethod);  // fail before any work
  const robot::CullOptions cull = cullOptions(options);
  checkOutput(options.output, {{"--urdf", options.urdf}, {"--joints", options.joints}});
  const double t0 = monotonicSeconds();
  const RobotDisp robot(robot::loadUrdf(options.urdf, urdfPackageOptions(options.packages)));
  const double preprocess_s = monotonicSeconds() - t0;
  const std::size_t n = robot.model().jointVectorSize();
  std::string joint_names;  // named in the message of a line with the wrong number of values
  for (int j : robot.model().actuatedJoints())
    joint_names += (joint_names.empty() ? "" : ", ") + robot.model().joints()[j].name;
  const std::vector<CsvRow> rows = readNumericCsv(
      options.joints, 2 * n,
      "two joint vectors of " + std::to_string(n) + " values each, for the joints " + joint_names);
  for (const CsvRow& row : rows) {
    try {
      robot.model().checkJointVector(row.values.data(), n);
      robot.model().checkJointVector(row.values.data() + n, n);
    } catch (const Error& e) {
      throw Error(e.code(), options.joints + ":" + std::to_string(row.line) + ": " + e.what());
    }
  }

  auto ws = robot.makeWorkspace();
  std::vector<robot::RobotDispResult> results(rows.size());
  long evaluated = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    results[i] = robot.disp(rows[i].values.data(), rows[i].values.data() + n, ws, method, cull);
    evaluated += results[i].links_evaluated;
    // As for `cdist disp`: DISP is computed from squared lengths, which overflow for link
    // coordinates or joint translations beyond about 1e154. An "inf" row is no result.
    if (!std::isfinite(results[i].disp))
      throw Error(ErrorCode::NonFiniteValue,
                  options.joints + ":" + std::to_string(rows[i].line) +
                      ": DISP overflows in double precision (link coordinates or translations beyond about 1e154)");
  }
  std::ostringstream out;
  out << std::setprecision(17) << "disp,link\n";
  for (const auto& r : results) out << r.disp << ',' << (r.link >= 0 ? csvField(robot.model().links()[r.link].name) : "") << '\n';

  nlohmann::ordered_json timing;
  if (options.timing) {
    const BatchTiming t = timeBatch(
        [&] {
          double sum = 0.0;
          for (const CsvRow& row : rows) sum += robot.disp(row.values.data(), row.values.data() + n, ws, method, cull).disp;
          return sum;
        },
        rows.size());
    timing["method"] = toString(method);
    timing["queries"] = rows.size();
    timing["ns_per_query_median"] = t.ns_per_query_median;
    timing["ns_per_query_p90"] = t.ns_per_query_p90;
    timing["preprocess_s"] = preprocess_s;
    std::size_t vertices = 0, links = 0;
    for (std::size_t k = 0; k < robot.model().links().size(); ++k)
      if (robot.hasGeometry(int(k))) vertices += robot.model().links()[k].points.size(), ++links;
    timing["mesh_vertices"] = vertices;
    timing["hull_vertices"] = robot.hullVertices();
    // Extensions: the robot's size, culling options and effect, repeats.
    timing["triangles"] = robot.triangles();
    timing["links"] = links;
    timing["dof"] = robot.model().degreesOfFreedom();
    timing["cull_order"] = toString(cull.order);
    timing["cull_bound"] = toString(cull.bound);
    timing["mean_links_evaluated"] = double(evaluated) / double(rows.size());  // NaN (null) for no rows
    timing["repeats"] = t.repeats;
  }
  writeResult(options.output, out.str());
  if (options.timing) printTimingLine(timing.dump());
  return kExitOk;
}

void addUrdfOptions(CLI::App* app, RobotOptions& options) {
  app->add_option("--urdf", options.urdf, "the robot: a URDF file")->required();
  app->add_option("--package", options.packages,
                  "NAME=DIR: where package://NAME/ mesh paths point (repeatable; then $CDIST_PACKAGE_PATH, then the "
                  "folder above the URDF's folder)");
}

const RegisterCommand kRegisterJoints{Command{[](CLI::App& top) {
  auto options = std::make_shared<RobotOptions>();
  CLI::App* app = top.add_subcommand("joints", "print a URDF robot's actuated joints in joint-vector order");
  app->footer("One name per line: every joint that is not fixed and not a mimic, in the order of the URDF file.\n"
              "A floating joint takes 7 values (x y z qw qx qy qz), a planar joint 3 (x y yaw), the others 1.\n"
              "Exit status: 0 on success, 2 on bad usage or bad input.");
  addUrdfOptions(app, *options);
  return Subcommand{app, [options] { return runJoints(*options); }};
}}};

const RegisterCommand kRegisterDispRobot{Command{[](CLI::App& top) {
  auto options = std::make_shared<RobotOptions>();
  CLI::App* app = top.add_subcommand("disp-robot", "DISP of a URDF robot between pairs of joint vectors");
  app->footer(
      "PAIRS.csv: one pair per line, q0 then q1, comma-separated, in the order `cdist joints` prints (angles in\n"
      "radians, prismatic values in metres); lines starting with # and blank lines are skipped. stdout: CSV with\n"
      "the header disp,link, one row per pair in input order (link: the link whose vertex realises the maximum).\n"
      "Exit status: 0 on success, 2 on bad usage or bad input.");
  addUrdfOptions(app, *options);
  app->add_option("--joints", options->joints, "PAIRS.csv: the joint-vector pairs")->required();
  app->add_option("--method", options->method, "auto|brute|hull|cull (all give the same value)")->capture_default_str();
  app->add_option("--cull-order", options->cull_order, "by_bound|far_first|base_first (method cull/auto)")
      ->capture_default_str();
  app->add_option("--cull-bound", options->cull_bound, "box|sphere|sphere_box (method cull/auto)")->capture_default_str();
  app->add_flag("--timing", options->timing,
                "after the results, print one JSON line of timings to stderr (the batch is repeated for >= 0.2 s)");
  app->add_option("--output", options->output,
                  "write the CSV to this file instead of stdout (atomically: the complete file or none)");
  return Subcommand{app, [options] { return runDispRobot(*options); }};
}}};

}  // namespace
}  // namespace cdist::cli

#endif  // CDIST_HAS_ROBOT
