// The fat layer under gravity against closed-form mechanics and the expectations: a
// uniform slab on a horizontal skin compresses by rho g t^2 / (2 M) (M the confined modulus
// E (1 - nu) / ((1 + nu)(1 - 2 nu))); on a vertical skin facing forward, a pocket bounded by a
// no-fat loop sags: its centroid moves down under standing gravity (-z) and backwards under supine
// gravity (+y), it stays inside its loop, and the marked vertices do not move at all.
#include "FatBrush.h"
#include "FatSettling.h"
#include "FatSupport.h"
#include "FatVolume.h"

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <cmath>

using namespace gravida;
using gravida::testing::flatSkin;

TEST(FatSettling, AUniformSlabCompressesAsTheConfinedColumn)
{
  const double t = 10;
  const TriangleMesh skin = flatSkin(100, 5);
  TriangleMesh outer = skin;
  for (auto& p : outer.points)
  {
    p.z() += t;
  }
  const FatVolume layer = buildFatVolume(skin, outer);
  ASSERT_FALSE(layer.empty());
  // The skin's border crosses the slab: walls close it, facing out (the enclosed volume is the
  // slab's, 200 x 200 x 10 mm).
  EXPECT_NEAR(layer.enclosedVolume, 200.0 * 200 * t, 1e-6 * 200 * 200 * t);
  EXPECT_NEAR(layer.tetrahedraVolume, 200.0 * 200 * t, 1e-6 * 200 * 200 * t);
  FatSettleOptions o;
  o.gravity = { 0, 0, -9810 };
  const FatSettleResult r = settleFatLayer(layer, {}, o);
  EXPECT_TRUE(r.settle.converged) << r.settle.forceResidual;
  const double E = o.material.youngModulus, nu = o.material.poissonRatio;
  const double M = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu));
  const double expected = o.density * 9810 * t * t / (2 * M);
  double sum = 0;
  int count = 0;
  for (std::size_t v = 0; v < skin.points.size(); ++v)
  {
    if (skin.points[v].head<2>().norm() < 30)
    {
      const auto n = std::size_t(layer.outerNode[v]);
      sum += layer.points[n].z() - r.points[n].z();
      ++count;
    }
  }
  ASSERT_GT(count, 50);
  std::printf("slab %.0f mm: top moves %.4f mm down, confined column %.4f mm\n",
    t,
    sum / count,
    expected);
  EXPECT_NEAR(sum / count, expected, 0.05 * expected);
  EXPECT_EQ(r.invertedTetrahedra, 0u);
}

namespace
{
struct Pocket
{
  TriangleMesh skin;
  FatSculpture sculpture;
  FatVolume layer;
  explicit Pocket(TriangleMesh s)
    : skin(std::move(s))
    , sculpture(skin)
  {
  }
};

// Flat skin in the plane y = 0 facing anterior (-y in LPS), a pocket brushed at the origin and a
// square no-fat loop of half side 25 mm around it.
std::unique_ptr<Pocket> verticalPocket()
{
  TriangleMesh skin = flatSkin(60, 2);
  for (auto& p : skin.points)
  {
    p = Eigen::Vector3d(p.x(), -p.z(), p.y()); // (x, y, 0) -> (x, 0, y): normal +z -> -y
  }
  auto pocket = std::make_unique<Pocket>(skin);
  const double a = 25;
  pocket->sculpture.markNoFat(
    {}, { { { -a, 0, -a }, { a, 0, -a }, { a, 0, a }, { -a, 0, a }, { -a, 0, -a } } });
  pocket->sculpture.apply(FatStroke{ { { 0, 0, 5 }, { 0, 0, -5 } }, 30, 12 });
  pocket->layer = buildFatVolume(pocket->skin, pocket->sculpture.sculpted());
  return pocket;
}
} // namespace

TEST(FatSettling, APocketSagsDownStandingAndBackLyingAndStaysInItsLoop)
{
  const auto pocket = verticalPocket();
  const FatVolume& layer = pocket->layer;
  ASSERT_FALSE(layer.empty());
  const auto& noFat = pocket->sculpture.noFat();
  for (Posture posture : { Posture::Standing, Posture::Supine })
  {
    FatSettleOptions o;
    o.gravity = gravityInPosture(posture);
    const FatSettleResult r = settleFatLayer(layer, noFat, o);
    EXPECT_TRUE(r.settle.converged) << toString(posture) << " " << r.settle.forceResidual;
    std::printf("%s: pocket centroid moves (%.3f, %.3f, %.3f) mm, largest motion %.3f mm, "
                "%zu tetrahedra, %d steps, %ld CG iterations\n",
      toString(posture),
      r.centroidShift.x(),
      r.centroidShift.y(),
      r.centroidShift.z(),
      r.maxDisplacement,
      layer.tetrahedra.size(),
      r.settle.steps,
      r.settle.cgIterations);
    if (posture == Posture::Standing)
    {
      EXPECT_LT(r.centroidShift.z(), -0.1);
      EXPECT_LT(std::abs(r.centroidShift.y()), std::abs(r.centroidShift.z()));
    }
    else
    {
      EXPECT_GT(r.centroidShift.y(), 0.01);
      EXPECT_LT(std::abs(r.centroidShift.z()), r.centroidShift.y());
    }
    EXPECT_LT(std::abs(r.centroidShift.x()), 1e-3);
    // The marks hold, and what lay inside the loop stays inside it.
    for (std::size_t v = 0; v < noFat.size(); ++v)
    {
      if (noFat[v] && layer.outerNode[v] >= 0)
      {
        const auto n = std::size_t(layer.outerNode[v]);
        EXPECT_EQ(r.points[n], layer.points[n]);
      }
    }
    for (std::size_t n = 0; n < layer.points.size(); ++n)
    {
      const Eigen::Vector3d& p = layer.points[n];
      if (std::abs(p.x()) < 25 && std::abs(p.z()) < 25)
      {
        EXPECT_LT(std::abs(r.points[n].x()), 25.0);
        EXPECT_LT(std::abs(r.points[n].z()), 25.0);
      }
    }
    EXPECT_EQ(r.invertedTetrahedra, 0u);
  }
}

TEST(FatSettling, BadInputIsRefused)
{
  EXPECT_THROW(settleFatLayer(FatVolume{}, {}), std::invalid_argument);
  const auto pocket = verticalPocket();
  FatSettleOptions o;
  o.material.poissonRatio = 0.5;
  EXPECT_THROW(settleFatLayer(pocket->layer, {}, o), std::invalid_argument);
  o = {};
  o.density = -1;
  EXPECT_THROW(settleFatLayer(pocket->layer, {}, o), std::invalid_argument);
  EXPECT_THROW(settleFatLayer(pocket->layer, { 1, 0 }), std::invalid_argument);
}
