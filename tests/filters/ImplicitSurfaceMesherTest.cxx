// The mesher on analytic surfaces: closed, manifold, outward, vertices on the exact surface.
#include "ImplicitShapes.h" // smoothUnion, for a test shape
#include "ImplicitSurfaceMesher.h"
#include "PelvisSkeleton.h"

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <cmath>
#include <map>

using namespace gravida;

namespace
{
Box3 cube(double r)
{
  Box3 b;
  b.extend(Eigen::Vector3d::Constant(-r));
  b.extend(Eigen::Vector3d::Constant(r));
  return b;
}
} // namespace

TEST(ImplicitSurfaceMesher, SphereIsClosedOutwardAndExact)
{
  const double R = 10;
  auto f = [&](const Eigen::Vector3d& p) { return p.norm() - R; };
  ImplicitMeshOptions o;
  o.spacing = 0.5;
  const TriangleMesh m = meshImplicitFunction(f, cube(R), o);
  const MeshProperties p = computeMeshProperties(m);
  EXPECT_TRUE(p.closed);
  EXPECT_TRUE(p.manifold);
  EXPECT_TRUE(p.consistentlyOriented);
  EXPECT_EQ(p.components, 1u);
  EXPECT_GT(p.signedVolume, 0);
  double worst = 0;
  for (const auto& x : m.points)
  {
    worst = std::max(worst, std::abs(x.norm() - R));
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(p.signedVolume, 4.0 / 3.0 * M_PI * R * R * R, 0.005 * 4.0 / 3.0 * M_PI * R * R * R);
}

TEST(ImplicitSurfaceMesher, NarrowBandGivesTheSameMeshAsFullSampling)
{
  auto f = [](const Eigen::Vector3d& p) {
    return smoothUnion((p - Eigen::Vector3d(-6, 0, 0)).norm() - 8, (p - Eigen::Vector3d(7, 0, 0)).norm() - 6, 3);
  };
  ImplicitMeshOptions narrow;
  narrow.spacing = 0.4;
  ImplicitMeshOptions full = narrow;
  full.lipschitz = 1e9; // every block is sampled
  const TriangleMesh a = meshImplicitFunction(f, cube(16), narrow);
  const TriangleMesh b = meshImplicitFunction(f, cube(16), full);
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  EXPECT_NEAR(computeMeshProperties(a).signedVolume, computeMeshProperties(b).signedVolume, 1e-6);
}

TEST(ImplicitSurfaceMesher, NestedShellsKeepTheirOrientation)
{
  // A hollow ball: inside between r = 5 and r = 9; volume of the shell.
  auto f = [](const Eigen::Vector3d& p) { return std::max(p.norm() - 9, 5 - p.norm()); };
  ImplicitMeshOptions o;
  o.spacing = 0.3;
  const MeshProperties p = computeMeshProperties(meshImplicitFunction(f, cube(9), o));
  EXPECT_TRUE(p.closed);
  EXPECT_EQ(p.components, 2u);
  const double shell = 4.0 / 3.0 * M_PI * (729 - 125);
  EXPECT_NEAR(p.signedVolume, shell, 0.01 * shell);
}

TEST(ImplicitSurfaceMesher, EmptyFunctionGivesEmptyMesh)
{
  auto f = [](const Eigen::Vector3d&) { return 1.0; };
  EXPECT_TRUE(meshImplicitFunction(f, cube(3)).empty());
}

TEST(ImplicitSurfaceMesher, ProjectionFoldsNoTriangleOntoItsNeighbour)
{
  // The iliac wing is a thin plate whose faces run close to grid planes at 1.5 mm: before the
  // fold guard, projecting the slivers there onto the surface folded pairs of them onto each other
  // (normals 179.9 degrees apart), and signed distances to the mesh took the wrong side.
  const PelvisSkeleton skeleton(PelvisSkeleton::canonicalLandmarks());
  const std::vector<SkeletonPart> parts = skeleton.meshes(1.5);
  ASSERT_EQ(parts.front().name, "right hip bone");
  const TriangleMesh& m = parts.front().mesh;
  std::map<std::pair<int, int>, std::vector<int>> edges;
  for (int t = 0; t < static_cast<int>(m.triangles.size()); ++t)
  {
    for (int e = 0; e < 3; ++e)
    {
      const int a = m.triangles[t][e], b = m.triangles[t][(e + 1) % 3];
      edges[{ std::min(a, b), std::max(a, b) }].push_back(t);
    }
  }
  auto normal = [&](int t)
  {
    const auto& x = m.triangles[t];
    return Eigen::Vector3d((m.points[x[1]] - m.points[x[0]]).cross(m.points[x[2]] - m.points[x[0]]));
  };
  std::size_t folded = 0;
  for (const auto& [edge, triangles] : edges)
  {
    ASSERT_EQ(triangles.size(), 2u);
    const Eigen::Vector3d a = normal(triangles[0]), b = normal(triangles[1]);
    if (a.norm() > 0 && b.norm() > 0 && a.normalized().dot(b.normalized()) < -0.9)
    {
      ++folded;
    }
  }
  EXPECT_EQ(folded, 0u);
  // The guard keeps the projection elsewhere: nearly all vertices are on the exact surface (229
  // of 38 840 are not, 150 of them at creases where projection stops anyway).
  std::size_t off = 0;
  for (const auto& p : m.points)
  {
    off += std::abs(skeleton.partFunction(0, p)) > 1e-4 ? 1 : 0;
  }
  EXPECT_LT(off, m.points.size() / 100) << off << " of " << m.points.size();
}
