// keepEveryNthSlice: a thick-slice map from a fine one, each kept voxel where it was.
#include "SliceSubsampling.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <stdexcept>

using namespace gravida;

namespace
{
// A 1 mm map on an oblique grid whose voxels are labelled by their own index (i + 3j + 7k,
// modulo 65536), so that every kept voxel says where it came from.
LabelMap indexedMap()
{
  ImageGeometry g;
  g.size = { 5, 4, 13 };
  g.spacing = Eigen::Vector3d(1.0, 0.9, 1.1);
  g.origin = Eigen::Vector3d(-12.5, 30.25, 7.0);
  g.direction = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  LabelMap m(g, 0);
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i)
        m.at(i, j, k) = static_cast<LabelValue>(i + 3 * j + 7 * k);
  return m;
}
} // namespace

TEST(SliceSubsamplingTest, KeepsEveryFourthSliceWhereItWas)
{
  const LabelMap fine = indexedMap();
  for (int first : { 0, 1, 3 })
  {
    const LabelMap thick = keepEveryNthSlice(fine, 4, first);
    // Slices first, first + 4, ... below 13.
    EXPECT_EQ(thick.geometry.size[2], (13 - first + 3) / 4);
    EXPECT_EQ(thick.geometry.size[0], 5);
    EXPECT_EQ(thick.geometry.size[1], 4);
    EXPECT_NEAR(thick.geometry.spacing[2], 4.4, 1e-12);
    EXPECT_NEAR(thick.geometry.spacing[0], 1.0, 1e-12);
    EXPECT_TRUE(thick.geometry.direction.isApprox(fine.geometry.direction));
    for (int k = 0; k < thick.geometry.size[2]; ++k)
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 5; ++i)
        {
          const int kf = first + 4 * k;
          ASSERT_EQ(thick.at(i, j, k), i + 3 * j + 7 * kf);
          const Eigen::Vector3d a = thick.geometry.indexToWorld(Eigen::Vector3d(i, j, k));
          const Eigen::Vector3d b = fine.geometry.indexToWorld(Eigen::Vector3d(i, j, kf));
          ASSERT_LT((a - b).norm(), 1e-9) << i << " " << j << " " << k;
        }
  }
}

TEST(SliceSubsamplingTest, StepOneIsTheSameMapAndBadStepsThrow)
{
  const LabelMap fine = indexedMap();
  const LabelMap same = keepEveryNthSlice(fine, 1);
  EXPECT_TRUE(same.geometry.sameGrid(fine.geometry));
  EXPECT_EQ(same.data, fine.data);
  EXPECT_THROW(keepEveryNthSlice(fine, 0), std::invalid_argument);
  EXPECT_THROW(keepEveryNthSlice(fine, 4, 13), std::invalid_argument);
  EXPECT_THROW(keepEveryNthSlice(fine, 4, -1), std::invalid_argument);
}
