// Voxelisation of closed meshes, distance transforms and gap closing, against closed forms: a cube
// whose faces pass exactly through voxel centres (the count is exact), spheres on oblique grids
// (every centre clearly inside or outside the sphere classified as the sphere says), a brute-force
// distance, and two spheres whose gap the closing must bridge.
#include "AnalyticMeshes.h"
#include "MeshVoxelization.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace gravida;
using gravida::testing::box;
using gravida::testing::icosphere;

namespace
{
ImageGeometry grid(const Eigen::Vector3d& origin, const Eigen::Vector3d& spacing,
  std::array<int, 3> size, const Eigen::Matrix3d& direction = Eigen::Matrix3d::Identity())
{
  ImageGeometry g;
  g.origin = origin;
  g.spacing = spacing;
  g.size = size;
  g.direction = direction;
  return g;
}

std::size_t count(const BinaryVolume& v)
{
  std::size_t n = 0;
  for (auto x : v.data)
  {
    n += x ? 1 : 0;
  }
  return n;
}

} // namespace

TEST(MeshVoxelization, CubeThroughVoxelCentresCountsEveryCentreOnce)
{
  // Faces, edges and corners of the cube [2, 12]^3 lie exactly on voxel centres of a 1 mm grid:
  // the half-open rule must count 10 centres per axis, whichever way the mesh is oriented.
  const ImageGeometry g = grid({ 0, 0, 0 }, { 1, 1, 1 }, { 16, 16, 16 });
  TriangleMesh cube = box({ 2, 2, 2 }, { 12, 12, 12 });
  EXPECT_EQ(count(voxelizeMesh(cube, g)), 1000u);
  flipOrientation(cube);
  EXPECT_EQ(count(voxelizeMesh(cube, g)), 1000u);
  // Anisotropic voxels: 10 / 2.5 = 4 centres along z.
  const ImageGeometry a = grid({ 0, 0, 0 }, { 1, 1, 2.5 }, { 16, 16, 8 });
  EXPECT_EQ(count(voxelizeMesh(box({ 2, 2, 2.5 }, { 12, 12, 12.5 }), a)), 400u);
}

TEST(MeshVoxelization, SphereOnAnObliqueGridAgreesWithTheSphere)
{
  const double R = 20;
  const TriangleMesh sphere = icosphere(R, 5); // chord error R (1 - cos) ~ 0.02 mm
  const Eigen::Matrix3d rotation =
    Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d spacing(0.7, 0.9, 1.3);
  const ImageGeometry g =
    grid(rotation * Eigen::Vector3d(-26.3, -25.1, -27.7), spacing, { 76, 60, 44 }, rotation);
  const BinaryVolume v = voxelizeMesh(sphere, g);
  std::size_t wrong = 0, clear = 0;
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i)
      {
        const double r = g.indexToWorld(Eigen::Vector3d(i, j, k)).norm();
        if (std::abs(r - R) > 0.05)
        {
          ++clear;
          wrong += (r < R) != (v.at(i, j, k) != 0) ? 1 : 0;
        }
      }
  EXPECT_GT(clear, 150000u);
  EXPECT_EQ(wrong, 0u);
  const double volume = static_cast<double>(count(v)) * g.voxelVolume();
  EXPECT_NEAR(volume, 4.0 / 3.0 * M_PI * R * R * R, 0.01 * 4.0 / 3.0 * M_PI * R * R * R);
}

