// The fat layer's tetrahedra (TetGen) against independent truth: on flat skin one brush
// application adds the kernel's integral alpha pi h^2 / 7, and the tetrahedra hold that volume
// within 1 %; on a closed skin (a sphere) they hold the volume between the two skins (the
// divergence theorem on the skins, not on the tetrahedra); the surfaces are kept node for node (no
// Steiner point on either: every boundary face of the tetrahedra is an input triangle); a skin
// without fat gives no layer; mismatched skins are refused.
#include "FatBrush.h"
#include "FatSupport.h"
#include "FatVolume.h"

#include "AnalyticMeshes.h"

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

using namespace gravida;
using gravida::testing::flatSkin;
using gravida::testing::icosphere;

namespace
{
// The faces used by one tetrahedron only (the boundary of the tetrahedral mesh), sorted nodes.
std::vector<std::array<int, 3>> boundaryFaces(const FatVolume& v)
{
  std::map<std::array<int, 3>, int> use;
  for (const auto& t : v.tetrahedra)
  {
    for (int k = 0; k < 4; ++k)
    {
      std::array<int, 3> f{ t[std::size_t((k + 1) % 4)], t[std::size_t((k + 2) % 4)],
        t[std::size_t((k + 3) % 4)] };
      std::sort(f.begin(), f.end());
      ++use[f];
    }
  }
  std::vector<std::array<int, 3>> faces;
  for (const auto& [f, n] : use)
  {
    if (n == 1)
    {
      faces.push_back(f);
    }
  }
  return faces;
}

// Edges of the tetrahedra's boundary faces that are not on exactly two of them (0: the layer's
// surface is a closed 2-manifold).
std::size_t edgesNotOnTwoFaces(const FatVolume& v)
{
  std::map<std::pair<int, int>, int> edgeUse;
  for (const auto& f : boundaryFaces(v))
  {
    for (int k = 0; k < 3; ++k)
    {
      const int a = f[std::size_t(k)], b = f[std::size_t((k + 1) % 3)];
      ++edgeUse[{ std::min(a, b), std::max(a, b) }];
    }
  }
  std::size_t notTwo = 0;
  for (const auto& [e, n] : edgeUse)
  {
    notTwo += n != 2;
  }
  return notTwo;
}

// The layer's surface triangles as the skins give them, in node numbers (sorted), without the
// degenerate ones.
std::set<std::array<int, 3>> skinFaces(const TriangleMesh& skin, const FatVolume& v)
{
  std::set<std::array<int, 3>> faces;
  for (const auto& t : skin.triangles)
  {
    for (const auto* map : { &v.innerNode, &v.outerNode })
    {
      std::array<int, 3> f{ (*map)[std::size_t(t[0])], (*map)[std::size_t(t[1])],
        (*map)[std::size_t(t[2])] };
      if (f[0] < 0 || f[1] < 0 || f[2] < 0)
      {
        continue;
      }
      std::sort(f.begin(), f.end());
      faces.insert(f);
    }
  }
  return faces;
}
} // namespace

TEST(FatVolume, OneApplicationOnFlatSkinHoldsTheKernelsIntegral)
{
  const double h = 30, alpha = 8;
  const TriangleMesh skin = flatSkin(50, 2);
  FatSculpture s(skin);
  s.apply({ 0, 0, 0 }, h, alpha);
  const FatVolume v = buildFatVolume(skin, s.sculpted());
  ASSERT_FALSE(v.empty());
  const double integral = alpha * M_PI * h * h / 7;
  EXPECT_NEAR(v.tetrahedraVolume, integral, 0.01 * integral);
  EXPECT_NEAR(volumeBetweenSkins(skin, s.sculpted()), integral, 0.01 * integral);
  EXPECT_NEAR(v.tetrahedraVolume, v.enclosedVolume, 1e-9 * integral);
  EXPECT_GT(v.minDihedralDegrees, 0.0);
  EXPECT_LT(v.minDihedralDegrees, 70.6); // the regular tetrahedron's is 70.53 deg
  EXPECT_GE(v.maxRadiusEdgeRatio, 0.6);
  std::printf("flat skin, h %.0f alpha %.0f: %zu tetrahedra, %zu Steiner points, %.1f mm^3 of "
              "%.1f; min dihedral %.2f deg, max radius-edge %.2f\n",
    h,
    alpha,
    v.tetrahedra.size(),
    v.steinerPoints,
    v.tetrahedraVolume,
    integral,
    v.minDihedralDegrees,
    v.maxRadiusEdgeRatio);
}

