// The model's mesh checks against balls whose overlaps are known in closed form.
#include "MeshChecks.h"

#include "AnalyticMeshes.h"
#include "TriangleMeshDistance.h"

#include <gtest/gtest.h>

using namespace gravida;
using gravida::testing::sphereAt;

namespace
{
WrongSide wrongSide(const TriangleMesh& a, const TriangleMesh& b, bool mustBeInside, double tolerance = 1e-6)
{
  const TriangleMeshDistance d(b);
  return pointsOnWrongSide(a.points, d, computeMeshProperties(b), mustBeInside, tolerance);
}
} // namespace

TEST(MeshChecks, ABallReachingIntoAnotherHasItsCapInsideIt)
{
  // Ball A (r 4 at x = 12) reaches into ball B (r 10 at 0): the cap of A within 10 mm of the origin,
  // at most 2 mm deep (A's point (8, 0, 0)). B's facets lie inside the true sphere by at most
  // their sagitta, so the count lies between the vertices of A closer to the origin than 10 - s
  // and those closer than 10.
  const TriangleMesh b = sphereAt({ 0, 0, 0 }, 10, 5), a = sphereAt({ 12, 0, 0 }, 4, 4);
  double sagitta = 0;
  for (const auto& t : b.triangles)
  {
    const Eigen::Vector3d c = (b.points[t[0]] + b.points[t[1]] + b.points[t[2]]) / 3;
    sagitta = std::max(sagitta, 10 - c.norm());
  }
  std::size_t surely = 0, maybe = 0;
  for (const auto& p : a.points)
  {
    surely += p.norm() < 10 - sagitta;
    maybe += p.norm() < 10;
  }
  const WrongSide w = wrongSide(a, b, false);
  EXPECT_GE(w.vertices, surely);
  EXPECT_LE(w.vertices, maybe);
  EXPECT_GT(surely, 10u);
  EXPECT_NEAR(w.deepest, 2.0, sagitta + 1e-9);
  EXPECT_NEAR((w.where - Eigen::Vector3d(8, 0, 0)).norm(), 0, 1e-9);
  // None of B's vertices is inside A beyond A's cap: those within 4 mm of (12, 0, 0).
  std::size_t bInA = 0;
  for (const auto& p : b.points)
  {
    bInA += (p - Eigen::Vector3d(12, 0, 0)).norm() < 4;
  }
  EXPECT_LE(wrongSide(b, a, false).vertices, bInA);
  // Apart by 1 mm: nothing inside.
  EXPECT_EQ(wrongSide(sphereAt({ 15, 0, 0 }, 4, 4), b, false).vertices, 0u);
}

TEST(MeshChecks, InsideTheBodyAndOnItsSurface)
{
  const TriangleMesh body = sphereAt({ 0, 0, 0 }, 10, 5);
  // A small ball deep inside: no vertex outside; the body's own vertices lie on it (tolerance).
  EXPECT_EQ(wrongSide(sphereAt({ 1, 2, 3 }, 3, 3), body, true).vertices, 0u);
  EXPECT_EQ(wrongSide(body, body, true).vertices, 0u);
  EXPECT_EQ(wrongSide(body, body, false).vertices, 0u);
  // A ball sticking out 2 mm at +z: the vertices beyond the facets, as deep as 2 mm (less the sagitta).
  const TriangleMesh out = sphereAt({ 0, 0, 7 }, 5, 4);
  const WrongSide w = wrongSide(out, body, true);
  std::size_t beyond = 0;
  for (const auto& p : out.points)
  {
    beyond += p.norm() > 10;
  }
  EXPECT_GE(w.vertices, beyond);
  EXPECT_NEAR(w.deepest, 2.0, 0.05);
  EXPECT_NEAR(w.where.z(), 12.0, 1e-9);
}

TEST(MeshChecks, TheVoxelisedSideTestGivesTheSameAnswersWithFewerQueries)
{
  // A cloud of points around a ball (inside, outside, near its surface, beyond its box): the
  // voxelised test counts the same points on each wrong side, as deep, as the query of every point.
  const TriangleMesh b = sphereAt({ 1, 2, 3 }, 10, 4);
  std::vector<Eigen::Vector3d> points;
  for (int i = -15; i <= 15; ++i)
    for (int j = -15; j <= 15; ++j)
      for (int k = -15; k <= 15; ++k)
        points.push_back(Eigen::Vector3d(1 + 1.37 * i, 2 + 1.41 * j, 3 + 1.29 * k));
  const TriangleMeshDistance d(b);
  const MeshProperties box = computeMeshProperties(b);
  for (const double tolerance : { 1e-3, 0.5 })
  {
    const MeshSideTest side(b, tolerance, 20000); // a coarse grid: about 1.3 mm voxels
    for (const bool mustBeInside : { false, true })
    {
      const std::size_t before = side.queries();
      const WrongSide exact = pointsOnWrongSide(points, d, box, mustBeInside, tolerance);
      const WrongSide fast = side.wrongSide(points, mustBeInside);
      EXPECT_EQ(fast.vertices, exact.vertices) << tolerance << " " << mustBeInside;
      EXPECT_NEAR(fast.deepest, exact.deepest, 1e-9);
      EXPECT_GT(exact.vertices, 1000u);
      if (!mustBeInside)
      {
        // The points outside the ball (nine in ten) are answered by the grid; those inside are
        // queried for their depth, and those near the surface.
        EXPECT_LT(side.queries() - before, points.size() / 4);
      }
    }
  }
}

TEST(MeshChecks, SharedVerticesAreNotQueriedAndTheBoxBoundsTheRest)
{
  const TriangleMesh b = sphereAt({ 0, 0, 0 }, 10, 3);
  std::vector<Eigen::Vector3d> points = b.points;           // on b: all dropped
  points.push_back({ 1, 1, 1 });                            // inside the box: kept
  points.push_back({ 30, 0, 0 });                           // outside the box: dropped
  points.push_back(b.points[0] + Eigen::Vector3d(1e-9, 0, 0)); // not bit for bit: kept
  const auto q = pointsToQuery(points, computeMeshProperties(b), 1e-3, sortedVertexKeys(b));
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(q[0], Eigen::Vector3d(1, 1, 1));
}

TEST(MeshChecks, ClosedManifoldAndCrossingMeshes)
{
  const TriangleMesh ball = sphereAt({ 0, 0, 0 }, 10, 3);
  EXPECT_TRUE(checkMesh(ball).passed());
  TriangleMesh open = ball;
  open.triangles.pop_back();
  const MeshCheckFigures o = checkMesh(open);
  EXPECT_FALSE(o.passed());
  EXPECT_EQ(o.properties.boundaryEdges, 3u);
  // Two balls 10 mm apart with radius 10 in one mesh: their surfaces cross along a circle.
  TriangleMesh two = ball;
  const TriangleMesh other = sphereAt({ 10, 0, 0 }, 10, 3);
  const int n = int(two.points.size());
  two.points.insert(two.points.end(), other.points.begin(), other.points.end());
  for (auto t : other.triangles)
  {
    two.triangles.push_back({ t[0] + n, t[1] + n, t[2] + n });
  }
  const MeshCheckFigures c = checkMesh(two);
  EXPECT_TRUE(c.self.checked);
  EXPECT_GT(c.self.pairs, 10u);
  EXPECT_FALSE(c.passed());
  EXPECT_NEAR(c.self.firstCrossing.x(), 5.0, 1.0); // on the circle x = 5
}
