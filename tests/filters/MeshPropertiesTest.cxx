// Mesh topology and geometry checks against shapes whose answers are known in closed form.
#include "AnalyticMeshes.h"
#include "TriangleMesh.h"
#include "VtkMeshConversion.h"

#include <vtkCleanPolyData.h>
#include <vtkSphereSource.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

using namespace gravida;

namespace
{
TriangleMesh unitCube()
{
  return gravida::testing::box({ 0, 0, 0 }, { 1, 1, 1 });
}
} // namespace

TEST(MeshProperties, UnitCubeIsClosedWithVolumeOne)
{
  const MeshProperties p = computeMeshProperties(unitCube());
  EXPECT_TRUE(p.closed);
  EXPECT_TRUE(p.manifold);
  EXPECT_TRUE(p.consistentlyOriented);
  EXPECT_NEAR(p.signedVolume, 1.0, 1e-12);
  EXPECT_NEAR(p.area, 6.0, 1e-12);
  EXPECT_EQ(p.eulerCharacteristic, 2);
  EXPECT_EQ(p.components, 1u);
}

TEST(MeshProperties, FlippedCubeHasNegativeVolume)
{
  TriangleMesh m = unitCube();
  flipOrientation(m);
  EXPECT_NEAR(computeMeshProperties(m).signedVolume, -1.0, 1e-12);
}

TEST(MeshProperties, OpenMeshHasBoundary)
{
  TriangleMesh m = unitCube();
  m.triangles.pop_back();
  const MeshProperties p = computeMeshProperties(m);
  EXPECT_FALSE(p.closed);
  EXPECT_EQ(p.boundaryEdges, 3u);
}

TEST(MeshProperties, InconsistentOrientationIsFound)
{
  TriangleMesh m = unitCube();
  std::swap(m.triangles[0][1], m.triangles[0][2]);
  const MeshProperties p = computeMeshProperties(m);
  EXPECT_FALSE(p.consistentlyOriented);
  EXPECT_GT(p.inconsistentEdges, 0u);
}

TEST(MeshProperties, NonManifoldEdgeAndVertex)
{
  // Three triangles on one edge.
  TriangleMesh fin;
  fin.points = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 } };
  fin.triangles = { { { 0, 1, 2 } }, { { 1, 0, 3 } }, { { 0, 1, 4 } } };
  EXPECT_FALSE(computeMeshProperties(fin).manifold);
  // Two cubes sharing one corner: every edge is fine, the corner is not.
  TriangleMesh two = unitCube();
  const TriangleMesh second = unitCube();
  const int offset = static_cast<int>(two.points.size());
  for (const auto& p : second.points)
  {
    two.points.push_back(p + Eigen::Vector3d(1, 1, 1));
  }
  for (auto t : second.triangles)
  {
    for (int& i : t)
    {
      i = (i == 0) ? 7 : i + offset; // the second cube's corner 0 is the first cube's corner 7
    }
    two.triangles.push_back(t);
  }
  const MeshProperties p = computeMeshProperties(two);
  EXPECT_EQ(p.nonManifoldEdges, 0u);
  EXPECT_EQ(p.nonManifoldVertices, 1u);
  EXPECT_FALSE(p.manifold);
}

TEST(MeshProperties, SphereVolumeAndAreaConverge)
{
  vtkNew<vtkSphereSource> s;
  s->SetRadius(10);
  s->SetThetaResolution(200);
  s->SetPhiResolution(200);
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputConnection(s->GetOutputPort());
  clean->Update();
  const MeshProperties p = computeMeshProperties(toTriangleMesh(clean->GetOutput()));
  EXPECT_TRUE(p.closed);
  EXPECT_NEAR(p.signedVolume, 4.0 / 3.0 * M_PI * 1000, 0.002 * 4.0 / 3.0 * M_PI * 1000);
  EXPECT_NEAR(p.area, 4 * M_PI * 100, 0.002 * 4 * M_PI * 100);
}

