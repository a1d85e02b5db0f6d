// The fat brush against its formula (seed 000 eq. (1)-(2)): on flat skin the displacement is
// alpha * w(r) along the normal at every vertex (the brush's direction, the kernel-weighted mean of
// the normals under it, is the normal there), the centre moves by exactly alpha, nothing moves
// beyond the radius, and one application adds the kernel's integral alpha * pi * h^2 / 7; fat is
// never removed below the original skin; no-fat marks never move; the normals are the sculpted
// skin's between applications; a replay gives the same bits.
#include "FatBrush.h"
#include "AnalyticMeshes.h"
#include "FatSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace gravida;
using Vec = Eigen::Vector3d;
using gravida::testing::flatSkin;

namespace
{
/// The volume between a height field over the plane (the sculpted flat skin) and the plane: the
/// exact integral of the piecewise-linear surface.
double volumeOverPlane(const TriangleMesh& m)
{
  double v = 0;
  for (const auto& t : m.triangles)
  {
    const Vec a = m.points[std::size_t(t[0])], b = m.points[std::size_t(t[1])],
              c = m.points[std::size_t(t[2])];
    const double area = 0.5 * std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
    v += area * (a.z() + b.z() + c.z()) / 3.0;
  }
  return v;
}
} // namespace

TEST(FatBrush, KernelIsWendlandsC2)
{
  const double h = 20;
  EXPECT_DOUBLE_EQ(wendlandKernel(0, h), 1.0);
  EXPECT_DOUBLE_EQ(wendlandKernel(h, h), 0.0);
  EXPECT_DOUBLE_EQ(wendlandKernel(2 * h, h), 0.0);
  // (1 - 1/2)^4 (4 / 2 + 1) = 3/16
  EXPECT_DOUBLE_EQ(wendlandKernel(10, h), 3.0 / 16.0);
  // C2 at the rim: value and slope vanish.
  const double e = 1e-4;
  EXPECT_LT(wendlandKernel(h - e, h), 1e-12);
}

