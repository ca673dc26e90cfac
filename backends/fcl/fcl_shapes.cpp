// The FCL shapes of a swept-sphere volume (1): backends/README.md "How volumes map to FCL shapes".
#include "backends/fcl/fcl_shapes.hpp"

#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/sphere.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace sca::backend_detail {

using Eigen::Vector3d;

FclVolume makeFclVolume(const CollisionVolume& v) {
  if (!(v.radius >= 0.0) || !std::isfinite(v.radius))
    throw std::invalid_argument("FCL backend: volume '" + v.name + "' has radius " + std::to_string(v.radius) +
                                ", expected a finite r >= 0");
  FclVolume out;
  const CoreGeometry core = backend_detail::computeConvexHull(v.p_L);  // throws on empty / NaN
  out.radius = v.radius;
  for (const auto& p : core.vertices)
    for (const auto& q : core.vertices) out.core_diameter = std::max(out.core_diameter, (p - q).norm());
  out.link = v.link;
  out.kind = core.kind;
  out.hull_L = core.vertices;
  out.centroid_L = core.centroid;
  switch (core.kind) {
    case CoreKind::kPoint:  // exact: sphere of radius r about the point
      out.shape = std::make_shared<fcl::Sphered>(v.radius);
      out.core_shape = std::make_shared<fcl::Sphered>(0.0);
      for (int k = 0; k < 2; ++k) {
        out.shrunk_radius[k] = v.radius / (k == 0 ? 4.0 : 32.0);
        out.shrunk[k] = std::make_shared<fcl::Sphered>(out.shrunk_radius[k]);
      }
      out.X_LS.translation() = core.vertices[0];
      break;
    case CoreKind::kSegment: {  // exact: FCL's capsule is centred, along its local z
      const Vector3d a = core.vertices[0], b = core.vertices[1];
      const double length = (b - a).norm();
      out.shape = std::make_shared<fcl::Capsuled>(v.radius, length);
      out.core_shape = std::make_shared<fcl::Capsuled>(0.0, length);
      for (int k = 0; k < 2; ++k) {
        out.shrunk_radius[k] = v.radius / (k == 0 ? 4.0 : 32.0);
        out.shrunk[k] = std::make_shared<fcl::Capsuled>(out.shrunk_radius[k], length);
      }
      out.axis_L = (b - a) / length;
      out.X_LS.linear() = Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), (b - a) / length).toRotationMatrix();
      out.X_LS.translation() = 0.5 * (a + b);
      break;
    }
    case CoreKind::kPolygon:
    case CoreKind::kPolyhedron: {  // core as fcl::Convex; radius subtracted after (3)
      auto vertices = std::make_shared<const std::vector<fcl::Vector3d>>(core.vertices.begin(), core.vertices.end());
      auto faces = std::make_shared<const std::vector<int>>(core.faces);
      // throw_if_invalid = false: a near-degenerate hull only disables FCL's edge walking.
      out.shape = std::make_shared<fcl::Convexd>(vertices, core.num_faces, faces, false);
      out.core_shape = out.shape;
      out.shrunk = {out.shape, out.shape};
      out.post_radius = v.radius;
      for (std::size_t f = 0, i = 0; f < static_cast<std::size_t>(core.num_faces); ++f) {
        const int n = core.faces[i];
        const Vector3d& p0 = core.vertices[core.faces[i + 1]];
        const Vector3d normal = (core.vertices[core.faces[i + 2]] - p0).cross(core.vertices[core.faces[i + 3]] - p0);
        if (core.kind == CoreKind::kPolyhedron && normal.norm() > 0) out.face_normals_L.push_back(normal.normalized());
        i += n + 1;
      }
      if (core.kind == CoreKind::kPolygon) {  // the flat core's normal: a candidate direction
        const Vector3d& p0 = core.vertices[core.faces[1]];
        out.axis_L = (core.vertices[core.faces[2]] - p0).cross(core.vertices[core.faces[3]] - p0).normalized();
      }
      break;
    }
  }
  out.shape->computeLocalAABB();
  out.core_shape->computeLocalAABB();
  for (auto& g : out.shrunk) g->computeLocalAABB();
  return out;
}

}  // namespace sca::backend_detail
