// addCollisionShape: a link's collision element kept twice — as the shape itself (for CCD)
// and as its point model (for DISP and the joint-space bounds).
#include <cdist/error.hpp>
#include <cdist/robot/robot_model.hpp>

#include <cmath>

#include "link_geometry.hpp"

namespace cdist::robot {

void addCollisionShape(Link& link, CollisionShape shape, const std::string& what) {
  if (!shape.size.allFinite() || !shape.origin.matrix().allFinite())
    throw Error(ErrorCode::NonFiniteValue, what + ": non-finite size or origin");
  if ((shape.size.array() < 0).any()) throw Error(ErrorCode::InvalidArgument, what + ": a negative size");
  detail::ElementPoints element;
  switch (shape.type) {
    case ShapeType::Box:
      element = detail::boxPoints(shape.size);
      break;
    case ShapeType::Cylinder:
      element = detail::cylinderPoints(shape.size.x(), shape.size.y());
      break;
    case ShapeType::Sphere:
      element = detail::spherePoints(shape.size.x());
      break;
    case ShapeType::Mesh:
      validateMesh(shape.mesh, what);
      element.points = shape.mesh.vertices;
      element.triangles = shape.mesh.triangles.size();
      break;
  }
  for (const Vec3& p : element.points) link.points.push_back(shape.origin * p);
  link.triangles += element.triangles;
  link.shapes.push_back(std::move(shape));
}

}  // namespace cdist::robot