TEST(MeshProperties, ComponentsAreRemovedByWhatTheyAre)
{
  // Three spheres: r = 10 outward at the origin, r = 2 outward at x = 30, and r = 3 turned
  // inside out (a cavity) at x = -30. The predicate sees each small one as a mesh of its own
  // with the sign of its volume; the large one is above the size asked about.
  using gravida::testing::icosphere;
  TriangleMesh mesh = icosphere(10, 3);
  auto add = [&mesh](TriangleMesh s, const Eigen::Vector3d& at, bool inward)
  {
    for (auto& p : s.points)
    {
      p += at;
    }
    if (inward)
    {
      flipOrientation(s);
    }
    appendMesh(mesh, s);
  };
  add(icosphere(2, 3), Eigen::Vector3d(30, 0, 0), false);
  add(icosphere(3, 3), Eigen::Vector3d(-30, 0, 0), true);
  int asked = 0;
  const std::size_t removed = removeComponentsIf(mesh,
    1000, // mm^3: the r = 10 sphere (4189 mm^3) is not asked about
    [&asked](const TriangleMesh& piece, double volume)
    {
      ++asked;
      EXPECT_EQ(piece.triangles.size(), 20u * 64u);
      EXPECT_TRUE(computeMeshProperties(piece).closed);
      const Eigen::Vector3d c = std::accumulate(piece.points.begin(),
                                  piece.points.end(),
                                  Eigen::Vector3d(Eigen::Vector3d::Zero())) /
                                static_cast<double>(piece.points.size());
      EXPECT_NEAR(volume, c.x() > 0 ? 4.0 / 3.0 * M_PI * 8 : -4.0 / 3.0 * M_PI * 27, 0.05 * 113);
      return volume < 0; // the cavity goes
    });
  EXPECT_EQ(asked, 2);
  EXPECT_EQ(removed, 1u);
  const MeshProperties p = computeMeshProperties(mesh);
  EXPECT_EQ(p.components, 2u);
  EXPECT_TRUE(p.closed);
  EXPECT_GT(p.signedVolume, 4000);
}

TEST(TetrahedralBoundary, AShellOfTetrahedraGivesItsTwoSurfacesOutward)
{
  // A 3 x 3 x 3 block of unit cubes without the middle one, each cube in six tetrahedra of both
  // orientations (every other one reversed): the boundary is the outer cube's 6 x 9 squares and
  // the cavity's 6, two triangles each, facing out of the solid (volume 27 - 1).
  std::vector<Eigen::Vector3d> points;
  auto id = [](int i, int j, int k) { return (k * 4 + j) * 4 + i; };
  for (int k = 0; k <= 3; ++k)
    for (int j = 0; j <= 3; ++j)
      for (int i = 0; i <= 3; ++i)
        points.emplace_back(i, j, k);
  std::vector<std::array<int, 4>> tets;
  const int perms[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 }, { 2, 1, 0 } };
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
      {
        if (i == 1 && j == 1 && k == 1)
        {
          continue;
        }
        for (const auto& p : perms)
        {
          int c[3] = { i, j, k };
          std::array<int, 4> t{ id(i, j, k), 0, 0, 0 };
          for (int s = 0; s < 3; ++s)
          {
            ++c[p[s]];
            t[std::size_t(s + 1)] = id(c[0], c[1], c[2]);
          }
          if (tets.size() % 2)
          {
            std::swap(t[0], t[1]);
          }
          tets.push_back(t);
        }
      }
  const TriangleMesh b = tetrahedralBoundary(points, tets);
  EXPECT_EQ(b.triangles.size(), 2u * (6 * 9 + 6));
  EXPECT_EQ(b.points.size(), 56u + 8u); // the outer cube's surface nodes and the cavity's corners
  const MeshProperties p = computeMeshProperties(b);
  EXPECT_TRUE(p.closed);
  EXPECT_TRUE(p.consistentlyOriented);
  EXPECT_EQ(p.components, 2u);
  EXPECT_NEAR(p.signedVolume, 26.0, 1e-12);
  EXPECT_NEAR(p.area, 54.0 + 6.0, 1e-12);
}

TEST(MeshProperties, WatertightIncludesVolumesTouchingAlongAnEdge)
{
  // Two unit cubes sharing the edge x = y = 1 (one set of points): closed as a volume's boundary,
  // not manifold.
  TriangleMesh two = unitCube();
  const TriangleMesh b = gravida::testing::box({ 1, 1, 0 }, { 2, 2, 1 });
  std::vector<int> index;
  for (const auto& p : b.points)
  {
    const auto it = std::find(two.points.begin(), two.points.end(), p);
    if (it != two.points.end())
    {
      index.push_back(int(it - two.points.begin()));
    }
    else
    {
      index.push_back(int(two.points.size()));
      two.points.push_back(p);
    }
  }
  for (const auto& t : b.triangles)
  {
    two.triangles.push_back({ index[std::size_t(t[0])], index[std::size_t(t[1])], index[std::size_t(t[2])] });
  }
  ASSERT_EQ(two.points.size(), 14u);
  EXPECT_FALSE(computeMeshProperties(two).closed);
  EXPECT_TRUE(isWatertight(two));
  EXPECT_TRUE(isWatertight(unitCube()));
  TriangleMesh open = unitCube();
  open.triangles.pop_back();
  EXPECT_FALSE(isWatertight(open));
  TriangleMesh flipped = unitCube();
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  EXPECT_FALSE(isWatertight(flipped));
  EXPECT_FALSE(isWatertight(TriangleMesh{}));
}
