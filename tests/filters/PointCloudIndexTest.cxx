// The kD-tree wrapper against brute force, and the label histogram against counting by hand.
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
