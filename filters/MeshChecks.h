// Checks of a model's meshes for the validation report (`gravida check`, the build's check stage):
// each mesh closed, manifold and not crossing itself (CGAL's Polygon_mesh_processing, through
// selfIntersections), and meshes that must not overlap tested vertex by vertex against each other
// by signed distance: a tissue of the unit inside another (the partition's promise), a bone in the
// unit, a part of the model outside the body.
#pragma once

#include "MeshSelfIntersection.h"
#include "TriangleMesh.h"

#include <Eigen/Core>

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace gravida
{

class TriangleMeshDistance;

struct MeshCheckFigures
{
  MeshProperties properties;    ///< closed, manifold, boundary and non-manifold edges, ...
  SelfIntersectionReport self;  ///< CGAL's self_intersections (a mesh that is not manifold as a soup)
  /// Closed, manifold, consistently oriented outward and no pair of triangles crossing (pairs
  /// that only touch at a vertex's place, two vertices at one position, are reported but not
  /// counted as crossing).
  bool passed() const
  {
    return properties.closed && properties.manifold && properties.consistentlyOriented &&
      properties.signedVolume > 0 && self.checked && self.pairs == self.touching;
  }
};

/// The figures of one mesh.
MeshCheckFigures checkMesh(const TriangleMesh& mesh);

struct WrongSide
{
  std::size_t vertices = 0;          ///< points on the wrong side by more than the tolerance
  double deepest = 0;                ///< mm, the largest such distance (>= 0)
  Eigen::Vector3d where{ 0, 0, 0 };  ///< the point of it
};

/// The points that lie inside `surface` (signed distance below -tolerance), or with `mustBeInside`
/// outside it (above +tolerance). `bounds` is the surface's box (computeMeshProperties): a point
/// outside it is outside without a query. Runs on every core.
WrongSide pointsOnWrongSide(const std::vector<Eigen::Vector3d>& points, const TriangleMeshDistance& surface,
  const MeshProperties& bounds, bool mustBeInside, double tolerance);

/// pointsOnWrongSide for many points against one mesh, answered mostly without a distance query:
/// the mesh's inside is voxelised on a grid over its box (exact at voxel centres, voxelizeMesh) and
/// every voxel that a triangle's box (grown by the tolerance) meets is marked. A point in an
/// unmarked voxel has no surface within the tolerance between it and the voxel's centre, so it is
/// on the centre's side by more than the tolerance; only points in marked voxels, and the points
/// on the wrong side (for their depth), are queried. The mesh must be closed and oriented outward.
/// The same answer as pointsOnWrongSide for a mesh that does not cross itself; for one that does,
/// a point in an unmarked voxel is inside where the winding number says so (as the voxel model
/// takes it; its depth is its distance to the surface), a point near the surface where the sign
/// of its distance to the closest triangle says so: under a fold of skin through the belly the
/// two may disagree.
class MeshSideTest
{
public:
  /// `voxels`: about how many voxels the grid may have (its spacing at least 0.25 mm).
  MeshSideTest(const TriangleMesh& mesh, double tolerance, std::size_t voxels = 4000000);
  ~MeshSideTest();
  WrongSide wrongSide(const std::vector<Eigen::Vector3d>& points, bool mustBeInside) const;
  /// Points the calls so far had to query (for the tests and the benchmarks).
  std::size_t queries() const { return Queries.load(); }

private:
  MeshProperties Properties;
  std::unique_ptr<TriangleMeshDistance> Distance;
  double Tolerance;
  Eigen::Vector3d Origin{ 0, 0, 0 };
  double Spacing = 1;
  std::array<int, 3> Size{ { 0, 0, 0 } };
  std::vector<std::uint8_t> Inside, Marked;
  mutable std::atomic<std::size_t> Queries{ 0 };
};

/// The points within `margin` of the box of `bounds` that are not exactly (bit for bit) one of
/// `sortedVertices` (sortedVertexKeys of the other mesh): tissues that meet share their vertices
/// there (a partition's meshes), and those need no query.
std::vector<Eigen::Vector3d> pointsToQuery(const std::vector<Eigen::Vector3d>& points, const MeshProperties& bounds,
  double margin, const std::vector<std::array<double, 3>>& sortedVertices);

/// A mesh's vertices as sorted keys, for pointsToQuery.
std::vector<std::array<double, 3>> sortedVertexKeys(const TriangleMesh& mesh);

} // namespace gravida
