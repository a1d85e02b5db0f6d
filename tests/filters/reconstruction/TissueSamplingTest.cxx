// The samples stages for every tissue at once (filteredSamples: sampling, PCA normals, Plane Fit
// outliers, MLS projection per interface): against nested spheres voxelised at 1 x 1 x 4 mm,
// whose surfaces are known exactly.
#include "TissueSampling.h"

#include "LabelMapFixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

using namespace gravida;
using namespace gravida::testing;

namespace
{
constexpr double InnerRadius = NestedInnerRadius, OuterRadius = NestedOuterRadius;
} // namespace

TEST(TissueSampling, BothTissuesOfAnInterfaceShareItsSamplesWithOppositeNormals)
{
  const NestedSphereSamples s;
  ASSERT_EQ(s.samples.size(), 2u);
  const TissueSamples& inner = s.of(1);
  const TissueSamples& shell = s.of(2);
  // The inner sphere has one interface (with the shell); every one of its samples is one of the
  // shell's, at the same place to the last bit, facing the other way.
  ASSERT_GT(inner.points.size(), 500u);
  std::vector<std::size_t> nearest;
  std::vector<double> d2;
  for (std::size_t i = 0; i < inner.points.size(); ++i)
  {
    shell.index->nearest(inner.points[i], 1, nearest, d2);
    ASSERT_FALSE(nearest.empty());
    EXPECT_EQ(d2[0], 0.0) << inner.points[i].transpose();
    EXPECT_NEAR(inner.normals[i].dot(shell.normals[nearest[0]]), -1.0, 1e-12);
  }
  // The shell has both interfaces: its samples are the inner sphere's and those of its outer face.
  EXPECT_GT(shell.points.size(), inner.points.size() + 500);
}

TEST(TissueSampling, FilteredSamplesLieOnTheSpheresWithRadialNormals)
{
  // The face centres of a 1 x 1 x 4 mm staircase lie up to half a slice (2 mm) off the sphere;
  // the MLS projection takes them onto a smooth surface close to it, and the PCA normals are
  // radial. Bounds: what seed 001's method gives on this map (mean well under a millimetre).
  const NestedSphereSamples s;
  for (const auto& [label, radius] :
    { std::pair<LabelValue, double>{ 1, InnerRadius }, { 2, OuterRadius } })
  {
    const TissueSamples& t = s.of(label);
    double sum = 0, worst = 0, worstAngle = 0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < t.points.size(); ++i)
    {
      const double r = t.points[i].norm();
      if (label == 2 && r < 0.5 * (InnerRadius + OuterRadius))
      {
        continue; // the shell's inner face: the inner sphere's samples, checked with label 1
      }
      const double e = std::abs(r - radius);
      sum += e;
      worst = std::max(worst, e);
      const double c = t.normals[i].dot(t.points[i].normalized());
      worstAngle = std::max(worstAngle, std::acos(std::clamp(c, -1.0, 1.0)) * 180 / M_PI);
      ++count;
    }
    ASSERT_GT(count, 500u) << "label " << label;
    EXPECT_LT(sum / count, 0.35) << "label " << label;
    EXPECT_LT(worst, 1.5) << "label " << label;
    EXPECT_LT(worstAngle, 15.0) << "label " << label;
  }
  // Almost nothing of this clean map is an outlier (the inner sphere's samples: under 2 %).
  EXPECT_LT(s.out[0].outliers, s.out[0].samples / 50 + 1);
}

TEST(TissueSampling, ATissueWithTooFewSamplesIsWarnedOfAndLeftOut)
{
  ImageGeometry g;
  g.size = { { 6, 6, 3 } };
  g.spacing = Eigen::Vector3d(1, 1, 4);
  LabelMap m(g, 0);
  m.at(2, 2, 1) = 3; // one voxel: six samples
  std::vector<TissueSurface> out(1);
  out[0].label = 3;
  out[0].labelVolume = g.voxelVolume();
  const auto samples = filteredSamples(m, out, resolvedOptions(ReconstructionOptions{}, g), {});
  EXPECT_TRUE(samples.empty());
  ASSERT_EQ(out[0].warnings.size(), 1u);
  EXPECT_NE(out[0].warnings[0].find("too few for a surface"), std::string::npos) << out[0].warnings[0];
}

TEST(TissueSampling, TheTissueOnTheOtherSideOfAFaceHelpsPlaceIt)
{
  // Two half-balls at 1 x 1 x 4 mm on the plane z = zf between two slices: label 1 below (radius
  // 11 mm), label 2 above (13 mm). The face between them is the flat disc of radius 11 at z = zf.
  // The smaller half owns it; its smoothing alone rounds the disc's rim into itself (the edge
  // where the disc meets its cap). The upper half's bottom goes on flat beyond the rim, over the
  // background, so its view of the disc is flat there, and it counts (weighted 11 : 13 by the
  // halves' samples): owner alone, mean 0.205 and worst 0.655 mm off the plane; both, 0.121 and
  // 0.397.
  const double zf = -0.5 * 11 * 4 + 0.137 * 4 + 5.5 * 4; // the face between slices 5 and 6
  const Eigen::Vector3d centre(0.3, -0.2, zf);
  const LabelMap labels = anisotropicMap({ { 40, 40, 12 } },
    [&](const Eigen::Vector3d& c) -> LabelValue
    {
      const double r = (c - centre).norm();
      return c.z() < zf ? (r < 11.0 ? 1 : 0) : (r < 13.0 ? 2 : 0);
    });
  std::vector<TissueSurface> out;
  for (LabelValue v : { 1, 2 })
  {
    TissueSurface t;
    t.label = v;
    t.labelVolume = std::count(labels.data.begin(), labels.data.end(), v) * labels.geometry.voxelVolume();
    out.push_back(t);
  }
  const auto samples = filteredSamples(labels, out, resolvedOptions(ReconstructionOptions{}, labels.geometry), {});
  ASSERT_EQ(samples.size(), 2u);
  const TissueSamples& lower = samples[0].label == 1 ? samples[0] : samples[1];
  const TissueSamples& upper = samples[0].label == 1 ? samples[1] : samples[0];
  // The disc's samples: those the two halves share.
  std::vector<std::size_t> nearest;
  std::vector<double> d2;
  double worst = 0, sum = 0;
  std::size_t shared = 0;
  for (const auto& p : lower.points)
  {
    upper.index->nearest(p, 1, nearest, d2);
    if (!nearest.empty() && d2[0] == 0.0)
    {
      worst = std::max(worst, std::abs(p.z() - zf));
      sum += std::abs(p.z() - zf);
      ++shared;
    }
  }
  ASSERT_GT(shared, 300u);
  EXPECT_LT(sum / shared, 0.16);
  EXPECT_LT(worst, 0.5);
}
