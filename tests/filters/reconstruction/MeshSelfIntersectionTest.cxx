// selfIntersections against meshes whose crossings are known by construction.
#include "MeshSelfIntersection.h"

#include <gtest/gtest.h>

using namespace gravida;

namespace
{
// A closed, outward tetrahedron with its apex at `a` over the base triangle b, c, d.
void addTetrahedron(TriangleMesh& m, const Eigen::Vector3d& shift)
{
  const int o = static_cast<int>(m.points.size());
  m.points.push_back(shift + Eigen::Vector3d(0, 0, 0));
  m.points.push_back(shift + Eigen::Vector3d(1, 0, 0));
  m.points.push_back(shift + Eigen::Vector3d(0, 1, 0));
  m.points.push_back(shift + Eigen::Vector3d(0, 0, 1));
  m.triangles.push_back({ o + 0, o + 2, o + 1 });
  m.triangles.push_back({ o + 0, o + 1, o + 3 });
  m.triangles.push_back({ o + 0, o + 3, o + 2 });
  m.triangles.push_back({ o + 1, o + 2, o + 3 });
}
} // namespace

TEST(MeshSelfIntersection, TouchingAlongEdgesIsNoCrossingAndInterpenetrationIs)
{
  TriangleMesh one;
  addTetrahedron(one, Eigen::Vector3d::Zero());
  SelfIntersectionReport r = selfIntersections(one);
  EXPECT_TRUE(r.checked);
  EXPECT_EQ(r.pairs, 0u);
  // Two apart: no crossing.
  TriangleMesh apart = one;
  addTetrahedron(apart, Eigen::Vector3d(5, 0, 0));
  r = selfIntersections(apart);
  EXPECT_TRUE(r.checked);
  EXPECT_EQ(r.pairs, 0u);
  // The second moved into the first by a fifth along each axis: its corner at (0.2, 0.2, 0.2)
  // lies inside the first, so its three faces there cross the first's slanted face.
  TriangleMesh crossing = one;
  addTetrahedron(crossing, Eigen::Vector3d(0.2, 0.2, 0.2));
  r = selfIntersections(crossing);
  EXPECT_TRUE(r.checked);
  EXPECT_GE(r.pairs, 3u);
}
