// `cdist ccd-robot`: certified CCD of a URDF robot moving on a straight joint-space segment
// against a static environment (FORMATS.md, docs/robot.md). Compiled only when the CLI links
// cdist::robot_ccd (which defines CDIST_HAS_ROBOT_CCD).
#ifdef CDIST_HAS_ROBOT_CCD

#include <cdist/ccd/robot_ccd.hpp>
#include <cdist/error.hpp>
#include <cdist/robot/urdf.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ccd_json.hpp"
#include "loop_options.hpp"
#include "command.hpp"
#include "package_options.hpp"
#include "output_file.hpp"
#include "pose_csv.hpp"
#include "quote.hpp"

namespace cdist::cli {
namespace {

struct CcdRobotOptions {
  std::string urdf, env, from, to, output;
  std::vector<std::string> packages;  // NAME=DIR
  std::string bound = "displacement";
  std::optional<double> tolerance;
  std::optional<long long> max_iterations;
  std::optional<double> max_seconds;  // --max-seconds
  bool self_collision = false;
  std::vector<std::string> skip_pairs, check_pairs;  // LINK_A,LINK_B
  std::string srdf;                                  // "": none
  bool ignore_limits = false;
};

// "a,b,c" → numbers, each read as the CSV reader reads a field (parseNumber: docs/cli.md), so
// that a number means the same on the command line as in a file; every one must be finite.
// "" is the empty joint vector: a robot without actuated joints (checkSegment then compares
// the length with the robot's).
std::vector<double> parseJointVector(const std::string& text, const std::string& option) {
  if (trimField(text).empty()) return {};
  if (text.back() == ',')
    throw Error(ErrorCode::InvalidArgument, option + ": expected comma-separated joint values, got " + quoted(text));
  return parseNumberList(text, ErrorCode::InvalidArgument, [&](std::size_t index, const std::string& field) {
    return option + ": value " + std::to_string(index) + " " + field;
  });
}

std::vector<std::pair<std::string, std::string>> parsePairs(const std::vector<std::string>& items,
                                                            const std::string& option) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& p : items) {
    const auto comma = p.find(',');
    if (comma == std::string::npos || comma == 0 || comma + 1 == p.size() || p.find(',', comma + 1) != std::string::npos)
      throw Error(ErrorCode::InvalidArgument, option + " " + quoted(p) + ": expected LINK_A,LINK_B");
    out.emplace_back(p.substr(0, comma), p.substr(comma + 1));
  }
  return out;
}

int runCcdRobot(const CcdRobotOptions& cli) {
  // Everything that needs no file first, so that bad usage fails before any work.
  ccd::RobotCcdOptions options;
  if (cli.bound == "displacement")
    options.bound = robot::BoundForm::Chord;
  else if (cli.bound == "trajectory")
    options.bound = robot::BoundForm::Trajectory;
  else
    throw Error(ErrorCode::InvalidArgument, "unknown --bound " + quoted(cli.bound) + " (expected displacement or trajectory)");
  checkLoopOptions(cli.tolerance, cli.max_iterations, cli.max_seconds);
  const std::vector<double> q0 = parseJointVector(cli.from, "--from");
  const std::vector<double> q1 = parseJointVector(cli.to, "--to");
  ccd::SelfCollisionSetup self;
  self.enabled = cli.self_collision;
  self.skip = parsePairs(cli.skip_pairs, "--skip-pair");
  self.check = parsePairs(cli.check_pairs, "--check-pair");
  if (!self.enabled && (!self.skip.empty() || !self.check.empty() || !cli.srdf.empty()))
    throw Error(ErrorCode::InvalidArgument, "--skip-pair, --check-pair and --srdf need --self-collision");
  options.check_limits = !cli.ignore_limits;
  checkOutput(cli.output, {{"--urdf", cli.urdf}, {"--env", cli.env}, {"--srdf", cli.srdf}});

  robot::RobotModel model = robot::loadUrdf(cli.urdf, urdfPackageOptions(cli.packages));
  if (!cli.srdf.empty()) ccd::applySrdf(self, robot::loadSrdf(cli.srdf, model), model);
  ccd::Environment env = ccd::loadEnvironment(cli.env);
  options = env.options(options);  // then the command line's, which override the scene's
  if (cli.tolerance) options.tolerance = *cli.tolerance;
  if (cli.max_iterations) options.max_iterations = static_cast<int>(*cli.max_iterations);
  if (cli.max_seconds) options.max_seconds = *cli.max_seconds;
  std::vector<std::string> obstacle_names;
  for (const auto& o : env.obstacles) obstacle_names.push_back(o.name);
  const ccd::RobotCcd ccd(std::move(model), std::move(env.obstacles), self);
  ccd.checkSegment(q0, q1, options.check_limits, "--from", "--to");
  auto ws = ccd.makeWorkspace();
  const ccd::RobotCcdResult r = ccd.query(q0.data(), q1.data(), ws, options);

  auto linkName = [&](int k) {
    return k >= 0 ? nlohmann::ordered_json(ccd.model().links()[k].name) : nlohmann::ordered_json(nullptr);
  };
  nlohmann::ordered_json out = ccdResultJson(r);
  out["link"] = linkName(r.link);
  // Extensions: what the link touches, the bound, the settling by bounding balls.
  out["other_link"] = linkName(r.other_link);
  out["obstacle"] = r.obstacle >= 0 ? nlohmann::ordered_json(obstacle_names[r.obstacle]) : nlohmann::ordered_json(nullptr);
  out["bound"] = cli.bound;
  out["ball_checks"] = r.ball_checks;
  out["self_pairs"] = ccd.selfPairs().size();
  writeResult(cli.output, jsonText(out) + "\n");
  return kExitOk;
}

