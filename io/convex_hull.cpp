// Convex hull of a point cloud with qhull (Debian libqhull-dev, the reentrant libqhull_r), the
// library ROS, MoveIt, FCL and Drake use for the same job. qhull refuses flat and collinear
// input ("initial simplex is flat"); those are detected first (principal-axis thickness) and
// handled exactly: the 2-D hull in the plane, or the two end points of the line.
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <Eigen/Eigenvalues>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "sca/mesh.hpp"
#include "io/small_hull.hpp"

namespace sca {
namespace {

constexpr double kFlatRelative = 1e-9;  // thickness / extent below which a cloud is flat

ConvexHull qhull3d(std::span<const Eigen::Vector3d> points, bool* failed) {
  std::vector<coordT> coords;
  coords.reserve(3 * points.size());
  for (const auto& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  qhT qh_storage;
  qhT* qh = &qh_storage;
  std::FILE* sink = std::fopen("/dev/null", "w");
  qh_zero(qh, sink);
  char options[] = "qhull Qt";
  const int exit_code = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False, options, nullptr, sink);
  ConvexHull hull;
  *failed = exit_code != 0;
  if (!*failed) {
    vertexT* vertex;
    FORALLvertices { hull.vertices.push_back(points[static_cast<std::size_t>(qh_pointid(qh, vertex->point))]); }
    qh_getarea(qh, qh->facet_list);
    hull.volume = qh->totvol;
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (sink) std::fclose(sink);
  return hull;
}

}  // namespace

ConvexHull convexHull(std::span<const Eigen::Vector3d> points) {
  if (points.empty()) throw std::invalid_argument("convexHull: no points");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("convexHull: a point has a non-finite coordinate");
    mean += p;
  }
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Matrix3d R = eig.eigenvectors();  // ascending spread
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& p : points) {
    const Eigen::Vector3d q = R.transpose() * (p - mean);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Eigen::Vector3d extent = hi - lo;  // along the axes of smallest .. largest spread
  const double eps = kFlatRelative * extent.maxCoeff();
  ConvexHull hull;
  if (extent[0] > eps && points.size() >= 4) {
    bool failed = false;
    hull = qhull3d(points, &failed);
    if (!failed) return hull;
  }
  // Flat (or qhull gave up on a nearly flat cloud): the polygon in the plane of largest spread.
  std::vector<int> all(points.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  if (extent.maxCoeff() == 0.0) return {{points.front()}, 0.0};
  const std::vector<int> loop = detail::planarHull(points, all, R.col(0), eps);
  for (const int i : loop) hull.vertices.push_back(points[static_cast<std::size_t>(i)]);
  hull.volume = 0.0;
  return hull;
}

}  // namespace sca