TEST(FatBrush, OneApplicationOnFlatSkinFollowsTheFormula)
{
  const TriangleMesh skin = flatSkin(60, 1.0);
  FatSculpture s(skin);
  const double h = 30, alpha = 5;
  const std::size_t moved = s.apply(Vec(0.2, -0.3, 3.0), h, alpha); // nearest vertex: the origin
  EXPECT_GT(moved, 2000u);
  const TriangleMesh& out = s.sculpted();
  ASSERT_EQ(out.points.size(), skin.points.size());
  ASSERT_EQ(out.triangles, skin.triangles);
  std::size_t outsideMoved = 0;
  double worst = 0;
  for (std::size_t i = 0; i < skin.points.size(); ++i)
  {
    const Vec& p0 = skin.points[i];
    const double r = p0.norm();
    const Vec expected = p0 + Vec(0, 0, alpha * wendlandKernel(r, h));
    worst = std::max(worst, (out.points[i] - expected).norm());
    outsideMoved += r >= h && out.points[i] != p0;
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_EQ(outsideMoved, 0u);
  // The centre (the origin is vertex n/2 of the middle row) moves by exactly alpha.
  const std::size_t centre = 60 * 121 + 60;
  ASSERT_EQ(skin.points[centre], Vec::Zero());
  EXPECT_DOUBLE_EQ(out.points[centre].z(), alpha);
  EXPECT_DOUBLE_EQ(s.thickness()[centre], alpha);
  // The kernel's integral: alpha * pi * h^2 / 7.
  const double exact = alpha * M_PI * h * h / 7.0;
  EXPECT_NEAR(volumeOverPlane(out), exact, 0.002 * exact);
}

TEST(FatBrush, NormalsAreTheSculptedSkinsBetweenApplications)
{
  FatSculpture s(flatSkin(50, 1.0));
  const double h = 25, alpha = 6;
  s.apply(Vec::Zero(), h, alpha);
  // On the slope, the normal of the height field z = alpha w(r): (-dz/dr, 0, 1) normalised, at
  // the vertex (10, 0).
  const std::size_t v = 50 * 101 + 60;
  ASSERT_EQ(s.original().points[v], Vec(10, 0, 0));
  const double r = 10, dr = 1e-6;
  const double slope = alpha * (wendlandKernel(r + dr, h) - wendlandKernel(r - dr, h)) / (2 * dr);
  const Vec analytic = Vec(-slope, 0, 1).normalized();
  const Vec n = s.normals()[v];
  EXPECT_GT(n.dot(analytic), std::cos(0.5 * M_PI / 180)) << n.transpose();
  // The second application, on the slope, moves each vertex by alpha w along the sculpted skin's
  // normal there (the normals smoothed over about an edge length: within 1 degree of the
  // analytic height field's), tilted outward, not straight up.
  const TriangleMesh first = s.sculpted();
  const Vec centre = first.points[v];
  s.apply(Vec(10, 0, 0), h, alpha);
  for (std::size_t i : { v, std::size_t(50 * 101 + 65), std::size_t(55 * 101 + 60) })
  {
    const Vec step = s.sculpted().points[i] - first.points[i];
    EXPECT_NEAR(step.norm(), alpha * wendlandKernel((first.points[i] - centre).norm(), h), 1e-12)
      << i;
    const Vec p0 = s.original().points[i];
    const double r0 = p0.head<2>().norm(), g = alpha *
      (wendlandKernel(r0 + dr, h) - wendlandKernel(r0 - dr, h)) / (2 * dr);
    const Vec slopeNormal = Vec(-g * p0.x() / r0, -g * p0.y() / r0, 1).normalized();
    EXPECT_GT(step.normalized().dot(slopeNormal), std::cos(1.0 * M_PI / 180)) << i;
    EXPECT_GT(step.x(), 0.1 * step.norm()) << i; // outward along the slope
  }
}

TEST(FatBrush, RemovingNeverGoesBelowTheOriginalSkin)
{
  const TriangleMesh skin = flatSkin(40, 1.0);
  FatSculpture s(skin);
  s.apply(Vec::Zero(), 20, 3);
  s.apply(Vec(5, 0, 0), 20, -8);
  const auto t = s.thickness();
  double lowest = 1e300;
  for (double x : t)
  {
    lowest = std::min(lowest, x);
  }
  EXPECT_GE(lowest, 0.0);
  // Removed wholly where the removal was deeper than the fat: back on the original skin.
  const std::size_t centre = 40 * 81 + 45;
  EXPECT_EQ(s.sculpted().points[centre], skin.points[centre]);
  // Removing from bare skin leaves it as it was.
  FatSculpture bare(skin);
  EXPECT_EQ(bare.apply(Vec::Zero(), 20, -4), 0u);
  EXPECT_EQ(bare.sculpted().points, skin.points);
}

TEST(FatBrush, NoFatPointsAndLinesNeverMove)
{
  const TriangleMesh skin = flatSkin(50, 1.0);
  FatSculpture s(skin);
  // A line along x through the brush's centre and a point on its slope.
  const std::size_t marked =
    s.markNoFat({ Vec(0.1, 12.2, 0) }, { { Vec(-30, 0, 0), Vec(0, 0, 0), Vec(30, 0, 0) } });
  EXPECT_EQ(marked, 61u + 1u); // one row of vertices from -30 to 30, and the point's vertex
  for (int k = 0; k < 5; ++k)
  {
    s.apply(Vec(0, 3.0 * k, 0), 25, 4);
  }
  std::size_t markedMoved = 0, near = 0;
  for (std::size_t i = 0; i < skin.points.size(); ++i)
  {
    if (s.noFat()[i])
    {
      markedMoved += s.sculpted().points[i] != skin.points[i];
    }
    else
    {
      near += std::abs(skin.points[i].y()) <= 1.0 && std::abs(skin.points[i].x()) < 20 &&
              s.sculpted().points[i].z() > 1.0;
    }
  }
  EXPECT_EQ(markedMoved, 0u);
  EXPECT_GT(near, 40u); // the rows beside the line carry fat: a pocket bound by the line
  // Marking sculpted skin brings it back to the original.
  FatSculpture later(skin);
  later.apply(Vec::Zero(), 20, 5);
  later.markNoFat({ Vec::Zero() }, {});
  EXPECT_EQ(later.sculpted().points[50 * 101 + 50], Vec::Zero());
}

TEST(FatBrush, OnASphereTheCentreMovesAlongItsNormalByTheDepth)
{
  const TriangleMesh ball = gravida::testing::icosphere(100, 5);
  FatSculpture s(ball);
  const Vec q = Vec(1, 2, 3).normalized() * 103;
  std::size_t c = 0;
  for (std::size_t i = 1; i < ball.points.size(); ++i)
  {
    if ((ball.points[i] - q).norm() < (ball.points[c] - q).norm())
    {
      c = i;
    }
  }
  const Vec n0 = s.normals()[c];
  EXPECT_GT(n0.dot(ball.points[c].normalized()), 0.9999);
  s.apply(q, 40, 7);
  // By exactly the depth, along the brush's direction: the centre's normal within 0.25 degree
  // (the icosphere's patch is nearly symmetric about it).
  const Vec step = s.sculpted().points[c] - ball.points[c];
  EXPECT_NEAR(step.norm(), 7, 1e-12);
  EXPECT_GT(step.normalized().dot(n0), std::cos(0.25 * M_PI / 180));
}

TEST(FatBrush, AReplayGivesTheSameBits)
{
  const TriangleMesh ball = gravida::testing::icosphere(80, 4);
  FatSculpture a(ball), b(ball);
  for (FatSculpture* s : { &a, &b })
  {
    s->markNoFat({}, { { Vec(0, 0, 80), Vec(80, 0, 0) } }, 3);
    for (int k = 0; k < 20; ++k)
    {
      s->apply(
        Vec(80 * std::cos(0.1 * k), 80 * std::sin(0.1 * k), 10.0 * k - 50), 25, k % 3 ? 3 : -2);
    }
  }
  ASSERT_EQ(a.sculpted().points.size(), b.sculpted().points.size());
  EXPECT_EQ(0,
    std::memcmp(a.sculpted().points.data(),
      b.sculpted().points.data(),
      sizeof(Vec) * a.sculpted().points.size()));
}

TEST(FatBrush, BadInputIsRefused)
{
  EXPECT_THROW(FatSculpture(TriangleMesh{}), std::invalid_argument);
  TriangleMesh broken = flatSkin(5, 1);
  broken.triangles.push_back({ 0, 1, 9999 });
  EXPECT_THROW(FatSculpture{ broken }, std::invalid_argument);
  TriangleMesh nan = flatSkin(5, 1);
  nan.points[3].x() = std::nan("");
  EXPECT_THROW(FatSculpture{ nan }, std::invalid_argument);
  FatSculpture s(flatSkin(5, 1));
  EXPECT_THROW(s.apply(Vec::Zero(), 0, 1), std::invalid_argument);
  EXPECT_THROW(s.apply(Vec::Zero(), -3, 1), std::invalid_argument);
  EXPECT_THROW(s.apply(Vec::Zero(), 3, std::nan("")), std::invalid_argument);
  EXPECT_THROW(s.markNoFat({ Vec(std::nan(""), 0, 0) }, {}), std::invalid_argument);
}
