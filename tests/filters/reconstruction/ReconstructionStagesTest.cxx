// Stages of the reconstruction split out of TissueReconstruction.cxx, each against a truth of its
// own (the whole method is tested end to end in ReconstructionTest.cxx):
//   VoxelSurfaces  a single voxel's surface is the octahedron of its face centres (volume 1/6 of
//                  the voxel, on an anisotropic grid too), also among other labels of a shared
//                  map; a ball of voxels keeps its volume;
//   FarFromPoints  never says "far" where brute force finds a point within the radius;
//   StrayPieces    a speck in the background is dropped with a warning, the supported piece kept.
#include "AnalyticMeshes.h"
#include "FarFromPoints.h"
#include "StrayPieces.h"
#include "VoxelSurfaces.h"

#include <gtest/gtest.h>

#include <random>

using namespace gravida;

namespace
{
LabelMap ballOfVoxels(const Eigen::Vector3d& spacing, double radius, int n)
{
  ImageGeometry g;
  g.size = { n, n, n };
  g.spacing = spacing;
  LabelMap m(g, 0);
  const Eigen::Vector3d c = 0.5 * (n - 1) * spacing;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if ((g.indexToWorld(Eigen::Vector3d(i, j, k)) - g.origin - c).norm() <= radius)
          m.at(i, j, k) = 5;
  return m;
}
} // namespace

TEST(VoxelSurfaces, OneVoxelIsTheOctahedronOfItsFaceCentres)
{
  for (const Eigen::Vector3d& spacing : { Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, 1, 4) })
  {
    ImageGeometry g;
    g.size = { 3, 3, 3 };
    g.spacing = spacing;
    LabelMap m(g, 0);
    m.at(1, 1, 1) = 7;
    const double voxel = spacing.prod();
    for (const TriangleMesh& s : { marchingCubes(m, 7), discreteFlyingEdges(m, 7) })
    {
      const MeshProperties p = computeMeshProperties(s);
      EXPECT_TRUE(p.closed);
      EXPECT_EQ(s.triangles.size(), 8u);
      EXPECT_NEAR(p.signedVolume, voxel / 6, 1e-9 * voxel) << spacing.transpose();
    }
  }
}

// Slicer contours a shared labelmap with each segment's value (PaddedLabelImage): a voxel with
// neighbours of other labels on every face is still the octahedron of its face centres, and so is
// one on the image border among labels beyond a byte.
TEST(VoxelSurfaces, ALabelAmongOthersIsContouredByItsValue)
{
  ImageGeometry g;
  g.size = { 3, 3, 3 };
  g.spacing = Eigen::Vector3d(1, 1, 4);
  LabelMap m(g, 300);
  m.at(1, 1, 1) = 7;
  m.at(0, 1, 1) = 301;
  const PaddedLabelImage shared(m);
  for (LabelValue v : { LabelValue(7), LabelValue(301) })
  {
    const TriangleMesh s = discreteFlyingEdges(shared, v);
    const MeshProperties p = computeMeshProperties(s);
    EXPECT_TRUE(p.closed) << v;
    EXPECT_EQ(s.triangles.size(), 8u) << v;
    EXPECT_NEAR(p.signedVolume, 4.0 / 6, 1e-9) << v;
  }
  EXPECT_TRUE(discreteFlyingEdges(shared, 9).empty()); // a value the map does not hold
  // Rows copied where they belong: on a 4 x 3 x 2 map the voxel's surface is centred on it.
  ImageGeometry h;
  h.size = { 4, 3, 2 };
  h.spacing = Eigen::Vector3d(1, 2, 4);
  h.origin = Eigen::Vector3d(10, 20, 30);
  LabelMap n(h, 0);
  n.at(2, 1, 0) = 7;
  n.at(0, 2, 1) = 5;
  const TriangleMesh s = discreteFlyingEdges(PaddedLabelImage(n), 7);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& q : s.points)
    centre += q / double(s.points.size());
  EXPECT_LT((centre - h.indexToWorld(Eigen::Vector3d(2, 1, 0))).norm(), 1e-9);
}

TEST(VoxelSurfaces, ABallOfVoxelsKeepsItsVolume)
{
  const LabelMap m = ballOfVoxels(Eigen::Vector3d(1, 1, 1), 9.5, 24);
  const double voxels = double(std::count(m.data.begin(), m.data.end(), LabelValue(5)));
  for (const TriangleMesh& s : { marchingCubes(m, 5), discreteFlyingEdges(m, 5), slicerChain(m, 5) })
  {
    const MeshProperties p = computeMeshProperties(s);
    EXPECT_TRUE(p.closed);
    EXPECT_NEAR(p.signedVolume, voxels, 0.05 * voxels); // the smoothing and the corners take a little
  }
}

TEST(FarFromPoints, NeverFarWhereAPointIsWithinTheRadius)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-20, 20);
  std::vector<Eigen::Vector3d> points(300);
  for (auto& p : points)
  {
    p = { u(rng), u(rng), 0.2 * u(rng) };
  }
  const double radius = 2.5;
  const FarFromPoints far(points, radius);
  int saidFar = 0;
  for (int q = 0; q < 20000; ++q)
  {
    const Eigen::Vector3d x(1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng));
    double nearest = 1e300;
    for (const auto& p : points)
    {
      nearest = std::min(nearest, (p - x).norm());
    }
    for (double r : { radius, 0.5 * radius })
    {
      if (far.far(x, r))
      {
        ++saidFar;
        ASSERT_GT(nearest, r) << x.transpose();
      }
    }
    EXPECT_FALSE(far.far(x, 2 * radius) && nearest <= 2 * radius); // beyond its radius: not known
  }
  EXPECT_GT(saidFar, 10000); // and it is useful: most of this space is far
  EXPECT_TRUE(FarFromPoints({}, radius).far(Eigen::Vector3d::Zero(), radius));
}

TEST(StrayPieces, ASpeckInTheBackgroundGoesTheSupportedPieceStays)
{
  const LabelMap m = ballOfVoxels(Eigen::Vector3d(1, 1, 1), 8, 40);
  const Eigen::Vector3d c = 0.5 * 39 * Eigen::Vector3d::Ones();
  TriangleMesh ball = gravida::testing::icosphere(8, 4), speck = gravida::testing::icosphere(1, 2);
  for (auto& p : ball.points)
  {
    p += c;
  }
  for (auto& p : speck.points)
  {
    p += c + Eigen::Vector3d(15, 0, 0);
  }
  TriangleMesh both = ball;
  const int offset = int(both.points.size());
  both.points.insert(both.points.end(), speck.points.begin(), speck.points.end());
  for (auto t : speck.triangles)
  {
    both.triangles.push_back({ t[0] + offset, t[1] + offset, t[2] + offset });
  }
  std::vector<std::string> warnings;
  const TriangleMesh kept = withoutStrayPieces(both, m, 5, 20, warnings);
  EXPECT_EQ(kept.points.size(), ball.points.size());
  EXPECT_NEAR(computeMeshProperties(kept).signedVolume, computeMeshProperties(ball).signedVolume, 1e-6);
  EXPECT_FALSE(warnings.empty());
}
