// `cdist demo`, section "Continuous collision": the demo model spinning next to a wall,
// checked by conservative advancement with the displacement bound λ (Eq. 5) and with the
// trajectory-length bound μ (fact 6), side by side.
#include <cdist/ccd/bounds.hpp>
#include <cdist/ccd/ccd.hpp>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>

#include "demo_section.hpp"

namespace cdist::cli {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string row(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string row(const char* format, ...) {
  char buffer[256];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  return buffer;
}

std::string describe(const ccd::CcdResult& r) {
  const std::string toc = r.collides ? row("%.4f", r.toc) : "-";
  return row("%-8s %7s %5d %5d %8.3f", r.status == ccd::CcdStatus::InitialContact ? "initial" : ccd::toString(r.status),
             toc.c_str(), r.distance_calls, r.hull_calls, r.seconds * 1e3);
}

void ccdSection(const DemoContext& ctx) {
  using namespace ccd;
  // The scene is built about the model's bounding-box centre: the story is the same anywhere,
  // and a model far from its file's origin (meshes/far_knot.obj, 1e6 away) would need a
  // tolerance above the rounding of its coordinates, not 1e-4 of its size. (A point set is
  // a body of its points.)
  Mesh centred = ctx.mesh;
  Vec3 lo = centred.vertices[0], hi = lo;
  for (const Vec3& v : centred.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Vec3 middle = 0.5 * (lo + hi);
  for (Vec3& v : centred.vertices) v -= middle;
  const Body model = Body::mesh(centred);
  const Vec3 c = model.boundingCenter();
  const Motion probe = Motion::screw(Pose::Identity(), c, Vec3::UnitZ(), 1.0, 0.0);
  const double eta = motionBound(model, probe).eta;  // radius of the disc the model sweeps
  const double size = model.boundingRadius() > 0 ? 2 * model.boundingRadius() : 1.0;  // one point: unit scale
  const Body wall = Body::box(Vec3(4 * size, 0.1 * size, 4 * size));
  const CcdChecker checker(model, wall);

  ctx.out << "Continuous collision detection asks whether two moving bodies touch during [0, 1], and when\n"
             "first. Conservative advancement measures the distance s (a certified lower bound), steps as far as\n"
             "no point can travel s (the bound), and repeats. \"free\" is a proof; a time of contact is never\n"
             "late. The bound decides the step: the displacement bound lambda (Eq. 5) is the exact largest\n"
             "displacement of a screw and never exceeds 2*eta however many turns, while the trajectory-length\n"
             "bound mu = theta*eta grows with the angle.\n\n";
  ctx.out << row("The model spins about the z axis through its centre (eta = %.4g) next to a wall; tolerance 1e-4 x size.\n",
                 eta)
          << "calls = exact BVH distances, hull = certified convex-hull bounds, ms = time of the query; both\n"
             "bounds in the plain loop. \"reuse\": the distance evaluations of lambda when it also reuses a\n"
             "distance measured a turn earlier (DISP is a distance between configurations, and a spinning model\n"
             "comes back to them; mu, a path length, only grows). Last column: the library's default, lambda with\n"
             "reuse and the swept-set certificate (the spinning model never leaves the cylinder of radius eta\n"
             "about its axis; a spin in place also repeats its configuration every turn, so the default never\n"
             "checks more than the first): its status and loop turns.\n\n";
  ctx.out << row("%-14s %6s | %-8s %7s %5s %5s %8s | %-8s %7s %5s %5s %8s | %5s | %-8s %5s\n", "wall", "turn", "lambda",
                 "toc", "calls", "hull", "ms", "mu", "toc", "calls", "hull", "ms", "reuse", "default", "turns");
  struct Case {
    const char* name;
    double gap;  // wall face distance from the axis, in units of eta
  };
  const Case cases[] = {{"hit (0.8 eta)", 0.8}, {"near (1.02)", 1.02}, {"far (3.5)", 3.5}};
  CcdOptions options;
  options.tolerance = 1e-4 * size;
  options.max_iterations = 20000;
  options.swept_sets = false;  // the plain loop: its turns depend on the bound alone
  options.reuse_distances = false;
  options.relative_motion = false;
  options.periodicity = false;
  options.triangle_slabs = false;
  CcdOptions reuse = options;
  reuse.bound = BoundKind::Displacement;
  reuse.reuse_distances = true;
  CcdOptions library_default = reuse;
  library_default.swept_sets = true;
  library_default.relative_motion = true;
  library_default.periodicity = true;
  library_default.triangle_slabs = true;
  for (const Case& k : cases) {
    const Motion wall_at = Motion::stationary(Pose(Eigen::Translation3d(c + Vec3(0, k.gap * eta + 0.05 * size, 0))));
    for (double turns : {0.125, 0.5, 2.0, 10.0}) {
      const Motion spin = Motion::screw(Pose::Identity(), c, Vec3::UnitZ(), 2 * kPi * turns, 0.0);
      options.bound = BoundKind::Displacement;
      const CcdResult lambda = checker.query(spin, wall_at, options);
      options.bound = BoundKind::Trajectory;
      const CcdResult mu = checker.query(spin, wall_at, options);
      const CcdResult reused = checker.query(spin, wall_at, reuse);
      const CcdResult fast = checker.query(spin, wall_at, library_default);
      ctx.out << row("%-14s %4.3gpi | ", k.name, 2 * turns) << describe(lambda) << " | " << describe(mu) << " | "
              << row("%5d | %-8s %5d", reused.iterations, ccd::toString(fast.status), fast.iterations) << "\n";
    }
  }
  ctx.out << "\nThe same command-line query: cdist ccd --scene SCENE.json [--bound displacement|trajectory]\n";
}

const RegisterDemoSection kCcd{{30, "Continuous collision: displacement bound vs trajectory-length bound", ccdSection}};

}  // namespace
}  // namespace cdist::cli