TEST(MeshVoxelization, RaysAlongAnyAxisFindTheSameCentres)
{
  // The same inside centres whichever axis the rays run along, on a cube through voxel centres
  // (every face, edge and corner degenerate) and a torus on an oblique anisotropic grid.
  const Eigen::Matrix3d oblique = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const std::pair<TriangleMesh, ImageGeometry> cases[] = {
    { box({ 2, 2, 2 }, { 7, 6, 5 }), grid({ 0, 0, 0 }, { 1, 1, 1 }, { 10, 9, 8 }) },
    { gravida::testing::torus(10, 4, 48, 24), grid({ -16, -16, -8 }, { 0.7, 0.9, 0.5 }, { 46, 36, 34 }, oblique) },
  };
  for (const auto& [mesh, g] : cases)
  {
    std::vector<std::vector<char>> inside(3, std::vector<char>(g.voxelCount(), 0));
    const std::size_t n[3] = { std::size_t(g.size[0]), std::size_t(g.size[1]), std::size_t(g.size[2]) };
    for (int axis = 0; axis < 3; ++axis)
    {
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      forEachInsideSpan(mesh, g,
        [&](std::size_t column, int k0, int k1)
        {
          for (int k = k0; k <= k1; ++k)
          {
            std::size_t idx[3];
            idx[a1] = column % n[a1];
            idx[a2] = column / n[a1];
            idx[axis] = std::size_t(k);
            inside[std::size_t(axis)][idx[0] + n[0] * (idx[1] + n[1] * idx[2])] = 1;
          }
        },
        axis);
    }
    const auto count = std::count(inside[2].begin(), inside[2].end(), 1);
    EXPECT_GE(count, 60); // the cube: 5 x 4 x 3 centres, half-open along every axis
    EXPECT_TRUE(inside[0] == inside[2]);
    EXPECT_TRUE(inside[1] == inside[2]);
  }
  EXPECT_THROW(forEachInsideSpan(box({ 0, 0, 0 }, { 1, 1, 1 }), grid({ 0, 0, 0 }, { 1, 1, 1 }, { 2, 2, 2 }),
                 [](std::size_t, int, int) {}, 3),
    std::invalid_argument);
}

TEST(MeshVoxelization, NonFiniteVertexAndEmptyGridAreRefused)
{
  TriangleMesh m = box({ 0, 0, 0 }, { 1, 1, 1 });
  m.points[3].x() = std::nan("");
  EXPECT_THROW(voxelizeMesh(m, grid({ 0, 0, 0 }, { 1, 1, 1 }, { 4, 4, 4 })), std::invalid_argument);
  EXPECT_THROW(voxelizeMesh(box({ 0, 0, 0 }, { 1, 1, 1 }), ImageGeometry{}), std::invalid_argument);
}

TEST(DistanceTransform, MatchesBruteForceOnAnisotropicVoxels)
{
  const ImageGeometry g = grid({ 0, 0, 0 }, { 1.0, 1.5, 4.0 }, { 13, 9, 7 });
  BinaryVolume mask(g, 0);
  std::mt19937 random(3);
  std::vector<Eigen::Vector3d> set;
  for (int n = 0; n < 12; ++n)
  {
    const int i = random() % 13, j = random() % 9, k = random() % 7;
    mask.at(i, j, k) = 1;
    set.push_back(g.indexToWorld(Eigen::Vector3d(i, j, k)));
  }
  const ImageVolume<float> d = squaredDistanceTransform(mask);
  for (int k = 0; k < 7; ++k)
    for (int j = 0; j < 9; ++j)
      for (int i = 0; i < 13; ++i)
      {
        double best = 1e300;
        for (const auto& s : set)
        {
          best = std::min(best, (g.indexToWorld(Eigen::Vector3d(i, j, k)) - s).squaredNorm());
        }
        ASSERT_NEAR(d.at(i, j, k), best, 1e-4 * (1 + best)) << i << " " << j << " " << k;
      }
  EXPECT_TRUE(std::isinf(squaredDistanceTransform(BinaryVolume(g, 0)).data[0]));
}

