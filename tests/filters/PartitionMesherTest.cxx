// The partition mesher against a partition known in closed form: a ball of radius 9 split by the
// plane x = 0.3 into two halves, with a small ball of radius 3 across the plane (triple lines
// where three regions and the background meet). The truth: every mesh closed, manifold and
// outward; volumes as the closed forms give them; and no vertex of one region inside another
// region's mesh, while the meshes of two regions share their vertices along the common surface.
#include "PartitionMesher.h"

#include "deformation/TriangleMeshDistance.h"
#include "reconstruction/MeshSelfIntersection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

using namespace gravida;

namespace
{
const Eigen::Vector3d SmallCentre(0.4, -0.7, 3.5);
constexpr double Big = 9, Small = 3, Plane = 0.3;

// Region 0 background, 1 the half ball x < 0.3, 2 the half ball x > 0.3, 3 the small ball; the
// margin is the distance to the nearest boundary of the region (1-Lipschitz).
PartitionNode truth(const Eigen::Vector3d& p)
{
  const double dSmall = (p - SmallCentre).norm() - Small;
  const double dBig = p.norm() - Big;
  const double dPlane = p.x() - Plane;
  PartitionNode n;
  if (dSmall < 0)
  {
    n.region = 3;
    n.margin = static_cast<float>(-dSmall);
  }
  else if (dBig < 0)
  {
    n.region = dPlane < 0 ? 1 : 2;
    n.margin = static_cast<float>(std::min({ -dBig, std::abs(dPlane), dSmall }));
  }
  else
  {
    n.region = 0;
    n.margin = static_cast<float>(std::min(dBig, std::max(dSmall, 0.0)));
  }
  return n;
}

PartitionMeshOptions options(double spacing)
{
  PartitionMeshOptions o;
  o.spacing = spacing;
  o.evaluatePoint = truth;
  o.evaluateBlock = [](const std::vector<Eigen::Vector3d>& points, std::vector<PartitionNode>& nodes)
  {
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      nodes[i] = truth(points[i]);
    }
  };
  // A block whose centre is farther from every boundary than its half-diagonal holds none.
  o.blockMayHoldSurface = [](const Eigen::Vector3d& c, double halfDiagonal)
  { return truth(c).margin <= halfDiagonal; };
  return o;
}

const Box3 Bounds{ Eigen::Vector3d(-14, -14, -14), Eigen::Vector3d(14, 14, 14) };

// Vertices of `a` farther than `tolerance` inside the closed mesh `b`.
std::size_t verticesInside(const TriangleMesh& a, const TriangleMesh& b, double tolerance)
{
  const TriangleMeshDistance distance(b);
  std::size_t n = 0;
  for (const auto& p : a.points)
  {
    n += distance.signedDistance(p) < -tolerance ? 1 : 0;
  }
  return n;
}

std::size_t sharedVertices(const TriangleMesh& a, const TriangleMesh& b)
{
  auto key = [](const Eigen::Vector3d& p) { return std::array<double, 3>{ p[0], p[1], p[2] }; };
  std::map<std::array<double, 3>, int> in;
  for (const auto& p : b.points)
  {
    in[key(p)] = 1;
  }
  std::size_t n = 0;
  for (const auto& p : a.points)
  {
    n += in.count(key(p));
  }
  return n;
}
} // namespace

