// The labelled grid against geometry known in closed form: nested and overlapping spheres (each
// tissue's voxel volume is its mesh volume minus what higher priorities take, within a tenth of a
// voxel layer over its surfaces), the tie rule, and a wall thinner than a voxel that must not leak.
#include "TissueVoxelization.h"
#include "AnalyticMeshes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace gravida;

namespace
{
using gravida::testing::sphereAt;

VoxelTissue tissue(std::uint8_t label, const char* name, int priority, TriangleMesh mesh)
{
  VoxelTissue t;
  t.label = label;
  t.name = name;
  t.priority = priority;
  t.meshes.push_back(std::move(mesh));
  return t;
}

std::size_t countOf(const VoxelLabels& v, std::uint8_t label)
{
  return std::size_t(std::count(v.data.begin(), v.data.end(), label));
}

// Volume of the intersection of two balls of radii R, r at distance d (the lens).
double lens(double R, double r, double d)
{
  if (d >= R + r)
  {
    return 0;
  }
  return M_PI * (R + r - d) * (R + r - d) *
         (d * d + 2 * d * r - 3 * r * r + 2 * d * R + 6 * r * R - 3 * R * R) / (12 * d);
}
} // namespace

TEST(TissueVoxelization, NestedTissuesHoldTheirShellsToATenthOfAVoxelLayer)
{
  // Uterine wall (R 60) around amniotic fluid (R 50) around the fetal body (R 30) around a heart
  // (R 10, off centre): each holds what is inside it and not inside the next, by priority.
  std::vector<VoxelTissue> t;
  t.push_back(tissue(2, "uterine wall", 40, sphereAt({ 0, 0, 0 }, 60)));
  t.push_back(tissue(4, "amniotic fluid", 60, sphereAt({ 0, 0, 0 }, 50)));
  t.push_back(tissue(6, "fetal body", 80, sphereAt({ 5, 0, 0 }, 30)));
  t.push_back(tissue(12, "heart", 90, sphereAt({ 12, 3, -4 }, 10)));
  for (double h : { 1.0, 2.0 })
  {
    std::vector<const TriangleMesh*> meshes;
    for (const auto& x : t)
    {
      meshes.push_back(&x.meshes[0]);
    }
    const ImageGeometry g = voxelGridFor(meshes, h, h);
    std::vector<VoxelTissueFigures> f;
    const VoxelLabels v = voxelizeTissues(t, g, &f);
    ASSERT_EQ(f.size(), 4u);
    const double vv = h * h * h;
    std::vector<double> volume, area;
    for (const auto& x : t)
    {
      const MeshProperties p = computeMeshProperties(x.meshes[0]);
      volume.push_back(p.signedVolume);
      area.push_back(p.area);
    }
    for (std::size_t i = 0; i < 4; ++i)
    {
      // What the tissue holds: its own volume minus the next one in (nested, fully inside).
      const double expected = volume[i] - (i + 1 < 4 ? volume[i + 1] : 0);
      const double surface = area[i] + (i + 1 < 4 ? area[i + 1] : 0);
      EXPECT_NEAR(double(countOf(v, t[i].label)) * vv, expected, 0.1 * surface * h)
        << t[i].name << " at " << h << " mm";
      EXPECT_EQ(f[i].voxels, countOf(v, t[i].label));
      EXPECT_TRUE(f[i].volumeAgrees) << t[i].name;
    }
    // Air outside.
    EXPECT_EQ(v.at(0, 0, 0), 0);
  }
}

TEST(TissueVoxelization, OverlapsGoToTheHigherPriorityAndTiesToTheSmaller)
{
  const double R = 30, r = 20, d = 35, h = 1;
  const double vA = 4.0 / 3 * M_PI * R * R * R, vB = 4.0 / 3 * M_PI * r * r * r, vL = lens(R, r, d);
  // B has the higher priority: A loses the lens.
  {
    std::vector<VoxelTissue> t;
    t.push_back(tissue(3, "placenta", 50, sphereAt({ 0, 0, 0 }, R)));
    t.push_back(tissue(4, "amniotic fluid", 60, sphereAt({ d, 0, 0 }, r)));
    const ImageGeometry g = voxelGridFor({ &t[0].meshes[0], &t[1].meshes[0] }, h, h);
    const VoxelLabels v = voxelizeTissues(t, g);
    const double surface = 4 * M_PI * (R * R + r * r);
    EXPECT_NEAR(double(countOf(v, 3)), vA - vL, 0.1 * surface * h);
    EXPECT_NEAR(double(countOf(v, 4)), vB, 0.1 * 4 * M_PI * r * r * h);
  }
  // Equal priorities: the smaller tissue wins the overlap, whatever the order given.
  for (bool swap : { false, true })
  {
    std::vector<VoxelTissue> t;
    t.push_back(tissue(11, "lungs", 90, sphereAt({ 0, 0, 0 }, R)));
    t.push_back(tissue(12, "heart", 90, sphereAt({ d, 0, 0 }, r)));
    if (swap)
    {
      std::swap(t[0], t[1]);
    }
    const ImageGeometry g = voxelGridFor({ &t[0].meshes[0], &t[1].meshes[0] }, h, h);
    const VoxelLabels v = voxelizeTissues(t, g);
    EXPECT_NEAR(double(countOf(v, 12)), vB, 0.1 * 4 * M_PI * r * r * h) << swap;
    EXPECT_NEAR(double(countOf(v, 11)), vA - vL, 0.1 * 4 * M_PI * (R * R + r * r) * h) << swap;
  }
}

