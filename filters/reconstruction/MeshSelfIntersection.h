// Whether a triangle mesh crosses itself: CGAL's Polygon_mesh_processing::self_intersections
// (pairs of triangles that intersect other than along a shared edge or vertex), the check the
// reconstruction's meshes must pass (issue 14). Compiled with the other CGAL code
// (gravida_filters_cgal).
#pragma once

#include "TriangleMesh.h"

#include <array>
#include <cstddef>
#include <vector>

namespace gravida
{

struct SelfIntersectionReport
{
  bool checked = false;  ///< false when the mesh is not a manifold CGAL can take (then pairs = 0)
  std::size_t pairs = 0; ///< pairs of triangles that intersect
  /// Of those, pairs with a vertex at the very same place (two vertices of one position, not
  /// shared): they touch there, which CGAL counts as an intersection.
  std::size_t touching = 0;
  /// Where the first pair that does not touch lies (the centroid of its two triangles), when
  /// there is one (pairs > touching).
  Eigen::Vector3d firstCrossing{ 0, 0, 0 };
  /// The centres of the crossing pairs (those that do not touch), the first `listed` of them.
  static constexpr std::size_t listed = 100;
  std::vector<Eigen::Vector3d> crossings;
  /// The two triangles (indices into the mesh's) of every pair that crosses (does not touch).
  std::vector<std::array<std::size_t, 2>> crossingTriangles;
};

/// The pairs of triangles of `mesh` that intersect each other. A mesh that is not manifold is not
/// checked, unless `asSoup`: then its points are duplicated where it is not (the triangles that
/// met there count as touching).
SelfIntersectionReport selfIntersections(const TriangleMesh& mesh, bool asSoup = false);

} // namespace gravida