TEST(PartitionMesher, MeshesEveryRegionClosedWithTheRightVolume)
{
  PartitionMeshReport report;
  const auto meshes = meshPartition(Bounds, { 1, 2, 3 }, options(0.5), &report);
  ASSERT_EQ(meshes.size(), 3u);
  const double pi = std::acos(-1.0);
  const double smallBall = 4.0 / 3.0 * pi * std::pow(Small, 3);
  const double bigBall = 4.0 / 3.0 * pi * std::pow(Big, 3);
  double total = 0;
  for (const auto& m : meshes)
  {
    const MeshProperties p = computeMeshProperties(m);
    EXPECT_TRUE(p.closed);
    EXPECT_EQ(p.boundaryEdges, 0u);
    EXPECT_EQ(p.nonManifoldEdges, 0u);
    EXPECT_EQ(p.nonManifoldVertices, 0u);
    EXPECT_EQ(p.inconsistentEdges, 0u);
    EXPECT_EQ(p.components, 1u);
    EXPECT_GT(p.signedVolume, 0); // outward
    total += p.signedVolume;
  }
  EXPECT_NEAR(computeMeshProperties(meshes[2]).signedVolume, smallBall, 0.02 * smallBall);
  // The triple lines lose a little (each region stops short of the others there): within 1 %.
  EXPECT_NEAR(total, bigBall, 0.01 * bigBall);
  EXPECT_GT(report.evaluatedBlocks, 0u);
  EXPECT_LT(report.evaluatedBlocks, report.blocks / 2); // a narrow band, not the whole box
}

TEST(PartitionMesher, RegionsShareTheirInterfacesAndNeverOverlap)
{
  const auto meshes = meshPartition(Bounds, { 1, 2, 3 }, options(0.5));
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
    {
      if (a != b)
      {
        EXPECT_EQ(verticesInside(meshes[a], meshes[b], 1e-9), 0u) << "region " << a + 1
                                                                    << " inside region " << b + 1;
      }
    }
  // The two halves meet on a disc of about pi (81 - 0.09) mm^2 (less the small ball's part):
  // hundreds of vertices there are vertices of both meshes, to the last bit.
  EXPECT_GT(sharedVertices(meshes[0], meshes[1]), 300u);
  EXPECT_GT(sharedVertices(meshes[0], meshes[2]), 100u);
  EXPECT_GT(sharedVertices(meshes[1], meshes[2]), 100u);
}

TEST(PartitionMesher, TheFloorCapsRegionsAndTheResultIsTheSameEveryRun)
{
  PartitionMeshOptions o = options(0.5);
  o.floor = [](const Eigen::Vector3d& p) { return p.x() - 6.0; }; // nothing beyond x = 6
  const auto blockMayHold = o.blockMayHoldSurface;
  o.blockMayHoldSurface = [blockMayHold](const Eigen::Vector3d& c, double r)
  { return blockMayHold(c, r) || std::abs(c.x() - 6.0) <= r; };
  const auto meshes = meshPartition(Bounds, { 2 }, o);
  ASSERT_EQ(meshes.size(), 1u);
  const MeshProperties p = computeMeshProperties(meshes[0]);
  EXPECT_TRUE(p.closed);
  EXPECT_EQ(p.inconsistentEdges, 0u);
  EXPECT_LE(p.boundsMax.x(), 6.0 + 1e-9);
  EXPECT_GT(p.boundsMax.x(), 6.0 - 1e-5); // values near zero are nudged by 1e-6 steps
  // Half ball between x = 0.3 and 6 without the small ball's part: positive and below the half
  // ball's volume.
  EXPECT_GT(p.signedVolume, 0);
  EXPECT_LT(p.signedVolume, 0.5 * 4.0 / 3.0 * std::acos(-1.0) * 729);
  const auto again = meshPartition(Bounds, { 2 }, o);
  ASSERT_EQ(again[0].points.size(), meshes[0].points.size());
  EXPECT_TRUE(std::equal(again[0].points.begin(), again[0].points.end(), meshes[0].points.begin()));
  EXPECT_EQ(again[0].triangles, meshes[0].triangles);
}

TEST(PartitionMesher, ARegionWithoutNodesHasAnEmptyMesh)
{
  const auto meshes = meshPartition(Bounds, { 7, 3 }, options(0.5));
  ASSERT_EQ(meshes.size(), 2u);
  EXPECT_TRUE(meshes[0].empty());
  EXPECT_FALSE(meshes[1].empty());
  EXPECT_THROW(meshPartition(Bounds, { 3 }, PartitionMeshOptions{}), std::invalid_argument);
}


