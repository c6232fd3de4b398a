// `cdist demo`: what DISP is, shown on a model, and how the methods compare in time.
// The demo is a list of sections (demo_section.hpp); this file holds the DISP sections and
// the driver, other files may add sections.
#include <cdist/disp.hpp>
#include <cdist/error.hpp>
#include <cdist/mesh.hpp>
#include <cdist/screw.hpp>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "demo_model.hpp"
#include "demo_section.hpp"
#include "model_file.hpp"
#include "timing.hpp"

namespace cdist::cli {

std::vector<DemoSection>& demoSections() {
  static std::vector<DemoSection> all;
  return all;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

// printf into a std::string, of any length.
__attribute__((format(printf, 1, 2))) std::string strf(const char* format, ...) {
  va_list args, copy;
  va_start(args, format);
  va_copy(copy, args);
  const int length = std::vsnprintf(nullptr, 0, format, copy);
  va_end(copy);
  std::string text(length > 0 ? static_cast<std::size_t>(length) : 0, '\0');
  if (length > 0) std::vsnprintf(text.data(), text.size() + 1, format, args);
  va_end(args);
  return text;
}

// The model's bounding-box diagonal, or 1 for a single point (so that motions stay visible).
double demoScale(const std::vector<Vec3>& points) {
  const double size = modelSize(points);
  return size > 0.0 ? size : 1.0;
}

// A point, printed with rounding noise (below 1e-12 of `scale` or of its largest coordinate)
// shown as 0.
std::string vec(const Vec3& v, double scale = 0.0) {
  const double tiny = 1e-12 * std::max({scale, v.cwiseAbs().maxCoeff(), 1e-300});
  const auto clean = [tiny](double x) { return std::abs(x) < tiny ? 0.0 : x; };
  return strf("(%.4g, %.4g, %.4g)", clean(v.x()), clean(v.y()), clean(v.z()));
}

Vec3 centroid(const std::vector<Vec3>& points) {
  Vec3 sum = Vec3::Zero();
  for (const auto& p : points) sum += p;
  return sum / static_cast<double>(points.size());
}

// The rigid motion rotating by `angle` about the line (point, direction), then translating by
// `shift` along it, as a pose (q0 = identity, so q1 is the motion itself).
Pose screwMotion(const Vec3& point, const Vec3& direction, double angle, double shift) {
  Screw screw;
  screw.axis_point = point;
  screw.axis_direction = direction.normalized();
  screw.angle = angle;
  screw.translation = shift;
  return screwToPose(screw);
}

// |a − b| relative to the larger of the two, or to `size` when both are smaller: the
// contract of the DISP methods (relative 1e-12, or 1e-12 of the model's size). A motion that
// leaves the model in place gives DISP 0 in closed form but the exact DISP of the rounded
// poses, ~1e-17, when computed.
double relativeDifference(double a, double b, double size) {
  const double scale = std::max({std::abs(a), std::abs(b), size, 1e-300});
  return std::abs(a - b) / scale;
}

// Section 1: DISP for a few motions whose answer Eq. 3 gives in closed form.
void motionsSection(const DemoContext& ctx) {
  const RigidModel& model = ctx.model;
  const Vec3 c = centroid(model.vertices());
  const double size = demoScale(model.vertices());
  ctx.out << "DISP_A(q0, q1) is the longest distance that any point of the model A travels between the\n"
             "placements q0 and q1. Every motion is a screw (Chasles): a turn by theta about an axis and a\n"
             "shift d along it; a point at distance r from the axis moves by sqrt(2(1 - cos theta) r^2 + d^2),\n"
             "so DISP = sqrt(2(1 - cos theta) eta^2 + d^2), eta = the model's largest distance to the axis\n"
             "(Eq. 3). Below, q0 is the file's own placement and the model's centre is c = "
          << vec(c, size) << ".\n\n";

  struct Motion {
    std::string name;
    Vec3 point, direction;
    double angle, shift;
  };
  const Vec3 t = Vec3(0.3, 0.4, 0.0) * size;
  const std::vector<Motion> motions = {
      {strf("translation by %s", vec(t).c_str()), c, t, 0.0, t.norm()},
      {"rotation by 90 deg about the z axis through c", c, Vec3::UnitZ(), kPi / 2, 0.0},
      {strf("screw: 60 deg about z through c, shift %.4g", 0.25 * size), c, Vec3::UnitZ(), kPi / 3, 0.25 * size},
      {"half turn (180 deg) about the x axis through c", c, Vec3::UnitX(), kPi, 0.0},
      {"rotation by 30 deg about a far axis (x = c.x + 5 size)", c + Vec3(5 * size, 0, 0), Vec3::UnitZ(), kPi / 6,
       0.0},
  };
  ctx.out << strf("  %-52s %12s %12s %12s  %s\n", "motion (q1 = motion * q0)", "eta", "Eq. 3", "DISP",
                  "realising vertex");
  double worst = 0.0;
  for (const Motion& m : motions) {
    const Pose q0 = Pose::Identity();
    const Pose q1 = screwMotion(m.point, m.direction, m.angle, m.shift);
    const DispResult r = model.disp(q0, q1);
    const double eta = model.maxDistanceToLine(m.point, m.direction);
    const double formula = std::sqrt(2.0 * (1.0 - std::cos(m.angle)) * eta * eta + m.shift * m.shift);
    const DispResult brute = model.disp(q0, q1, DispMethod::Brute);
    worst = std::max({worst, relativeDifference(r.disp, formula, size), relativeDifference(r.disp, brute.disp, size)});
    // A pure translation has no meaningful axis distance: every point moves by d.
    const std::string eta_text = m.angle == 0.0 ? "-" : strf("%.6g", eta);
    ctx.out << strf("  %-52s %12s %12.6g %12.6g  %s\n", m.name.c_str(), eta_text.c_str(), formula, r.disp,
                    vec(model.vertices()[r.vertex]).c_str());
  }
  ctx.out << strf("\n  DISP (method auto = %s) against Eq. 3 and brute force over all %zu vertices: largest\n"
                  "  relative difference %.2g.\n",
                  toString(model.autoMethod()), model.vertices().size(), worst);
}

// Random configurations: translations in the model's bounding box scaled up, uniform rotations.
std::vector<Pose> randomPoses(std::size_t count, double size, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Pose> poses;
  poses.reserve(count);
  while (poses.size() < count) {
    const double w = normal(rng), x = normal(rng), y = normal(rng), z = normal(rng);
    if (w * w + x * x + y * y + z * z < 1e-6) continue;  // a Gaussian 4-vector gives uniform rotations
    poses.push_back(makePose(Vec3(uniform(rng), uniform(rng), uniform(rng)) * size, w, x, y, z));
  }
  return poses;
}

// Section 2: every method on the same random pose pairs, timed in one run.
void methodsSection(const DemoContext& ctx) {
  const RigidModel& model = ctx.model;
  const std::size_t n = ctx.pairs;
  const double size = demoScale(model.vertices());
  const std::vector<Pose> q0 = randomPoses(n, size, 1), q1 = randomPoses(n, size, 2);
  const PreprocessStats& stats = model.stats();
  ctx.out << strf("  Preprocessing: convex hull %.3g ms (%zu of %zu vertices), SSV tree %.3g ms, Gauss map %.3g ms,\n"
                  "  choosing auto %.3g ms. %zu random pose pairs; each batch repeated for >= %.3g s.\n\n",
                  stats.hull_seconds * 1e3, stats.hull_vertices, stats.vertices, stats.tree_seconds * 1e3,
                  stats.walk_seconds * 1e3, stats.select_seconds * 1e3, n, ctx.min_seconds);

  std::vector<DispResult> reference(n);
  for (std::size_t i = 0; i < n; ++i) reference[i] = model.disp(q0[i], q1[i], DispMethod::Brute);

  struct Row {
    DispMethod method;
    BatchTiming timing;
    double max_difference;
  };
  std::vector<Row> rows;
  for (DispMethod method :
       {DispMethod::Brute, DispMethod::Hull, DispMethod::Axis, DispMethod::Walk, DispMethod::Ssv, DispMethod::Auto}) {
    Row row{method, {}, 0.0};
    for (std::size_t i = 0; i < n; ++i)
      row.max_difference =
          std::max(row.max_difference, relativeDifference(model.disp(q0[i], q1[i], method).disp, reference[i].disp, size));
    row.timing = timeBatch(
        [&] {
          double sum = 0.0;
          for (std::size_t i = 0; i < n; ++i) sum += model.disp(q0[i], q1[i], method).disp;
          return sum;
        },
        n, ctx.min_seconds);
    rows.push_back(row);
  }
  const double brute_ns = rows[0].timing.ns_per_query_median, hull_ns = rows[1].timing.ns_per_query_median;
  ctx.out << strf("  %-8s %14s %12s %12s %12s  %s\n", "method", "ns/query med", "p90", "brute/this", "hull/this",
                  "max rel. diff vs brute");
  for (const Row& row : rows) {
    const std::string name =
        row.method == DispMethod::Auto ? strf("auto=%s", toString(model.autoMethod())) : toString(row.method);
    const double med = row.timing.ns_per_query_median;
    ctx.out << strf("  %-8s %14.1f %12.1f %12.2f %12.2f  %.2g\n", name.c_str(), med, row.timing.ns_per_query_p90,
                    brute_ns / med, hull_ns / med, row.max_difference);
  }

  // The planner's query: one configuration against many.
  std::vector<DispResult> out(n);
  const BatchTiming batch = timeBatch(
      [&] {
        model.dispBatch(q0[0], q1.data(), n, out.data());
        return out[n - 1].disp;
      },
      n, ctx.min_seconds);
  ctx.out << strf("\n  Batch query (one q0 against %zu q1, auto): %.3g queries per second.\n", n,
                  1e9 / batch.ns_per_query_median);
}

const RegisterDemoSection kMotions{{10, "What DISP is", motionsSection}};
const RegisterDemoSection kMethods{{20, "How the methods compare in time", methodsSection}};

struct DemoOptions {
  std::string mesh;
  double min_seconds = 0.2;
  std::size_t pairs = 1000;
};

int runDemo(const DemoOptions& options) {
  if (!(options.min_seconds >= 0.0) || !(options.min_seconds <= 60.0))
    throw Error(ErrorCode::InvalidArgument, "--min-time must be between 0 and 60 seconds");
  if (options.pairs < 1 || options.pairs > 10000000)
    throw Error(ErrorCode::InvalidArgument, "--pairs must be between 1 and 10000000");
  const Mesh mesh = options.mesh.empty() ? trefoilKnotTube() : loadMesh(options.mesh);
  const std::string name = options.mesh.empty() ? "embedded trefoil knot tube" : options.mesh;
  const RigidModel model = rigidModelOf(mesh, name);

  std::cout << "cdist demo: DISP, the distance in configuration space of the C-DIST paper\n\n"
            << strf("Model: %s, %zu vertices, %zu triangles, convex hull %zu vertices, size %.4g\n", name.c_str(),
                    mesh.vertices.size(), mesh.triangles.size(), model.stats().hull_vertices,
                    modelSize(mesh.vertices));
  std::vector<DemoSection> sections = demoSections();
  std::stable_sort(sections.begin(), sections.end(),
                   [](const DemoSection& a, const DemoSection& b) { return a.order < b.order; });
  int number = 1;
  for (const DemoSection& section : sections) {
    std::cout << "\n" << number++ << ". " << section.title << "\n\n";
    // A section that cannot run on this model (the CCD scene built around a model 1e150 in
    // size is beyond what bodies may hold) says so and the demo goes on, instead of a bare
    // error after half the output. Only input errors (cdist::Error) are taken so.
    std::ostringstream text;
    const DemoContext ctx{name, mesh, model, options.min_seconds, options.pairs, text};
    try {
      section.run(ctx);
      std::cout << text.str();
    } catch (const Error& e) {
      std::cout << text.str() << "   (not shown for " << name << ": " << e.what() << ")\n";
    }
    std::cout.flush();
  }
  if (!std::cout) throw Error(ErrorCode::UnreadableFile, "cannot write to stdout");
  return kExitOk;
}

const RegisterCommand kRegister{Command{[](CLI::App& top) {
  auto options = std::make_shared<DemoOptions>();
  CLI::App* app = top.add_subcommand("demo", "show what DISP is on a model and how the methods compare in time");
  app->footer("Without --mesh the demo runs on an embedded model (a tube around a trefoil knot).\n"
              "Exit status: 0 on success, 2 on bad usage or bad input.");
  app->add_option("--mesh", options->mesh, "run on this model instead (any file assimp reads)");
  app->add_option("--min-time", options->min_seconds, "seconds each timing measurement runs for")
      ->capture_default_str();
  app->add_option("--pairs", options->pairs, "random pose pairs the methods are timed on")->capture_default_str();
  return Subcommand{app, [options] { return runDemo(*options); }};
}}};

}  // namespace
}  // namespace cdist::cli
