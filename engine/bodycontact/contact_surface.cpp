#include "bodycontact/contact_surface.hpp"

#include <algorithm>
#include <cmath>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/detail/gjk_solver_libccd.h>
#include <fcl/narrowphase/distance.h>
#include <stdexcept>
#include <string>

namespace quakerail::bodycontact {
namespace {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

std::string metres(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g m", v);
  return buffer;
}

/// A polygon corner and its barycentric coordinates in the mesh triangle it came from.
struct Corner {
  Eigen::Vector3d point;
  Eigen::Vector3d weights;
};

/// Keeps the part of a convex polygon on the side where sign·(z − level) ≥ 0.
std::vector<Corner> clip_at_height(const std::vector<Corner>& polygon, double level, double sign) {
  std::vector<Corner> out;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const Corner& a = polygon[i];
    const Corner& b = polygon[(i + 1) % n];
    const double da = sign * (a.point.z() - level), db = sign * (b.point.z() - level);
    if (da >= 0) out.push_back(a);
    if ((da >= 0) != (db >= 0)) {
      const double f = da / (da - db);
      out.push_back({a.point + (b.point - a.point) * f, a.weights + (b.weights - a.weights) * f});
    }
  }
  return out;
}

}  // namespace

SurfaceQuery::SurfaceQuery()
    : request_(std::make_unique<fcl::DistanceRequest<double>>()),
      result_(std::make_unique<fcl::DistanceResult<double>>()),
      solver_(std::make_unique<fcl::detail::GJKSolver_libccd<double>>()) {
  request_->enable_nearest_points = true;
  request_->enable_signed_distance = false;  // Γ is an open surface: its side comes from the normal
  request_->rel_err = 0.0;
  request_->abs_err = 0.0;
}
SurfaceQuery::~SurfaceQuery() = default;
SurfaceQuery::SurfaceQuery(SurfaceQuery&&) noexcept = default;
SurfaceQuery& SurfaceQuery::operator=(SurfaceQuery&&) noexcept = default;

ContactSurface::~ContactSurface() = default;
ContactSurface::ContactSurface(ContactSurface&&) noexcept = default;
ContactSurface& ContactSurface::operator=(ContactSurface&&) noexcept = default;

ContactSurface::ContactSurface(const geometry::TriangleMesh& mesh, const SurfaceDefinition& definition)
    : definition_(definition) {
  if (!(definition.lower < definition.upper))
    throw std::invalid_argument("lower line L1 at " + metres(definition.lower) + " is not below upper line L2 at " +
                                metres(definition.upper) + ": expected L1 < L2");
  const double side = static_cast<double>(definition.side);
  faces_bottom_ = 1e300;
  faces_top_ = -1e300;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    if (cross.norm() <= 0.0) continue;
    const Eigen::Vector3d normal = cross.normalized();
    const double centroid_y = (a.y() + b.y() + c.y()) / 3.0;
    // On this side of the track, and looking back towards its centre (−side·y).
    if (side * centroid_y <= 0.0 || -side * normal.y() < definition.facing_cosine) continue;
    faces_bottom_ = std::min({faces_bottom_, a.z(), b.z(), c.z()});
    faces_top_ = std::max({faces_top_, a.z(), b.z(), c.z()});
    std::vector<Corner> polygon{{a, {1, 0, 0}}, {b, {0, 1, 0}}, {c, {0, 0, 1}}};
    polygon = clip_at_height(polygon, definition.lower, +1.0);
    polygon = clip_at_height(polygon, definition.upper, -1.0);
    if (polygon.size() < 3) continue;
    const int first = static_cast<int>(vertices_.size());
    const int mesh_triangle = static_cast<int>(&t - mesh.triangles.data());
    for (const Corner& corner : polygon) {
      vertices_.push_back(corner.point);
      vertex_sources_.push_back({mesh_triangle, corner.weights});
    }
    for (size_t k = 1; k + 1 < polygon.size(); ++k) {
      triangles_.emplace_back(first, first + static_cast<int>(k), first + static_cast<int>(k) + 1);
      triangle_normals_.push_back(normal);
    }
  }
  const std::string which = definition.side == WallSide::Left ? "left" : "right";
  if (faces_bottom_ > faces_top_)
    throw std::invalid_argument("mesh '" + mesh.source + "' has no faces on the " + which +
                                " of the track that face the track: expected a wall's inner face");
  const std::string range = " (the " + which + " faces facing the track span " + metres(faces_bottom_) + " to " +
                            metres(faces_top_) + " above rail top)";
  if (definition.lower < faces_bottom_ - 1e-9 || definition.lower > faces_top_ + 1e-9)
    throw std::invalid_argument("lower line L1 at " + metres(definition.lower) + " is outside the mesh" + range);
  if (definition.upper < faces_bottom_ - 1e-9 || definition.upper > faces_top_ + 1e-9)
    throw std::invalid_argument("upper line L2 at " + metres(definition.upper) + " is outside the mesh" + range);
  if (triangles_.empty())
    throw std::invalid_argument("no face of the mesh lies between L1 and L2" + range);
  x_min_ = 1e300;
  x_max_ = -1e300;
  bounds_.setEmpty();
  for (const Eigen::Vector3d& v : vertices_) {
    x_min_ = std::min(x_min_, v.x());
    x_max_ = std::max(x_max_, v.x());
    bounds_.extend(v);
  }
  // The query point as a one-triangle mesh collapsed to a point: mesh–mesh
  // distance needs no per-query work on the probe, whereas a sphere probe makes
  // FCL fit a bounding volume to it (an eigen-decomposition and a small
  // allocation) on every query — measured as most of the query's cost.
  {
    auto point = std::make_shared<Bvh>();
    const std::vector<Eigen::Vector3d> corners(3, Eigen::Vector3d::Zero());
    const std::vector<fcl::Triangle> one{fcl::Triangle(0, 1, 2)};
    point->beginModel(1, 3);
    point->addSubModel(corners, one);
    point->endModel();
    point->computeLocalAABB();
    probe_ = point;
  }
  build_bvh();
}

