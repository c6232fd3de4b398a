// `cdist ccd`: continuous collision of two bodies over [0, 1] (FORMATS.md).
#include <cdist/ccd/ccd.hpp>
#include <cdist/ccd/scene.hpp>
#include <cdist/error.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "ccd_json.hpp"
#include "loop_options.hpp"
#include "command.hpp"
#include "option_value.hpp"

namespace cdist::cli {
namespace {

struct CcdCliOptions {
  std::string scene;
  std::string bound = "displacement";
  std::optional<double> tolerance;
  std::optional<long long> max_iterations;
  std::optional<double> max_seconds;  // --max-seconds
  bool no_swept_sets = false;  // --no-swept-sets
  bool no_reuse = false;       // --no-reuse
  bool no_relative = false;    // --no-relative-motion
  bool no_periodicity = false; // --no-periodicity
  bool no_triangle_slabs = false;  // --no-triangle-slabs
};

int runCcd(const CcdCliOptions& cli) {
  ccd::CcdOptions options;
  options.bound = parseOptionValue("--bound", cli.bound, ccd::parseBoundKind);  // fail before any work
  options.swept_sets = !cli.no_swept_sets;
  options.reuse_distances = !cli.no_reuse;
  options.relative_motion = !cli.no_relative;
  options.periodicity = !cli.no_periodicity;
  options.triangle_slabs = !cli.no_triangle_slabs;
  checkLoopOptions(cli.tolerance, cli.max_iterations, cli.max_seconds);
  const ccd::Scene scene = ccd::loadScene(cli.scene);
  // The scene reader accepts "obstacles" for `cdist ccd-robot`; ignoring them here would
  // report "free" for a scene in which an obstacle is hit.
  if (!scene.obstacles.empty())
    throw Error(ErrorCode::InvalidArgument, cli.scene + ": key \"obstacles\": cdist ccd checks the bodies \"a\" and "
                                            "\"b\" only (obstacles are read by cdist ccd-robot)");
  options = scene.options(options);  // then the command line's, which override the scene's
  if (cli.tolerance) options.tolerance = *cli.tolerance;
  if (cli.max_iterations) options.max_iterations = static_cast<int>(*cli.max_iterations);
  if (cli.max_seconds) options.max_seconds = *cli.max_seconds;

  const ccd::CcdChecker checker(scene.a.body, scene.b.body);
  // The query's own errors (a tolerance below the rounding margin at the scene's coordinates)
  // name the scene.
  const ccd::CcdResult r = [&] {
    try {
      return checker.query(scene.a.motion, scene.b.motion, options);
    } catch (const Error& e) {
      throw Error(e.code(), cli.scene + ": " + e.what());
    }
  }();

  nlohmann::ordered_json out = ccdResultJson(r);
  // Extensions (FORMATS.md allows new keys): which bound ran, cheap hull-bound evaluations.
  out["bound"] = ccd::toString(options.bound);
  out["hull_calls"] = r.hull_calls;
  out["swept_checks"] = r.swept_checks;
  out["cover_calls"] = r.cover_calls;
  out["reused_steps"] = r.reused_steps;
  out["relative_steps"] = r.relative_steps;
  out["triangle_slab_steps"] = r.triangle_slab_steps;
  out["period"] = r.period > 0 ? nlohmann::ordered_json(r.period) : nlohmann::ordered_json(nullptr);
  std::cout << jsonText(out) << std::endl;
  if (!std::cout) throw Error(ErrorCode::UnreadableFile, "cannot write the result to stdout");
  return kExitOk;
}

const RegisterCommand kRegister{Command{[](CLI::App& top) {
  auto options = std::make_shared<CcdCliOptions>();
  CLI::App* app = top.add_subcommand("ccd", "continuous collision of two bodies over the time interval [0, 1]");
  app->footer(
      "SCENE.json holds two bodies \"a\" and \"b\" (a \"mesh\" path relative to the scene file, or a\n"
      "\"box\", \"sphere\", \"capsule\" or \"cylinder\"), each with its \"pose\" at time 0 and an optional\n"
      "\"motion\" (screw, screw_to, linear_angular; omitted: static), and optional \"tolerance\" and\n"
      "\"max_iterations\"; an unknown or repeated key is an error. stdout: one JSON object with\n"
      "collides, toc (null when free), status (free|contact|unresolved|initial_contact), iterations,\n"
      "distance_calls, point_a, point_b, normal, seconds. \"free\" is a proof; toc is never later than\n"
      "the true first contact.\n"
      "Exit status: 0 on success, 2 on bad usage or bad input.");
  app->add_option("--scene", options->scene, "SCENE.json")->required();
  app->add_option("--bound", options->bound, "displacement|trajectory: the motion bound the loop uses")
      ->capture_default_str();
  app->add_option("--tolerance", options->tolerance, "contact distance (overrides the scene's \"tolerance\")");
  app->add_flag("--no-swept-sets", options->no_swept_sets, "without the swept-set certificate for rotating bodies");
  app->add_flag("--no-reuse", options->no_reuse,
                "without reusing a distance measured a turn earlier (displacement bound); with --no-swept-sets this is "
                "the plain loop, whose turns depend on the bound alone: for comparing bounds");
  app->add_flag("--no-relative-motion", options->no_relative,
                "without the bound of the bodies' motion relative to each other (the bodies' own bounds alone)");
  app->add_flag("--no-periodicity", options->no_periodicity,
                "walk through every turn of a body spinning in place next to a static one, instead of stopping after "
                "the first (its configuration repeats)");
  app->add_flag("--no-triangle-slabs", options->no_triangle_slabs,
                "without the separating slabs of a mesh's near triangles (steps of the bodies' whole "
                "speed near contact, instead of their speed along each near pair's normal)");
  app->add_option("--max-iterations", options->max_iterations,
                  "budget of loop turns, evaluated and reused (overrides the scene's \"max_iterations\")");
  app->add_option("--max-seconds", options->max_seconds,
                  "time budget of the query: once spent, the answer is \"unresolved\" at the last certified time");
  return Subcommand{app, [options] { return runCcd(*options); }};
}}};

}  // namespace
}  // namespace cdist::cli