// Voronoi cells of random seeds inside a ball: many lines and points where three or four regions
// meet, and ambiguous faces everywhere (the margin is the distance to the nearest bisector);
// ambiguous faces decided by the asymptotic decider (0.45 mm grid) and by rank (0.7 mm).
TEST(PartitionMesher, VoronoiCellsNeverOverlap)
{
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(-7, 7);
  std::vector<Eigen::Vector3d> seeds;
  while (seeds.size() < 12)
  {
    const Eigen::Vector3d p(u(random), u(random), u(random));
    if (p.norm() < 7)
    {
      seeds.push_back(p);
    }
  }
  auto voronoi = [&seeds](const Eigen::Vector3d& p)
  {
    double d1 = 1e300, d2 = 1e300;
    int nearest = 0;
    for (std::size_t s = 0; s < seeds.size(); ++s)
    {
      const double d = (p - seeds[s]).norm();
      if (d < d1)
      {
        d2 = d1;
        d1 = d;
        nearest = static_cast<int>(s);
      }
      else
      {
        d2 = std::min(d2, d);
      }
    }
    const double ball = p.norm() - 8;
    PartitionNode n;
    if (ball > 0)
    {
      n.region = 0;
      n.margin = static_cast<float>(ball);
    }
    else
    {
      n.region = static_cast<std::uint16_t>(nearest + 1);
      n.margin = static_cast<float>(std::min(0.5 * (d2 - d1), -ball));
    }
    return n;
  };
  std::vector<std::uint16_t> regions;
  for (std::uint16_t r = 1; r <= seeds.size(); ++r)
  {
    regions.push_back(r);
  }
  for (double spacing : { 0.45, 0.7 })
  {
    PartitionMeshOptions o;
    o.spacing = spacing;
    if (spacing > 0.5)
    {
      // Ambiguous faces decided by rank instead of the asymptotic decider: as disjoint.
      o.joinRank = { 0, 5, 3, 9, 1, 7, 11, 2, 4, 10, 6, 8, 12 };
    }
    o.evaluatePoint = voronoi;
    o.evaluateBlock = [&voronoi](const std::vector<Eigen::Vector3d>& points, std::vector<PartitionNode>& nodes)
    {
      for (std::size_t i = 0; i < points.size(); ++i)
      {
        nodes[i] = voronoi(points[i]);
      }
    };
    o.blockMayHoldSurface = [&voronoi](const Eigen::Vector3d& c, double r) { return voronoi(c).margin <= r; };
    const auto meshes = meshPartition(Box3{ Eigen::Vector3d(-9, -9, -9), Eigen::Vector3d(9, 9, 9) }, regions, o);
    double total = 0;
    for (std::size_t a = 0; a < meshes.size(); ++a)
    {
      const MeshProperties p = computeMeshProperties(meshes[a]);
      EXPECT_TRUE(p.closed) << "region " << a + 1;
      EXPECT_EQ(p.nonManifoldVertices, 0u) << "region " << a + 1;
      EXPECT_EQ(p.inconsistentEdges, 0u) << "region " << a + 1;
      // Where a cell's corners of one region are cut off by several loops of crossings, coning
      // them all from the cell's apex made two vertices at one place (CGAL counts the triangles
      // there as intersecting: 297 pairs over both spacings before each loop got its own apex).
      const SelfIntersectionReport self = selfIntersections(meshes[a]);
      EXPECT_TRUE(self.checked) << "region " << a + 1;
      EXPECT_EQ(self.pairs, 0u) << "region " << a + 1 << " at spacing " << spacing << ", " << self.touching
                                << " pairs touching";
      total += p.signedVolume;
      for (std::size_t b = 0; b < meshes.size(); ++b)
      {
        if (a != b)
        {
          EXPECT_EQ(verticesInside(meshes[a], meshes[b], 1e-9), 0u)
            << "region " << a + 1 << " inside region " << b + 1 << " at spacing " << spacing;
        }
      }
    }
    // The cells fill the ball but for slivers along the lines where three of them meet.
    const double ball = 4.0 / 3.0 * std::acos(-1.0) * 512;
    EXPECT_NEAR(total, ball, 0.03 * ball) << "spacing " << spacing;
  }
}

