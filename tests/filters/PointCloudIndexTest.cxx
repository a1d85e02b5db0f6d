// The kD-tree wrapper against brute force, and the label histogram against counting by hand;
// the neighbours' disagreement against its closed form.
#include "LabelHistogram.h"
#include "PointCloudIndex.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

using namespace gravida;

TEST(PointCloudIndex, NearestAndRadiusMatchBruteForce)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-50, 50);
  std::vector<Eigen::Vector3d> pts(2000);
  for (auto& p : pts)
  {
    p = Eigen::Vector3d(u(rng), u(rng), u(rng));
  }
  const PointCloudIndex index(pts);
  EXPECT_EQ(index.size(), pts.size());
  for (int trial = 0; trial < 20; ++trial)
  {
    const Eigen::Vector3d q(u(rng), u(rng), u(rng));
    std::vector<double> d(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i)
    {
      d[i] = (pts[i] - q).squaredNorm();
    }
    std::vector<double> sorted = d;
    std::sort(sorted.begin(), sorted.end());
    std::vector<std::size_t> idx;
    std::vector<double> d2;
    index.nearest(q, 10, idx, d2);
    ASSERT_EQ(idx.size(), 10u);
    for (int k = 0; k < 10; ++k)
    {
      EXPECT_DOUBLE_EQ(d2[k], sorted[k]);
    }
    EXPECT_DOUBLE_EQ(index.nearestDistance(q), std::sqrt(sorted[0]));
    std::vector<std::pair<std::size_t, double>> found;
    index.withinRadius(q, 12.0, found);
    EXPECT_EQ(found.size(), static_cast<std::size_t>(std::count_if(d.begin(), d.end(), [](double x) { return x <= 144.0; })));
  }
  const std::vector<Eigen::Vector3d> none;
  EXPECT_TRUE(std::isinf(PointCloudIndex(none).nearestDistance(Eigen::Vector3d::Zero())));
}

TEST(PointCloudIndex, GridNearestMatchesBruteForce)
{
  // Points on a sphere (a surface's sampling, as PCA normals query it), some on a lattice so
  // that distances tie, queried in and well outside the box, in order and out of it.
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 1);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 3000; ++i)
  {
    pts.push_back(20.0 * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized());
  }
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
    {
      pts.emplace_back(i, j, 25.0);
    }
  const PointCloudIndex index(pts);
  PointCloudIndex::Cursor cursor;
  std::vector<Eigen::Vector3d> queries(pts.begin(), pts.begin() + 200);
  queries.emplace_back(4.5, 4.5, 25.0);
  queries.emplace_back(300, -200, 50);
  queries.emplace_back(0, 0, 0);
  for (std::size_t k : { std::size_t(1), std::size_t(24), std::size_t(120), pts.size() + 5 })
  {
    for (const auto& q : queries)
    {
      std::vector<std::pair<double, std::size_t>> truth;
      for (std::size_t i = 0; i < pts.size(); ++i)
      {
        truth.emplace_back((pts[i] - q).squaredNorm(), i);
      }
      std::sort(truth.begin(), truth.end());
      truth.resize(std::min(k, pts.size()));
      std::vector<std::size_t> idx;
      std::vector<double> d2;
      const std::size_t ordered = 10;
      index.nearest(q, k, ordered, idx, d2, cursor);
      ASSERT_EQ(idx.size(), truth.size());
      for (std::size_t m = 0; m < std::min(ordered, idx.size()); ++m)
      {
        EXPECT_EQ(idx[m], truth[m].second) << "k " << k << " rank " << m;
        EXPECT_EQ(d2[m], truth[m].first);
      }
      std::vector<std::size_t> got = idx, want;
      for (const auto& t : truth)
      {
        want.push_back(t.second);
      }
      std::sort(got.begin(), got.end());
      std::sort(want.begin(), want.end());
      EXPECT_EQ(got, want) << "k " << k;
    }
  }
}

TEST(LabelHistogram, CountsEveryLabel)
{
  ImageGeometry g;
  g.size = { { 4, 3, 2 } };
  LabelMap m(g, 0);
  m.data[1] = 3;
  m.data[2] = 3;
  m.data[3] = 700;
  const auto h = labelHistogram(m);
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[0], (std::pair<LabelValue, std::size_t>(0, 21)));
  EXPECT_EQ(h[1], (std::pair<LabelValue, std::size_t>(3, 2)));
  EXPECT_EQ(h[2], (std::pair<LabelValue, std::size_t>(700, 1)));
}

