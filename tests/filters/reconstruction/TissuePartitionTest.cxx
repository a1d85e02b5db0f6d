// The partition stage (docs/reconstruction.md, step 5): at every point the tissue whose MLS
// function is lowest, with the label map's bound. Against nested spheres at 1 x 1 x 4 mm, whose
// regions are known exactly.
#include "TissuePartition.h"

#include "LabelMapFixtures.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <set>
#include <vector>

using namespace gravida;
using namespace gravida::testing;

namespace
{
constexpr double InnerRadius = NestedInnerRadius, OuterRadius = NestedOuterRadius;

struct Fixture : NestedSphereSamples
{
  TissuePartition partition(bool bounded) const
  {
    return TissuePartition(labels, samples, o.support, surfaceReach(labels, o), o.fit == MlsFit::Sphere, 0.0, bounded,
      boundReachPerAxis(o, labels.geometry));
  }
  // Only label 1, sampled on a sphere of this radius with radial normals (samples that disagree
  // with the label map, whose label 1 is the ball of radius 8).
  void onlySphereSamples(double radius)
  {
    samples.clear();
    samples.emplace_back();
    samples[0].label = 1;
    for (const auto& u : gravida::testing::fibonacciSphere(6000))
    {
      samples[0].points.push_back(radius * u);
      samples[0].normals.push_back(u);
    }
    samples[0].index = std::make_unique<PointCloudIndex>(samples[0].points);
  }
  // The region index of a label (the background: the number of tissues).
  std::uint16_t regionOf(LabelValue v) const
  {
    for (std::size_t t = 0; t < samples.size(); ++t)
    {
      if (samples[t].label == v)
      {
        return static_cast<std::uint16_t>(t);
      }
    }
    return static_cast<std::uint16_t>(samples.size());
  }
  // The labels of the 8 voxel centres around q.
  std::set<LabelValue> cellLabels(const Eigen::Vector3d& q) const
  {
    const Eigen::Vector3d ijk = labels.geometry.worldToIndex(q);
    std::set<LabelValue> found;
    for (int c = 0; c < 8; ++c)
    {
      int idx[3];
      bool inside = true;
      for (int d = 0; d < 3; ++d)
      {
        idx[d] = static_cast<int>(std::floor(ijk[d])) + ((c >> d) & 1);
        inside = inside && idx[d] >= 0 && idx[d] < labels.geometry.size[d];
      }
      found.insert(inside ? labels.at(idx[0], idx[1], idx[2]) : LabelValue(0));
    }
    return found;
  }
};

std::vector<Eigen::Vector3d> randomPoints(std::size_t n, double extent)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-extent, extent);
  std::vector<Eigen::Vector3d> q;
  for (std::size_t i = 0; i < n; ++i)
  {
    q.emplace_back(u(rng), u(rng), u(rng));
  }
  return q;
}
} // namespace

TEST(TissuePartition, AwayFromTheSurfacesEveryPointBelongsToItsSphere)
{
  const Fixture f;
  ASSERT_EQ(f.samples.size(), 2u);
  for (bool bounded : { false, true })
  {
    const TissuePartition p = f.partition(bounded);
    std::size_t checked = 0, wrong = 0;
    for (const auto& q : randomPoints(20000, OuterRadius + 6))
    {
      // The filtered samples lie within 1.5 mm of the spheres on this map (TissueSampling's
      // test); 2 mm off them the answer is the sphere's.
      const double r = q.norm();
      if (std::abs(r - InnerRadius) < 2 || std::abs(r - OuterRadius) < 2)
      {
        continue;
      }
      const LabelValue truth = r < InnerRadius ? 1 : r < OuterRadius ? 2 : 0;
      const PartitionNode node = p.nodeAt(q);
      wrong += node.region != f.regionOf(truth);
      EXPECT_GT(node.margin, 0.0f);
      ++checked;
    }
    EXPECT_GT(checked, 10000u);
    EXPECT_EQ(wrong, 0u) << (bounded ? "bounded" : "unbounded");
  }
}

TEST(TissuePartition, TheBoundKeepsEveryPointToALabelOfItsCellOrTheBackground)
{
  // Samples that disagree with the label map: a sphere of radius 12 sampled with radial normals,
  // over a map whose label 1 is the ball of radius 8. The fits alone give label 1 out to 12 mm;
  // with the bound, no point lies in a tissue that none of its cell's 8 voxel centres holds.
  Fixture f;
  f.onlySphereSamples(12.0);
  for (bool bounded : { true, false })
  {
    const TissuePartition p = f.partition(bounded);
    std::size_t checked = 0, outside = 0;
    for (const auto& q : randomPoints(40000, 14))
    {
      if (q.norm() > 11.5)
      {
        continue;
      }
      ++checked;
      const std::set<LabelValue> allowed = f.cellLabels(q);
      const std::uint16_t region = p.nodeAt(q).region;
      bool ok = region == f.regionOf(0);
      for (LabelValue v : allowed)
      {
        ok = ok || region == f.regionOf(v);
      }
      outside += !ok;
    }
    EXPECT_GT(checked, 10000u);
    if (bounded)
    {
      EXPECT_EQ(outside, 0u);
    }
    else
    {
      EXPECT_GT(outside, checked / 4); // the shell 8-11.5 mm, about 60 % of the ball's volume
    }
  }
}