TEST(TissueVoxelization, ATissueOfOverlappingMeshesHoldsTheirUnion)
{
  // Two bones of one tissue overlapping by a lens, and a higher-priority ball taking part of one:
  // the tissue holds the union less the ball; the overlap of its own meshes is the lens, and what
  // the higher priority took is the ball's part in the union, both in closed form.
  const double R = 30, r = 20, d = 35, h = 1;
  const double vA = 4.0 / 3 * M_PI * R * R * R, vB = 4.0 / 3 * M_PI * r * r * r, vL = lens(R, r, d);
  const double rc = 8, vC = 4.0 / 3 * M_PI * rc * rc * rc; // inside A only, at -15 on x
  std::vector<VoxelTissue> t;
  t.push_back(tissue(22, "maternal bone", 30, sphereAt({ 0, 0, 0 }, R)));
  t.back().meshes.push_back(sphereAt({ d, 0, 0 }, r));
  t.push_back(tissue(2, "uterine wall", 40, sphereAt({ -15, 0, 0 }, rc)));
  const ImageGeometry g = voxelGridFor({ &t[0].meshes[0], &t[0].meshes[1] }, h, h);
  std::vector<VoxelTissueFigures> f;
  const VoxelLabels v = voxelizeTissues(t, g, &f);
  ASSERT_EQ(f.size(), 2u);
  const double layer = 0.1 * 4 * M_PI * (R * R + r * r + rc * rc) * h;
  const VoxelTissueFigures& bone = f[0].label == 22 ? f[0] : f[1];
  EXPECT_NEAR(double(bone.insideVoxels), vA + vB, layer);
  EXPECT_NEAR(double(bone.unionVoxels), vA + vB - vL, layer);
  EXPECT_NEAR(double(bone.insideVoxels - bone.unionVoxels), vL, 0.1 * 4 * M_PI * (R * R + r * r) * h);
  EXPECT_NEAR(double(bone.unionVoxels - bone.voxels), vC, 0.1 * 4 * M_PI * rc * rc * h);
  EXPECT_EQ(bone.voxels, countOf(v, 22));
}

TEST(TissueVoxelization, AWallThinnerThanAVoxelDoesNotLeak)
{
  // A closed box shell 0.3 mm thick (outer surface and reversed inner one), on a 1 mm grid whose
  // centres the walls fall between: no voxel centre lies in the wall, so the shell paints nothing
  // and, above all, nothing of the cavity.
  TriangleMesh shell = gravida::testing::box({ -10.15, -10.15, -10.15 }, { 10.15, 10.15, 10.15 });
  TriangleMesh inner = gravida::testing::box({ -9.85, -9.85, -9.85 }, { 9.85, 9.85, 9.85 });
  flipOrientation(inner);
  appendMesh(shell, inner);
  std::vector<VoxelTissue> t;
  t.push_back(tissue(21, "subcutaneous fat", 20, shell));
  ImageGeometry g;
  g.size = { 30, 30, 30 };
  g.spacing = Eigen::Vector3d::Constant(1);
  g.origin = Eigen::Vector3d::Constant(-14.5);
  const VoxelLabels v = voxelizeTissues(t, g);
  EXPECT_EQ(countOf(v, 21), 0u);
  // Shifted so the wall holds the centres at +-10: exactly the 6 faces of voxel centres.
  g.origin = Eigen::Vector3d::Constant(-15);
  const VoxelLabels w = voxelizeTissues(t, g);
  EXPECT_EQ(countOf(w, 21), std::size_t(21 * 21 * 21 - 19 * 19 * 19));
  EXPECT_EQ(w.at(15, 15, 15), 0); // the centre of the cavity
}

TEST(TissueVoxelization, BadGridsAreRefused)
{
  const TriangleMesh s = sphereAt({ 0, 0, 0 }, 5, 2);
  EXPECT_THROW(voxelGridFor({ &s }, 0, 0), std::invalid_argument);
  EXPECT_THROW(voxelGridFor({ &s }, -1, 0), std::invalid_argument);
  EXPECT_THROW(voxelGridFor({}, 1, 0), std::invalid_argument);
  const ImageGeometry g = voxelGridFor({ &s }, 0.5, 0);
  EXPECT_EQ(g.size[0], 21);
  EXPECT_NEAR(g.origin.x(), -5, 1e-12);
}