// A partition built so that in every cell one region's part of the cell's faces is a band with
// a hole on either side, each hole held by two other regions (meeting at a point of each side
// face, with a little void between them and the band there): region 1 holds the nodes with
// i + j odd (two opposite vertical edges of every cell, joined through the horizontal faces by
// its rank), regions 2 and 3 the others, alternating along z. Coned from one apex per cell,
// region 1 pinched to a point in every cell (two vertices at one place, touching triangles);
// with an apex per hole none of the three meshes touches or crosses itself, and none lies inside
// another.
TEST(PartitionMesher, ABandBetweenTwoFilledHolesDoesNotPinch)
{
  auto band = [](const Eigen::Vector3d& p)
  {
    const long i = std::lround(p.x()), j = std::lround(p.y()), k = std::lround(p.z());
    PartitionNode n;
    n.margin = 0.5f;
    if (p.norm() > 6)
    {
      n.region = 0;
    }
    else if ((i + j) % 2 != 0)
    {
      n.region = 1;
    }
    else
    {
      n.region = k % 2 == 0 ? 2 : 3;
    }
    return n;
  };
  PartitionMeshOptions o;
  o.spacing = 1.0;
  o.joinRank = { 0, 3, 1, 2 };
  o.evaluatePoint = band;
  o.evaluateBlock = [&band](const std::vector<Eigen::Vector3d>& points, std::vector<PartitionNode>& nodes)
  {
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      nodes[i] = band(points[i]);
    }
  };
  o.blockMayHoldSurface = [](const Eigen::Vector3d&, double) { return true; };
  const auto meshes = meshPartition(Box3{ Eigen::Vector3d(-8, -8, -8), Eigen::Vector3d(8, 8, 8) }, { 1, 2, 3 }, o);
  ASSERT_EQ(meshes.size(), 3u);
  for (std::size_t a = 0; a < meshes.size(); ++a)
  {
    ASSERT_FALSE(meshes[a].triangles.empty()) << "region " << a + 1;
    const MeshProperties p = computeMeshProperties(meshes[a]);
    EXPECT_TRUE(p.closed) << "region " << a + 1;
    EXPECT_EQ(p.nonManifoldVertices, 0u) << "region " << a + 1;
    const SelfIntersectionReport self = selfIntersections(meshes[a]);
    EXPECT_TRUE(self.checked) << "region " << a + 1;
    EXPECT_EQ(self.pairs, 0u) << "region " << a + 1 << ", " << self.touching << " pairs touching";
    for (std::size_t b = 0; b < meshes.size(); ++b)
    {
      if (a != b)
      {
        EXPECT_EQ(verticesInside(meshes[a], meshes[b], 1e-9), 0u) << "region " << a + 1 << " inside region " << b + 1;
      }
    }
  }
}

// removeSmallPieces on labellings whose pieces are known by construction.
namespace
{
struct Labelling
{
  std::array<int, 3> size;
  std::vector<std::uint16_t> labels;
  explicit Labelling(int n, std::uint16_t fill = 0)
    : size{ { n, n, n } }
    , labels(static_cast<std::size_t>(n) * n * n, fill)
  {
  }
  std::uint16_t& at(int i, int j, int k) { return labels[i + size[0] * (j + size[1] * k)]; }
  std::size_t count(std::uint16_t l) const { return std::count(labels.begin(), labels.end(), l); }
};
} // namespace

TEST(PartitionMesher, SmallPiecesTakeTheLabelAroundThem)
{
  Labelling g(20);
  for (int k = 0; k < 2; ++k) // a 2 x 2 x 2 cube: 8 nodes
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i)
        g.at(3 + i, 3 + j, 3 + k) = 1;
  for (int k = 0; k < 4; ++k) // a 4 x 4 x 4 cube: 64 nodes
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i)
        g.at(10 + i, 10 + j, 3 + k) = 2;
  for (int s = 0; s < 12; ++s) // 12 nodes along a body diagonal: one piece of 26-neighbours
    g.at(3 + s, 3 + s, 5 + s) = 3;
  const auto [pieces, nodes] = removeSmallPieces(g.size, g.labels, 10);
  EXPECT_EQ(pieces, 1u);
  EXPECT_EQ(nodes, 8u);
  EXPECT_EQ(g.count(1), 0u);
  EXPECT_EQ(g.count(2), 64u);
  EXPECT_EQ(g.count(3), 12u);
  EXPECT_EQ(g.count(0), 8000u - 64u - 12u);
  // Nothing left below 10 nodes: a second pass changes nothing.
  EXPECT_EQ(removeSmallPieces(g.size, g.labels, 10).first, 0u);
  EXPECT_THROW(removeSmallPieces({ { 3, 3, 3 } }, g.labels, 10), std::invalid_argument);
}