ContactSurface ContactSurface::clone() const {
  ContactSurface copy;
  copy.definition_ = definition_;
  copy.vertices_ = vertices_;
  copy.vertex_sources_ = vertex_sources_;
  copy.triangles_ = triangles_;
  copy.triangle_normals_ = triangle_normals_;
  copy.faces_bottom_ = faces_bottom_;
  copy.faces_top_ = faces_top_;
  copy.x_min_ = x_min_;
  copy.x_max_ = x_max_;
  copy.bounds_ = bounds_;
  copy.probe_ = probe_;  // never modified: shared
  copy.build_bvh();
  return copy;
}

void ContactSurface::build_bvh() {
  auto bvh = std::make_shared<Bvh>();
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(triangles_.size());
  for (const Eigen::Vector3i& t : triangles_) triangles.emplace_back(t[0], t[1], t[2]);
  bvh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices_.size()));
  bvh->addSubModel(vertices_, triangles);
  bvh->endModel();
  bvh->computeLocalAABB();
  bvh_ = bvh;
}

void ContactSurface::update_vertices(const std::vector<Eigen::Vector3d>& moved) {
  if (moved.size() != vertices_.size())
    throw std::invalid_argument("ContactSurface::update_vertices: expected " + std::to_string(vertices_.size()) +
                                " vertices, found " + std::to_string(moved.size()));
  vertices_ = moved;
  for (size_t i = 0; i < triangles_.size(); ++i) {
    const Eigen::Vector3i& t = triangles_[i];
    const Eigen::Vector3d cross = (vertices_[t[1]] - vertices_[t[0]]).cross(vertices_[t[2]] - vertices_[t[0]]);
    if (cross.norm() > 0.0) triangle_normals_[i] = cross.normalized();
  }
  auto& bvh = static_cast<Bvh&>(*bvh_);
  bvh.beginUpdateModel();
  bvh.updateSubModel(vertices_);
  bvh.endUpdateModel(/*refit=*/true, /*bottomup=*/true);
  bvh.computeLocalAABB();
}

bool ContactSurface::out_of_reach(const Eigen::Vector3d& query, double margin) const {
  // Behind Γ's side: beyond the face nearest to the track (a point through the wall is never skipped).
  const bool behind = definition_.side == WallSide::Left ? query.y() > bounds_.min().y()
                                                         : query.y() < bounds_.max().y();
  return !behind && bounds_.exteriorDistance(query) > margin;
}

void ContactSurface::closest_point(const Eigen::Vector3d& query, SurfaceQuery& scratch, SurfacePoint& out) const {
  fcl::DistanceResult<double>& result = *scratch.result_;
  result.clear();
  const fcl::Transform3d identity = fcl::Transform3d::Identity();
  fcl::Transform3d at_query = fcl::Transform3d::Identity();
  at_query.translation() = query;
  fcl::distance(bvh_.get(), identity, probe_.get(), at_query, scratch.solver_.get(), *scratch.request_, result);
  out.found = result.b1 >= 0 && result.b1 < static_cast<int>(triangles_.size());
  if (!out.found) {
    out.projects_inside = false;
    return;
  }
  out.triangle = result.b1;
  out.distance = std::max(0.0, result.min_distance);
  out.point = out.distance > 0.0 ? Eigen::Vector3d(result.nearest_points[0]) : query;
  const Eigen::Vector3d& n = triangle_normals_[out.triangle];
  out.normal = n;
  // Inside Γ when the offset to the closest point is along the normal: the
  // point's projection falls on a face, not past an edge (L1, L2 or the ends).
  const Eigen::Vector3d offset = query - out.point;
  const Eigen::Vector3d tangential = offset - offset.dot(n) * n;
  out.projects_inside = tangential.norm() <= 1e-9 + 1e-6 * offset.norm();
  const Eigen::Vector3d x_axis(1, 0, 0), z_axis(0, 0, 1);
  out.along = (x_axis - x_axis.dot(n) * n).normalized();
  out.up = (z_axis - z_axis.dot(n) * n - z_axis.dot(out.along) * out.along).normalized();
}

}  // namespace quakerail::bodycontact
