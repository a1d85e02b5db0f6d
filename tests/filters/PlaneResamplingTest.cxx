// Sampling a voxel image on world planes: every pixel against the voxel it must show, for an
// axis-aligned 1 x 1 x 4 mm grid and for an oblique one (rotated direction matrix, flipped axis).
#include "PlaneResampling.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>

using namespace gravida;
using Vec = Eigen::Vector3d;

namespace
{
// Voxel value = a code of its index, so a pixel tells which voxel it shows.
LabelMap codedLabels(const ImageGeometry& g)
{
  LabelMap m(g);
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i)
        m.at(i, j, k) = LabelValue(1 + i + 20 * j + 400 * k);
  return m;
}
} // namespace

TEST(PlaneResampling, AxisAlignedPlanesShowTheVoxelsThemselves)
{
  ImageGeometry g;
  g.size = { 12, 9, 5 };
  g.spacing = Vec(1, 1, 4);
  g.origin = Vec(-20, 30, 7);
  const LabelMap labels = codedLabels(g);
  // A sagittal plane through voxel column i = 4, pixels on the voxel centres (y by 1, z by 4).
  PlaneGrid p;
  p.origin = g.indexToWorld(Vec(4, 0, 0));
  p.u = Vec(0, 1, 0);
  p.v = Vec(0, 0, 1);
  p.du = 1;
  p.dv = 4;
  p.nu = 9;
  p.nv = 5;
  std::vector<LabelValue> out;
  resamplePlane(labels, p, out);
  for (int j = 0; j < p.nv; ++j)
    for (int i = 0; i < p.nu; ++i)
      ASSERT_EQ(out[std::size_t(i + p.nu * j)], labels.at(4, i, j)) << i << " " << j;
  // 1 mm pixels along z: each 4 mm voxel shows on four rows, the boundary halfway between centres.
  p.dv = 1;
  p.nv = 20;
  p.origin = g.indexToWorld(Vec(4, 0, -0.375));
  resamplePlane(labels, p, out);
  for (int j = 0; j < p.nv; ++j)
    EXPECT_EQ(out[std::size_t(3 + p.nu * j)], labels.at(4, 3, j / 4)) << j;
  // Outside the grid (beyond half a voxel): the outside value.
  p.origin = g.indexToWorld(Vec(4, -3, 0));
  p.nv = 1;
  resamplePlane(labels, p, out, 9999);
  EXPECT_EQ(out[0], 9999);
  EXPECT_EQ(out[2], 9999);
  EXPECT_EQ(out[3], labels.at(4, 0, 0));
}