TEST(PartitionMesher, APieceWhereRegionsMeetGoesToItsMainNeighbour)
{
  // Region 0 for x < 5, region 2 for x >= 5; a splinter of three nodes of region 5 along x from
  // x = 5: its first node touches the 9 nodes of region 0 at x = 4, and the three touch
  // 3 x 26 - 4 (adjacencies within the splinter) - 9 = 65 nodes of region 2.
  Labelling g(10);
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 5; i < 10; ++i)
        g.at(i, j, k) = 2;
  for (int i = 5; i < 8; ++i)
    g.at(i, 5, 5) = 5;
  // A void of two nodes (the background, 7) inside region 2 belongs to region 2 too.
  g.at(7, 2, 2) = g.at(7, 2, 3) = 7;
  const auto [pieces, nodes] = removeSmallPieces(g.size, g.labels, 4);
  EXPECT_EQ(pieces, 2u);
  EXPECT_EQ(nodes, 5u);
  EXPECT_EQ(g.count(2), 500u);
  EXPECT_EQ(g.count(0), 500u);
}

// The mesher with a spurious bubble of a fourth region (a ball of radius 0.6 mm about a node of
// the 0.5 mm grid: that node and its six neighbours) inside region 1: without the clean-up it has a mesh and region 1 a
// cavity; with it, the bubble is region 1's, which is one closed piece of the half ball's volume.
TEST(PartitionMesher, SmallPiecesAreRemovedBeforeContouring)
{
  const Eigen::Vector3d bubble(-4.0, 1.0, -2.0);
  auto withBubble = [bubble](const Eigen::Vector3d& p)
  {
    const double d = (p - bubble).norm() - 0.6;
    if (d < 0)
    {
      return PartitionNode{ 4, static_cast<float>(-d) };
    }
    PartitionNode n = truth(p);
    if (n.region == 1)
    {
      n.margin = std::min(n.margin, static_cast<float>(d));
    }
    return n;
  };
  PartitionMeshOptions o = options(0.5);
  o.evaluatePoint = withBubble;
  o.evaluateBlock = [withBubble](const std::vector<Eigen::Vector3d>& points, std::vector<PartitionNode>& nodes)
  {
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      nodes[i] = withBubble(points[i]);
    }
  };
  o.blockMayHoldSurface = [withBubble](const Eigen::Vector3d& c, double halfDiagonal)
  { return withBubble(c).margin <= halfDiagonal; };
  const auto before = meshPartition(Bounds, { 1, 2, 3, 4 }, o);
  EXPECT_FALSE(before[3].empty());
  EXPECT_EQ(computeMeshProperties(before[0]).components, 2u); // the half ball and its cavity
  o.minPieceNodes = 8;
  PartitionMeshReport report;
  const auto after = meshPartition(Bounds, { 1, 2, 3, 4 }, o, &report);
  EXPECT_TRUE(after[3].empty());
  EXPECT_EQ(report.removedPieces, 1u);
  EXPECT_EQ(report.removedNodes, 7u);
  const MeshProperties p = computeMeshProperties(after[0]);
  EXPECT_TRUE(p.closed);
  EXPECT_EQ(p.components, 1u);
  // The same as without the bubble, node for node.
  const auto clean = meshPartition(Bounds, { 1 }, options(0.5));
  EXPECT_NEAR(p.signedVolume, computeMeshProperties(clean[0]).signedVolume, 1e-9);
}