TEST(TissuePartition, TheBoundEndsATissueAtItsGrownVoxelsWithAMarginThatVanishesThere)
{
  // The fits of a sphere of radius 10 over a map whose label 1 is the ball of radius 8: along a
  // row of voxels and along a column of slices, label 1 must end exactly where its last voxel's
  // box grown by the bound's reach ends (boundReach voxels in-plane, boundReachThick slices across
  // them), and the margins on both sides must shrink to twice the distance to that wall, so
  // that the contour lies at the wall (the first bound left the node beyond it to the
  // background with a margin of 2 h, and the contour snapped back by most of an edge).
  Fixture f;
  f.onlySphereSamples(10.0);
  const TissuePartition p = f.partition(true);
  const Eigen::Vector3d reach = boundReachPerAxis(f.o, f.labels.geometry);
  EXPECT_DOUBLE_EQ(reach[0], f.o.boundReach);
  EXPECT_DOUBLE_EQ(reach[2], f.o.boundReachThick);
  const auto& g = f.labels.geometry;
  // The voxel nearest the centre, and along axis d the last voxel of label 1 from it.
  const Eigen::Vector3d centre = g.worldToIndex(Eigen::Vector3d::Zero());
  const int c[3] = { static_cast<int>(std::lround(centre[0])), static_cast<int>(std::lround(centre[1])),
    static_cast<int>(std::lround(centre[2])) };
  for (int d : { 0, 2 })
  {
    int idx[3] = { c[0], c[1], c[2] };
    while (f.labels.at(idx[0], idx[1], idx[2]) == 1)
    {
      ++idx[d];
    }
    --idx[d];
    Eigen::Vector3d last(idx[0], idx[1], idx[2]);
    const Eigen::Vector3d wall = g.indexToWorld(last) + (0.5 + reach[d]) * g.spacing[d] * Eigen::Vector3d::Unit(d);
    ASSERT_LT(wall.norm(), 9.0); // the fits alone put label 1 well beyond the wall
    const PartitionNode in = p.nodeAt(wall - 0.1 * Eigen::Vector3d::Unit(d));
    const PartitionNode out = p.nodeAt(wall + 0.1 * Eigen::Vector3d::Unit(d));
    EXPECT_EQ(in.region, f.regionOf(1)) << "axis " << d;
    EXPECT_EQ(out.region, f.regionOf(0)) << "axis " << d;
    EXPECT_NEAR(in.margin, 0.2, 1e-6) << "axis " << d;
    EXPECT_NEAR(out.margin, 0.2, 1e-6) << "axis " << d;
  }
}

TEST(TissuePartition, ABlockOfPointsGetsWhatEachPointGetsAlone)
{
  const Fixture f;
  // Three blocks of the marching grid: across the inner interface (fitted nodes), round the
  // centre (deep in label 1) and far outside (beyond every sample's reach: the shortcuts).
  std::vector<std::vector<Eigen::Vector3d>> blocks(3);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 8; ++k)
      {
        blocks[0].emplace_back(InnerRadius - 2 + 0.7 * i, 0.3 + 0.5 * j, -1.1 + 0.5 * k);
        blocks[1].emplace_back(-1.7 + 0.5 * i, -1.6 + 0.5 * j, -1.9 + 0.5 * k);
        blocks[2].emplace_back(OuterRadius + 5 + 0.5 * i, 0.4 + 0.5 * j, -1.3 + 0.5 * k);
      }
  for (bool bounded : { true, false })
  {
    const TissuePartition p = f.partition(bounded);
    std::set<std::uint16_t> regions;
    for (const auto& qs : blocks)
    {
      std::vector<PartitionNode> block;
      p.nodeBlock(qs, block);
      ASSERT_EQ(block.size(), qs.size());
      for (std::size_t i = 0; i < qs.size(); ++i)
      {
        const PartitionNode alone = p.nodeAt(qs[i]);
        EXPECT_EQ(block[i].region, alone.region) << qs[i].transpose();
        EXPECT_FLOAT_EQ(block[i].margin, alone.margin) << qs[i].transpose();
        regions.insert(alone.region);
      }
    }
    // Labels 1 and 2 across the interface, 1 at the centre, the background far out.
    EXPECT_EQ(regions.size(), 3u) << (bounded ? "bounded" : "unbounded");
  }
}