TEST(PlaneResampling, ObliqueGridsAreSampledInTheWorld)
{
  ImageGeometry g;
  g.size = { 16, 14, 10 };
  g.spacing = Vec(0.8, 1.1, 2.5);
  g.origin = Vec(5, -7, 12);
  // Rotated 30 degrees about an oblique axis, the third axis flipped (a left-handed frame).
  g.direction = Eigen::AngleAxisd(M_PI / 6, Vec(1, 2, 0.5).normalized()).toRotationMatrix() *
                Eigen::Vector3d(1, 1, -1).asDiagonal();
  const LabelMap labels = codedLabels(g);
  IntensityImage image(g);
  // A linear field: trilinear sampling reproduces it exactly inside the grid.
  const Vec gradient(0.3, -1.2, 0.7);
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i)
        image.at(i, j, k) = float(gradient.dot(g.indexToWorld(Vec(i, j, k))));
  // A true axial plane (world z constant) with 0.5 mm pixels over the image's middle.
  PlaneGrid p;
  const Vec centre = g.indexToWorld(Vec(7.5, 6.5, 4.5));
  p.u = Vec(1, 0, 0);
  p.v = Vec(0, 1, 0);
  p.du = p.dv = 0.5;
  p.nu = p.nv = 40;
  p.origin = centre - Vec(10, 10, 0);
  std::vector<LabelValue> out;
  resamplePlane(labels, p, out);
  std::vector<float> values;
  resamplePlane(image, p, Interpolation::Linear, values, -1e6f);
  std::size_t inside = 0;
  for (int j = 0; j < p.nv; ++j)
    for (int i = 0; i < p.nu; ++i)
    {
      const Vec w = p.pixelToWorld(i, j);
      const Vec x = g.worldToIndex(w);
      const Eigen::Vector3i q = (x.array() + 0.5).floor().cast<int>();
      const bool in =
        (q.array() >= 0).all() && q[0] < g.size[0] && q[1] < g.size[1] && q[2] < g.size[2];
      const std::size_t pixel = std::size_t(i + p.nu * j);
      if (!in)
      {
        EXPECT_EQ(out[pixel], 0);
        EXPECT_EQ(values[pixel], -1e6f);
        continue;
      }
      ++inside;
      ASSERT_EQ(out[pixel], labels.at(q[0], q[1], q[2])) << i << " " << j;
      // Within the voxel centres' hull the field is exact; within half a voxel of it, clamped.
      if ((x.array() >= 0).all() && x[0] <= g.size[0] - 1 && x[1] <= g.size[1] - 1 &&
          x[2] <= g.size[2] - 1)
      {
        EXPECT_NEAR(values[pixel], gradient.dot(w), 1e-4);
      }
    }
  EXPECT_GT(inside, 500u);
}

// A label map taken onto another grid of the same space (an atlas of 182 x 218 x 182 voxels onto
// a T1 of 181 x 217 x 181): every voxel of the new grid holds the label of the old voxel nearest
// its centre, found here the long way (its index in the old grid, rounded), and 0 beyond it.
TEST(PlaneResampling, ALabelMapGoesOntoAnotherGridByTheNearestVoxel)
{
  ImageGeometry from;
  from.size = { { 12, 10, 6 } };
  from.spacing = Eigen::Vector3d(1, 1, 4);
  from.origin = Eigen::Vector3d(-3, 2, 10);
  LabelMap labels(from, 0);
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 12; ++i)
        labels.at(i, j, k) = static_cast<LabelValue>(1 + (i * 7 + j * 3 + k * 11) % 13);
  ImageGeometry onto;
  onto.size = { { 19, 17, 31 } };
  onto.spacing = Eigen::Vector3d(0.7, 0.8, 0.9);
  onto.origin = Eigen::Vector3d(-4.1, 1.3, 7.7);
  const Eigen::AngleAxisd turn(0.3, Eigen::Vector3d(1, 2, 3).normalized());
  onto.direction = turn.toRotationMatrix();
  const LabelMap out = resampleOnto(labels, onto);
  ASSERT_TRUE(out.geometry.sameGrid(onto));
  std::size_t inside = 0, outside = 0;
  for (int k = 0; k < onto.size[2]; ++k)
    for (int j = 0; j < onto.size[1]; ++j)
      for (int i = 0; i < onto.size[0]; ++i)
      {
        const Eigen::Vector3d x = from.worldToIndex(onto.indexToWorld(Eigen::Vector3d(i, j, k)));
        const int a = static_cast<int>(std::lround(x[0])), b = static_cast<int>(std::lround(x[1])),
                  c = static_cast<int>(std::lround(x[2]));
        // Centres within a thousandth of a voxel of a boundary between two voxels may go either way.
        const Eigen::Vector3d frac = (x.array() - x.array().round()).abs();
        if ((0.5 - frac.array()).minCoeff() < 1e-3)
          continue;
        const bool in = a >= 0 && b >= 0 && c >= 0 && a < from.size[0] && b < from.size[1] && c < from.size[2];
        const LabelValue want = in ? labels.at(a, b, c) : 0;
        ASSERT_EQ(out.at(i, j, k), want) << i << " " << j << " " << k;
        ++(in ? inside : outside);
      }
  EXPECT_GT(inside, 1000u);
  EXPECT_GT(outside, 1000u);
}
