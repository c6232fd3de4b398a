// A program outside the project using the installed CCD library (built with pkg-config):
// a unit sphere moving by (10, 0, 0) towards another whose centre is 4 away first touches it
// at τ = 0.2 (the gap of 2 closes at speed 10).
#include <cdist/ccd/ccd.hpp>

#include <iostream>

int main() {
  using namespace cdist;
  const ccd::CcdChecker checker(ccd::Body::sphere(1.0), ccd::Body::sphere(1.0));
  const ccd::Motion a = ccd::Motion::linearAngular(Pose::Identity(), Vec3::Zero(), Vec3(10, 0, 0), Vec3::Zero());
  const ccd::Motion b = ccd::Motion::stationary(makePose(Vec3(4, 0, 0), 1, 0, 0, 0));
  const ccd::CcdResult r = checker.query(a, b);
  std::cout << "ccd consumer: " << ccd::toString(r.status) << " at " << r.toc << "\n";
  return r.status == ccd::CcdStatus::Contact && r.toc <= 0.2 && r.toc > 0.2 - 1e-4 ? 0 : 1;
}