TEST(FatVolume, TheSkinsAreKeptNodeForNodeWithoutSteinerPoints)
{
  const TriangleMesh skin = flatSkin(40, 2);
  FatSculpture s(skin);
  s.apply(FatStroke{ { { -10, 0, 0 }, { 0, 0, 0 }, { 10, 5, 0 } }, 20, 6 });
  const FatVolume v = buildFatVolume(skin, s.sculpted());
  ASSERT_FALSE(v.empty());
  std::size_t innerNodes = 0, outerNodes = 0;
  for (std::size_t i = 0; i < skin.points.size(); ++i)
  {
    if (v.innerNode[i] >= 0)
    {
      ++innerNodes;
      EXPECT_EQ(v.points[std::size_t(v.innerNode[i])], skin.points[i]);
      if (v.outerNode[i] != v.innerNode[i])
      {
        ++outerNodes;
        EXPECT_EQ(v.points[std::size_t(v.outerNode[i])], s.sculpted().points[i]);
      }
    }
  }
  EXPECT_EQ(v.points.size(), innerNodes + outerNodes + v.steinerPoints);
  // Every boundary face of the tetrahedra is a triangle of one of the skins: nothing was split.
  const auto faces = boundaryFaces(v);
  const auto given = skinFaces(skin, v);
  EXPECT_EQ(faces.size(), given.size());
  for (const auto& f : faces)
  {
    EXPECT_TRUE(given.count(f)) << f[0] << " " << f[1] << " " << f[2];
    for (int k : f)
    {
      EXPECT_NE(v.surface[std::size_t(k)], 0) << "a Steiner point on the surface";
    }
  }
  for (const auto& t : v.tetrahedra)
  {
    const auto& p = v.points;
    EXPECT_GT((p[std::size_t(t[1])] - p[std::size_t(t[0])])
                .dot((p[std::size_t(t[2])] - p[std::size_t(t[0])])
                       .cross(p[std::size_t(t[3])] - p[std::size_t(t[0])])),
      0.0);
  }
}

TEST(FatVolume, OnAClosedSkinTheTetrahedraHoldTheVolumeBetweenTheSkins)
{
  const TriangleMesh skin = icosphere(100.0, 5);
  FatSculpture s(skin);
  s.apply(FatStroke{ { { 0, -100, 0 }, { 0, -95, 30 } }, 40, 10 });
  s.apply(FatStroke{ { { 100, 0, 0 } }, 25, 5 });
  const double between = volumeBetweenSkins(skin, s.sculpted());
  ASSERT_GT(between, 1000.0);
  const FatVolume v = buildFatVolume(skin, s.sculpted());
  EXPECT_NEAR(v.tetrahedraVolume, between, 0.01 * between);
}

TEST(FatVolume, NoFatGivesNoLayerAndMismatchedSkinsAreRefused)
{
  const TriangleMesh skin = flatSkin(20, 2);
  EXPECT_TRUE(buildFatVolume(skin, skin).empty());
  TriangleMesh other = skin;
  other.points.pop_back();
  EXPECT_THROW(buildFatVolume(skin, other), std::invalid_argument);
  other = skin;
  std::swap(other.triangles[0][0], other.triangles[0][1]);
  EXPECT_THROW(buildFatVolume(skin, other), std::invalid_argument);
  FatVolumeOptions bad;
  bad.radiusEdgeRatio = 0.5;
  EXPECT_THROW(buildFatVolume(skin, skin, bad), std::invalid_argument);
}

TEST(FatVolume, QualityMeasuresOfKnownTetrahedra)
{
  const double s = 1 / std::sqrt(2.0);
  const std::array<Eigen::Vector3d, 4> regular{ Eigen::Vector3d(1, 0, -s),
    Eigen::Vector3d(-1, 0, -s), Eigen::Vector3d(0, 1, s), Eigen::Vector3d(0, -1, s) };
  EXPECT_NEAR(tetrahedronMinDihedralDegrees(regular), std::acos(1.0 / 3) * 180 / M_PI, 1e-9);
  EXPECT_NEAR(tetrahedronRadiusEdgeRatio(regular), std::sqrt(6.0) / 4, 1e-12);
  // The corner of a cube: dihedral angles 90, 90, 90 and three of acos(1/sqrt(3)) = 54.7 deg;
  // circumradius sqrt(3)/2, shortest edge 1.
  const std::array<Eigen::Vector3d, 4> corner{ Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0),
    Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1) };
  EXPECT_NEAR(
    tetrahedronMinDihedralDegrees(corner), std::acos(1 / std::sqrt(3.0)) * 180 / M_PI, 1e-9);
  EXPECT_NEAR(tetrahedronRadiusEdgeRatio(corner), std::sqrt(3.0) / 2, 1e-12);
}