TEST(LabelHistogram, NeighbourDisagreementTellsALabelMapFromAnImage)
{
  // A box of a x b x c voxels of one label inside background: of the pairs with a voxel of the
  // box, those across its 2 (bc + ac + ab) faces differ, the (a-1)bc + a(b-1)c + ab(c-1) inside
  // it agree.
  ImageGeometry g;
  g.size = { { 20, 16, 12 } };
  LabelMap box(g, 0);
  const int a = 9, b = 7, c = 5;
  for (int k = 3; k < 3 + c; ++k)
    for (int j = 4; j < 4 + b; ++j)
      for (int i = 2; i < 2 + a; ++i)
        box.at(i, j, k) = 5;
  const double faces = 2.0 * (b * c + a * c + a * b);
  const double inside = (a - 1.0) * b * c + a * (b - 1.0) * c + a * b * (c - 1.0);
  EXPECT_NEAR(neighbourDisagreement(box), faces / (faces + inside), 1e-12);
  EXPECT_TRUE(intensityImageReason(box, "box.nrrd").empty());
  EXPECT_EQ(neighbourDisagreement(LabelMap(g, 0)), 0.0);
  // Independent values 1..200 at every voxel (an image's noise): two neighbours agree with
  // probability 1/200.
  LabelMap noise(g, 0);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> value(1, 200);
  for (auto& v : noise.data)
  {
    v = static_cast<LabelValue>(value(rng));
  }
  EXPECT_NEAR(neighbourDisagreement(noise), 1.0 - 1.0 / 200.0, 0.003);
  const std::string why = intensityImageReason(noise, "t1.nii.gz");
  EXPECT_NE(why.find("t1.nii.gz: looks like an intensity image"), std::string::npos) << why;
  EXPECT_NE(why.find("its 200 values differ between "), std::string::npos) << why;
  // Few values are a label map however they lie (a checkerboard of two labels: all differ).
  LabelMap checker(g, 0);
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i)
        checker.at(i, j, k) = static_cast<LabelValue>(1 + (i + j + k) % 2);
  EXPECT_EQ(neighbourDisagreement(checker), 1.0);
  EXPECT_TRUE(intensityImageReason(checker, "checker.nrrd").empty());
}

TEST(LabelHistogram, AnImageOfWholeNumbersThatHoldOverNeighboursIsALabelMap)
{
  // Any voxel type: whole numbers 0..65535 whose values hold over most neighbours are a label
  // map (a segmentation written as float); a fraction, a negative value or values that change
  // from voxel to voxel make an image, the last with intensityImageReason's sentence.
  ImageGeometry g;
  g.size = { 20, 20, 20 };
  IntensityImage img(g, 0.0f);
  for (int k = 5; k < 15; ++k)
    for (int j = 5; j < 15; ++j)
      for (int i = 5; i < 15; ++i)
        img.at(i, j, k) = i < 10 ? 3.0f : 40000.0f;
  std::string why = "stale";
  const auto map = asLabelMap(img, "seg.nii", &why);
  ASSERT_TRUE(map.has_value());
  EXPECT_TRUE(why.empty());
  EXPECT_EQ(map->at(6, 6, 6), 3);
  EXPECT_EQ(map->at(12, 6, 6), 40000);
  EXPECT_EQ(map->at(0, 0, 0), 0);
  IntensityImage fraction = img;
  fraction.at(7, 7, 7) = 3.25f;
  EXPECT_FALSE(asLabelMap(fraction, "f.nii", &why).has_value());
  EXPECT_TRUE(why.empty());
  IntensityImage negative = img;
  negative.at(0, 0, 0) = -1.0f;
  EXPECT_FALSE(asLabelMap(negative, "n.nii").has_value());
  IntensityImage big = img;
  big.at(0, 0, 0) = 65536.0f;
  EXPECT_FALSE(asLabelMap(big, "b.nii").has_value());
  IntensityImage noise(g, 0.0f);
  std::mt19937 rng(3);
  for (auto& v : noise.data)
  {
    v = static_cast<float>(1 + rng() % 200);
  }
  EXPECT_FALSE(asLabelMap(noise, "t1.nii", &why).has_value());
  EXPECT_NE(why.find("t1.nii: looks like an intensity image"), std::string::npos) << why;
}

