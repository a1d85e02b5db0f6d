// The built-in body's default no-fat lines: on the skin, in front, where anatomy puts them (the
// midline from the symphysis to the under-bust level; the inguinal folds running down and in from
// the iliac spines; the folds under the breasts), mirror images left and right, and continuous
// once marked on the body's mesh.
#include "DefaultFatMarks.h"
#include "PelvisSkeleton.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace gravida;
using Vec = Eigen::Vector3d;

TEST(DefaultFatMarks, LinesLieOnTheSkinWhereAnatomyPutsThem)
{
  const WomanBody body;
  const NoFatMarks marks = defaultNoFatMarks(body);
  ASSERT_EQ(marks.lines.size(), 5u);
  EXPECT_TRUE(marks.points.empty());
  const double headsY = body.landmarks()[0].position.y();
  for (const auto& line : marks.lines)
  {
    ASSERT_GE(line.size(), 5u);
    for (const auto& p : line)
    {
      EXPECT_LT(std::abs(body.implicitFunction(p)), 0.05) << p.transpose();
      EXPECT_LT(p.y(), headsY - 40) << "in front of the femoral heads: " << p.transpose();
    }
  }
  // The linea alba: the midline, from below the femoral heads to the under-bust level.
  const auto& alba = marks.lines[0];
  for (const auto& p : alba)
  {
    EXPECT_EQ(p.x(), 0.0);
  }
  EXPECT_LT(alba.front().z(), body.levels().femoralHeads);
  EXPECT_DOUBLE_EQ(alba.back().z(), body.levels().underBust);
  // Inguinal folds (lines 1 and 3): from the spine down and in to the tubercle.
  for (std::size_t k : { std::size_t(1), std::size_t(3) })
  {
    const auto& fold = marks.lines[k];
    EXPECT_GT(fold.front().z() - fold.back().z(), 80.0);
    EXPECT_GT(std::abs(fold.front().x()) - std::abs(fold.back().x()), 60.0);
  }
  // Under the breasts (lines 2 and 4): level, at the under-bust height.
  for (std::size_t k : { std::size_t(2), std::size_t(4) })
  {
    for (const auto& p : marks.lines[k])
    {
      EXPECT_DOUBLE_EQ(p.z(), body.levels().underBust);
    }
  }
  // Left and right are mirror images (the built-in body is symmetric).
  for (std::size_t k : { std::size_t(1), std::size_t(2) })
  {
    const auto& right = marks.lines[k];
    const auto& left = marks.lines[k + 2];
    ASSERT_EQ(right.size(), left.size());
    for (std::size_t i = 0; i < right.size(); ++i)
    {
      EXPECT_LT((right[i] - Vec(-left[i].x(), left[i].y(), left[i].z())).norm(), 0.5);
    }
  }
}

TEST(DefaultFatMarks, MarkedOnTheBodysMeshTheMidlineHasNoGap)
{
  const WomanBody body;
  const BodySurface surface = body.mesh();
  FatSculpture sculpture(surface.mesh);
  const NoFatMarks marks = defaultNoFatMarks(body);
  const double edge = sculpture.meanEdgeLength();
  const std::size_t marked = sculpture.markNoFat(marks, edge);
  EXPECT_GT(marked, 100u);
  // Along the midline, marked vertices follow one another up the abdomen without a gap wider than
  // two edges: the attachment is a line, not a dotted one.
  std::vector<double> z;
  for (std::size_t i = 0; i < surface.mesh.points.size(); ++i)
  {
    const Vec& p = surface.mesh.points[i];
    if (sculpture.noFat()[i] && std::abs(p.x()) < 2 * edge && p.z() > marks.lines[0].front().z() &&
        p.z() < body.levels().underBust)
    {
      z.push_back(p.z());
    }
  }
  ASSERT_GT(z.size(), 20u);
  std::sort(z.begin(), z.end());
  double gap = 0;
  for (std::size_t i = 1; i < z.size(); ++i)
  {
    gap = std::max(gap, z[i] - z[i - 1]);
  }
  EXPECT_LT(gap, 2 * edge);
  // A stroke across the midline leaves it where it was.
  const Vec onLine = marks.lines[0][marks.lines[0].size() / 2];
  sculpture.apply(onLine, 40, 10);
  for (std::size_t i = 0; i < surface.mesh.points.size(); ++i)
  {
    if (sculpture.noFat()[i])
    {
      ASSERT_EQ(sculpture.sculpted().points[i], surface.mesh.points[i]);
    }
  }
}