const RegisterCommand kRegister{Command{[](CLI::App& top) {
  auto options = std::make_shared<CcdRobotOptions>();
  CLI::App* app = top.add_subcommand(
      "ccd-robot", "certified CCD of a URDF robot moving on a straight joint-space segment against a static environment");
  app->footer(
      "The robot moves on q(t) = Q0 + t (Q1 - Q0), t in [0, 1]; Q0 and Q1 are comma-separated joint vectors in the\n"
      "order `cdist joints` prints, within the URDF joint limits (unless --ignore-limits). --env is a scene file\n"
      "(*.json: its \"b\" and \"obstacles\" are static obstacles in the robot's base frame; \"a\" is ignored) or one\n"
      "mesh file. stdout: one JSON object as `cdist ccd` prints (collides, toc, status, iterations, distance_calls,\n"
      "point_a, point_b, normal, seconds) plus \"link\" (the link in contact, null when free), \"other_link\"\n"
      "(self-collision) and \"obstacle\". \"free\" is a proof; toc is never later than the true first contact.\n"
      "Exit status: 0 on success, 2 on bad usage or bad input.");
  app->add_option("--urdf", options->urdf, "the robot: a URDF file")->required();
  app->add_option("--env", options->env, "SCENE.json or a mesh file: the static obstacles")->required();
  // "" is the empty joint vector (a robot without actuated joints); for any other robot its
  // length check names the mistake.
  const CLI::Option* from =
      app->add_option("--from", options->from, "Q0: the start joint vector, comma-separated")->required();
  const CLI::Option* to = app->add_option("--to", options->to, "Q1: the end joint vector, comma-separated")->required();
  app->add_option("--package", options->packages,
                  "NAME=DIR: where package://NAME/ mesh paths point (repeatable; then $CDIST_PACKAGE_PATH, then the "
                  "folder above the URDF's folder)");
  app->add_option("--bound", options->bound,
                  "displacement|trajectory: the joint-space bound (the chord form Σ 2 sin(|Δq_j|/2) η_jk, or the trajectory length)")
      ->capture_default_str();
  app->add_option("--tolerance", options->tolerance, "contact distance (default: the scene's \"tolerance\" or 1e-4)");
  app->add_option("--max-iterations", options->max_iterations,
                  "iteration budget per link and per link pair (default: the scene's or 10000)");
  app->add_option("--max-seconds", options->max_seconds,
                  "time budget of the query: once spent, the answer is \"unresolved\" at the last certified time");
  app->add_flag("--self-collision", options->self_collision,
                "also check non-adjacent link pairs against each other (adjacent: a link and its nearest ancestor "
                "with geometry)");
  app->add_option("--skip-pair", options->skip_pairs, "LINK_A,LINK_B: do not check this pair (repeatable)");
  app->add_option("--check-pair", options->check_pairs, "LINK_A,LINK_B: check this pair even if adjacent (repeatable)");
  app->add_option("--srdf", options->srdf,
                  "an SRDF file (MoveIt): skip its <disable_collisions> pairs (and <disable_default_collisions> links "
                  "unless <enable_collisions> names the pair)");
  app->add_flag("--ignore-limits", options->ignore_limits, "accept joint vectors outside the URDF limits");
  app->add_option("--output", options->output,
                  "write the JSON to this file instead of stdout (atomically: the complete file or none)");
  return Subcommand{app, [options] { return runCcdRobot(*options); }, {from, to}};
}}};

}  // namespace
}  // namespace cdist::cli

#endif  // CDIST_HAS_ROBOT_CCD