TEST(FatVolume, ASculptedSkinThatFoldsIsRefusedWithAReason)
{
  // A uniform 3 mm layer over a patch, one of its outer vertices dragged 5 mm sideways across
  // its neighbours: the outer sheet crosses itself (TetGen 1.5 would crash on it).
  const TriangleMesh skin = flatSkin(20, 2);
  TriangleMesh outer = skin;
  for (auto& p : outer.points)
  {
    if (p.head<2>().norm() < 12)
    {
      p.z() += 3;
    }
  }
  const std::size_t centre = 10 * 21 + 10;
  ASSERT_EQ(skin.points[centre], Eigen::Vector3d(0, 0, 0));
  outer.points[centre].x() += 5;
  try
  {
    buildFatVolume(skin, outer);
    FAIL() << "a folded skin was meshed";
  }
  catch (const FatVolumeError& e)
  {
    EXPECT_NE(std::string(e.what()).find("folds over itself"), std::string::npos) << e.what();
  }
}

TEST(FatVolume, ANoFatLineAcrossTheLayerLeavesABridgeNotAPinch)
{
  // A bump of fat 10 mm high on a sphere's front, and a no-fat line across its middle: a path of
  // the mesh's vertices and edges from below the bump to above it, near the plane x = 0, keeps no
  // fat. The triangles on both sides of the line's edges are thick, and sharing the line's points
  // between the sheets would put four triangles on those edges (two pockets touching along it).
  const TriangleMesh skin = icosphere(100.0, 5);
  TriangleMesh sculpted = skin;
  const Eigen::Vector3d centre(0, -100, 0);
  std::vector<std::set<int>> neighbours(skin.points.size());
  for (const auto& t : skin.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      neighbours[std::size_t(t[std::size_t(k)])].insert(t[std::size_t((k + 1) % 3)]);
      neighbours[std::size_t(t[std::size_t((k + 1) % 3)])].insert(t[std::size_t(k)]);
    }
  }
  auto nearest = [&](const Eigen::Vector3d& q)
  {
    int best = 0;
    for (std::size_t v = 0; v < skin.points.size(); ++v)
    {
      if ((skin.points[v] - q).norm() < (skin.points[std::size_t(best)] - q).norm())
      {
        best = int(v);
      }
    }
    return best;
  };
  std::vector<char> line(skin.points.size(), 0);
  const Eigen::Vector3d end = Eigen::Vector3d(0, -95, 50).normalized() * 100;
  for (int at = nearest(Eigen::Vector3d(0, -95, -50).normalized() * 100), steps = 0;
       steps < 100 && !line[std::size_t(at)]; ++steps)
  {
    line[std::size_t(at)] = 1;
    // The neighbour nearest the plane among those that come nearer the end.
    const double here = (skin.points[std::size_t(at)] - end).norm();
    int next = at;
    for (int n : neighbours[std::size_t(at)])
    {
      const Eigen::Vector3d& q = skin.points[std::size_t(n)];
      if ((q - end).norm() < here - 0.5 &&
          (next == at || std::abs(q.x()) < std::abs(skin.points[std::size_t(next)].x())))
      {
        next = n;
      }
    }
    at = next;
  }
  for (std::size_t v = 0; v < skin.points.size(); ++v)
  {
    const Eigen::Vector3d& p = skin.points[v];
    const double d = (p - centre).norm() / 40.0;
    const double t = d < 1 ? 10.0 * (1 - d * d) : 0.0;
    sculpted.points[v] = line[v] ? p : Eigen::Vector3d(p * (1 + t / 100.0));
  }
  auto thick = [&](int v) { return (sculpted.points[std::size_t(v)] - skin.points[std::size_t(v)]).norm() > 0.05; };
  std::map<std::pair<int, int>, int> pinchUse;
  for (const auto& t : skin.triangles)
  {
    if (!(thick(t[0]) || thick(t[1]) || thick(t[2])))
    {
      continue;
    }
    for (int k = 0; k < 3; ++k)
    {
      const int a = t[std::size_t(k)], b = t[std::size_t((k + 1) % 3)];
      if (!thick(a) && !thick(b))
      {
        ++pinchUse[{ std::min(a, b), std::max(a, b) }];
      }
    }
  }
  std::size_t pinchEdges = 0;
  for (const auto& [e, n] : pinchUse)
  {
    pinchEdges += n == 2;
  }
  ASSERT_GT(pinchEdges, 5u) << "the line should run inside the layer, one vertex wide ("
                            << std::count(line.begin(), line.end(), 1) << " line vertices, "
                            << pinchUse.size() << " thin edges in the layer)";

  const FatVolume v = buildFatVolume(skin, sculpted);
  ASSERT_FALSE(v.empty());
  EXPECT_GT(v.bridgedPoints, 5u);
  // The layer's surface is a closed 2-manifold: every edge of its boundary faces on exactly two.
  EXPECT_EQ(edgesNotOnTwoFaces(v), 0u);
  // Each line vertex inside the layer carries its bridge: 0.1 mm (BridgeThickness) out along the
  // sphere's normal; the line's vertices on the layer's rim stay shared.
  std::size_t bridged = 0;
  for (std::size_t i = 0; i < skin.points.size(); ++i)
  {
    if (!line[i] || v.innerNode[i] < 0 || v.outerNode[i] == v.innerNode[i])
    {
      continue;
    }
    ++bridged;
    const Eigen::Vector3d offset =
      v.points[std::size_t(v.outerNode[i])] - v.points[std::size_t(v.innerNode[i])];
    EXPECT_NEAR(offset.norm(), 0.1, 1e-3);
    EXPECT_GT(offset.normalized().dot(skin.points[i].normalized()), 0.99);
  }
  EXPECT_EQ(bridged, v.bridgedPoints);
  std::size_t rim = 0;
  for (std::size_t i = 0; i < skin.points.size(); ++i)
  {
    EXPECT_EQ(v.bridged[i] != 0, line[i] && v.innerNode[i] >= 0 && v.outerNode[i] != v.innerNode[i]);
    rim += line[i] && v.innerNode[i] >= 0 && v.outerNode[i] == v.innerNode[i];
  }
  EXPECT_GT(rim, 0u) << "where the line meets the layer's rim its points stay shared";
  // The bridge holds next to nothing: the tetrahedra hold the volume between the skins.
  const double between = volumeBetweenSkins(skin, sculpted);
  EXPECT_NEAR(v.tetrahedraVolume, between, 0.01 * between);
}