TEST(GapClosing, ConvexShapeKeepsItsSurfaceAndTheOffsetMovesIt)
{
  const double R = 20;
  GapClosingOptions o;
  o.radius = 6;
  o.spacing = 1;
  for (double offset : { 0.0, 2.0 })
  {
    o.offset = offset;
    const TriangleMesh closed = closeGaps(icosphere(R, 5), o);
    const MeshProperties p = computeMeshProperties(closed);
    EXPECT_TRUE(p.closed);
    EXPECT_EQ(p.components, 1u);
    EXPECT_GT(p.signedVolume, 0);
    for (const auto& x : closed.points)
    {
      // Voxel centres decide the solid: half a voxel diagonal at worst; the offset measures from
      // the centres inside the closing, which adds up to about one grid step.
      ASSERT_NEAR(x.norm(), R + offset, (offset > 0 ? 1.0 : 0.87) * o.spacing) << x.transpose();
    }
  }
}

TEST(GapClosing, TwoSpheresAcrossANarrowGapBecomeOneSolidThatHoldsBoth)
{
  // Two spheres of 15 mm, 2 mm apart: closing by 6 mm bridges the gap (wider than 2 mm but far
  // narrower than 12 mm), the far sides stay where they were.
  const double R = 15, gap = 2;
  TriangleMesh a = icosphere(R, 4), b = icosphere(R, 4);
  for (auto& p : a.points)
  {
    p.x() -= R + gap / 2;
  }
  for (auto& p : b.points)
  {
    p.x() += R + gap / 2;
  }
  TriangleMesh both = a;
  appendMesh(both, b);
  GapClosingOptions o;
  o.radius = 6;
  o.spacing = 0.75;
  const TriangleMesh closed = closeGaps(both, o);
  const MeshProperties p = computeMeshProperties(closed);
  EXPECT_TRUE(p.closed);
  EXPECT_EQ(p.components, 1u);
  // Bridged: there is surface neither sphere has, around the gap.
  const double spheres = 2 * 4.0 / 3.0 * M_PI * R * R * R;
  EXPECT_GT(p.signedVolume, spheres * 1.01);
  // The far poles are unchanged; the bridge is inside the two spheres' convex hull.
  double lo = 1e9, hi = -1e9;
  for (const auto& x : closed.points)
  {
    lo = std::min(lo, x.x());
    hi = std::max(hi, x.x());
    ASSERT_LT(std::hypot(x.y(), x.z()), R + 0.87 * o.spacing);
  }
  EXPECT_NEAR(lo, -(2 * R + gap / 2), 0.87 * o.spacing);
  EXPECT_NEAR(hi, 2 * R + gap / 2, 0.87 * o.spacing);
  // The closed solid holds both spheres: every voxel centre inside either is inside it.
  const ImageGeometry g = grid({ -35, -17, -17 }, { 1, 1, 1 }, { 71, 35, 35 });
  const BinaryVolume in = voxelizeMesh(both, g), out = voxelizeMesh(closed, g);
  std::size_t lost = 0;
  for (std::size_t i = 0; i < in.data.size(); ++i)
  {
    const Eigen::Vector3d x = g.indexToWorld(Eigen::Vector3d(double(i % 71), double(i / 71 % 35), double(i / (71 * 35))));
    const bool deep = std::min((x - Eigen::Vector3d(-R - gap / 2, 0, 0)).norm(),
        (x - Eigen::Vector3d(R + gap / 2, 0, 0)).norm()) < R - 0.87 * o.spacing;
    lost += deep && in.data[i] && !out.data[i] ? 1 : 0;
  }
  EXPECT_EQ(lost, 0u);
}

TEST(GapClosing, BadOptionsAreRefused)
{
  GapClosingOptions o;
  o.radius = 0;
  EXPECT_THROW(closeGaps(icosphere(5, 2), o), std::invalid_argument);
  o.radius = 2;
  o.offset = -1;
  EXPECT_THROW(closeGaps(icosphere(5, 2), o), std::invalid_argument);
  o.offset = 0;
  o.spacing = 1e-4; // 1e11 voxels
  EXPECT_THROW(closeGaps(icosphere(50, 2), o), std::invalid_argument);
}