TEST(FatVolume, PocketsMeetingAcrossANoFatLineNeverPinch)
{
  // Flat skin, a no-fat line along x = 0, and on either side a short run of thick vertices next
  // to it, of random lengths and places: pockets that reach the line from both sides, sometimes
  // through a single vertex or over two rows only, where the ends of a thin edge may each still
  // count two border edges. Whatever the pockets, the layer's surface is a closed 2-manifold.
  const TriangleMesh skin = flatSkin(12, 2);
  std::mt19937 random(7);
  std::uniform_int_distribution<int> row(-4, 4), length(0, 3), column(1, 2);
  std::uniform_real_distribution<double> depth(1.0, 3.0);
  std::size_t bridged = 0;
  for (int trial = 0; trial < 60; ++trial)
  {
    TriangleMesh sculpted = skin;
    for (const int side : { -1, 1 })
    {
      const int y0 = row(random), y1 = y0 + length(random), columns = column(random);
      for (std::size_t v = 0; v < skin.points.size(); ++v)
      {
        const Eigen::Vector3d& p = skin.points[v];
        const int i = int(std::lround(p.x() / 2)), j = int(std::lround(p.y() / 2));
        if (i * side >= 1 && i * side <= columns && j >= y0 && j <= y1)
        {
          sculpted.points[v].z() = depth(random);
        }
      }
    }
    const FatVolume v = buildFatVolume(skin, sculpted);
    ASSERT_FALSE(v.empty()) << "trial " << trial;
    EXPECT_EQ(edgesNotOnTwoFaces(v), 0u) << "trial " << trial;
    EXPECT_NEAR(v.tetrahedraVolume, v.enclosedVolume, 1e-6 * v.enclosedVolume) << "trial " << trial;
    bridged += v.bridgedPoints;
  }
  EXPECT_GT(bridged, 0u);
}
