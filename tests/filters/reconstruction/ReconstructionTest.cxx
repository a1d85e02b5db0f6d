// MLS reconstruction against analytic truth: spheres and ellipsoids voxelised at the seeds'
// spacings, where the exact surface is known in closed form (the stages' own tests: BoundarySampling,
// MlsSurface, TissueSampling, TissuePartition and ReconstructionReport tests, and PartitionMesherTest).
#include "TissueReconstruction.h"

#include "AnalyticMeshes.h"
#include "LabelMapFixtures.h"
#include "TestSupport.h"
#include "VtkMeshConversion.h"

#include <vtkPolyData.h>
#include <vtkImplicitPolyDataDistance.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>

using namespace gravida;
using namespace gravida::testing;

TEST(TissueReconstruction, AJaggedSegmentationGivesASmoothSurface)
{
  // A sphere of radius 14 mm at 1 x 1 x 4 mm whose boundary voxels took a neighbour's label with
  // probability 0.3 (in-plane jitter of a voxel, as hand segmentations have). Each sample
  // oriented by its own face alone put bubbles and spikes all over the surface (thousands of
  // small pieces dropped, the rest 0.5 mm off on the phantom).
  LabelMap m = nestedSpheres(Eigen::Vector3d(1, 1, 4), 14, 14);
  const LabelMap src = m;
  std::uint32_t state = 12345;
  auto uniform = [&state]()
  {
    state = state * 1664525u + 1013904223u;
    return (state >> 8) / double(1u << 24);
  };
  const auto& n = m.geometry.size;
  for (int k = 1; k + 1 < n[2]; ++k)
    for (int j = 1; j + 1 < n[1]; ++j)
      for (int i = 1; i + 1 < n[0]; ++i)
      {
        const LabelValue nb[4] = {
          src.at(i - 1, j, k), src.at(i + 1, j, k), src.at(i, j - 1, k), src.at(i, j + 1, k)
        };
        for (LabelValue w : nb)
        {
          if (w != src.at(i, j, k) && uniform() < 0.3)
          {
            m.at(i, j, k) = w;
            break;
          }
        }
      }
  const auto s = reconstructTissues(m, { 1 }, ReconstructionOptions{});
  const TissueSurface& ball = surfaceOf(s, 1);
  ASSERT_TRUE(ball.closed);
  EXPECT_EQ(ball.method, "mls");
  EXPECT_EQ(ball.components, 1u);
  EXPECT_TRUE(ball.warnings.empty()) << ball.warnings.front();
  const Error e = radialError(ball.mesh, 14);
  EXPECT_LT(e.mean, 0.3) << "max " << e.max;
  EXPECT_LT(e.max, 1.5);
}

TEST(TissueReconstruction, MlsBeatsTheStaircaseOnAnisotropicSpheres)
{
  // 1 x 1 x 4 mm like fetal SSFP MRI; exact radii 14 and 24 mm.
  const LabelMap m = nestedSpheres(Eigen::Vector3d(1, 1, 4), 14, 24);
  ReconstructionOptions o;
  const auto mls = reconstructTissues(m, { 1 }, o);
  o.method = ReconstructionMethod::Slicer;
  const auto slicer = reconstructTissues(m, { 1 }, o);
  o.method = ReconstructionMethod::MarchingCubes;
  const auto mc = reconstructTissues(m, { 1 }, o);
  const Error eMls = radialError(surfaceOf(mls, 1).mesh, 14), eSlicer = radialError(surfaceOf(slicer, 1).mesh, 14),
              eMc = radialError(surfaceOf(mc, 1).mesh, 14);
  EXPECT_TRUE(surfaceOf(mls, 1).closed);
  EXPECT_LT(eMls.mean, eMc.mean);
  EXPECT_LT(eMls.mean, 0.6 * eSlicer.mean) << "MLS " << eMls.mean << " Slicer " << eSlicer.mean;
  const double v = 4.0 / 3.0 * M_PI * 14 * 14 * 14;
  EXPECT_NEAR(surfaceOf(mls, 1).meshVolume, v, 0.05 * v);
  // An intact sampling has no hole to bridge: MLS stays (the threshold is 2 x 6.4 mm).
  EXPECT_EQ(surfaceOf(mls, 1).method, "mls");
  EXPECT_LT(surfaceOf(mls, 1).largestHole, 8.0);
  std::printf("intact sphere: mls %.3f slicer %.3f mc %.3f mm, largest hole %.2f mm\n",
    eMls.mean,
    eSlicer.mean,
    eMc.mean,
    surfaceOf(mls, 1).largestHole);
  // The faster filtering (one Plane Fit pass, the raw samples' normals kept) holds the same
  // bounds against the exact sphere.
  ReconstructionOptions lean;
  lean.outlierIterations = 1;
  lean.normalsAfterOutliers = false;
  lean.normalsAfterSmoothing = false;
  const auto fast = reconstructTissues(m, { 1 }, lean);
  const Error eFast = radialError(surfaceOf(fast, 1).mesh, 14);
  EXPECT_TRUE(surfaceOf(fast, 1).closed);
  EXPECT_LT(eFast.mean, 0.6 * eSlicer.mean) << "MLS, faster filtering " << eFast.mean;
  EXPECT_NEAR(surfaceOf(fast, 1).meshVolume, v, 0.05 * v);
  std::printf("intact sphere, faster filtering: mls %.3f mm\n", eFast.mean);
}

TEST(TissueReconstruction, PoissonOnAnIntactSphereIsCloseToTheTruth)
{
  const LabelMap m = nestedSpheres(Eigen::Vector3d(1, 1, 4), 14, 14);
  ReconstructionOptions o;
  o.method = ReconstructionMethod::Poisson;
  const auto poisson = reconstructTissues(m, { 1 }, o);
  o.method = ReconstructionMethod::Slicer;
  const auto slicer = reconstructTissues(m, { 1 }, o);
  const TissueSurface& s = surfaceOf(poisson, 1);
  EXPECT_EQ(s.method, "poisson");
  EXPECT_EQ(s.methodReason, "requested");
  EXPECT_TRUE(s.closed);
  EXPECT_EQ(s.components, 1u);
  const Error e = radialError(s.mesh, 14), eSlicer = radialError(surfaceOf(slicer, 1).mesh, 14);
  const double v = 4.0 / 3.0 * M_PI * 14 * 14 * 14;
  std::printf(
    "intact sphere: poisson %.3f (max %.3f) slicer %.3f mm, volume %.2f %%, hole %.2f mm\n",
    e.mean,
    e.max,
    eSlicer.mean,
    100 * (s.meshVolume - v) / v,
    s.largestHole);
  EXPECT_LT(e.mean, eSlicer.mean);
  EXPECT_NEAR(s.meshVolume, v, 0.05 * v);
}

TEST(TissueReconstruction, ASphereCutByTheImageBorderIsCappedByIt)
{
  // The grid ends 8 mm from the centre of a 14 mm sphere: the cut face, 23 mm across, has no
  // samples (border faces are not sampled). The field of view caps the surface with its plane:
  // the mesh stays inside the image, holds the voxels' volume, and the cap is not a hole. At
  // MRI and at ultrasound spacing.
  for (const Eigen::Vector3d& spacing :
    { Eigen::Vector3d(1, 1, 4), Eigen::Vector3d(0.6, 0.6, 0.6) })
  {
    const LabelMap sphere = nestedSpheres(spacing, 14, 14);
    const TissueSurface intact =
      surfaceOf(reconstructTissues(sphere, { 1 }, ReconstructionOptions{}), 1);
    EXPECT_EQ(intact.method, "mls") << intact.methodReason;
    const LabelMap m = croppedAtX(sphere, 8.0);
    const TissueSurface t = surfaceOf(reconstructTissues(m, { 1 }, ReconstructionOptions{}), 1);
    EXPECT_EQ(t.method, "mls") << t.methodReason;
    EXPECT_LT(t.largestHole, 2.0 * intact.largestHole + 1.0);
    EXPECT_TRUE(t.closed);
    EXPECT_EQ(t.components, 1u);
    // The field of view: the box of the voxels' extents.
    const ImageGeometry& g = m.geometry;
    double outside = 0;
    for (const auto& p : t.mesh.points)
    {
      const Eigen::Vector3d ijk = g.worldToIndex(p);
      for (int d = 0; d < 3; ++d)
      {
        outside = std::max(outside, g.spacing[d] * (-0.5 - ijk[d]));
        outside = std::max(outside, g.spacing[d] * (ijk[d] - (g.size[d] - 0.5)));
      }
    }
    EXPECT_LT(outside, 1e-3) << "mm outside the image";
    const double voxels = t.labelVolume;
    std::printf("cut sphere at %.1f mm: largest hole %.1f mm (intact %.1f mm), volume %.1f of "
                "%.1f mm3 of voxels (%+.2f %%), %.4f mm outside the image\n",
      spacing.maxCoeff(),
      t.largestHole,
      intact.largestHole,
      t.meshVolume,
      voxels,
      100.0 * (t.meshVolume - voxels) / voxels,
      outside);
    EXPECT_NEAR(t.meshVolume, voxels, 0.02 * voxels);
    // On the sampled part (a slice thickness away from the cut) the mesh is on the sphere.
    const Error e = radialError(t.mesh, 14, 8.0 - spacing.maxCoeff());
    EXPECT_LT(e.mean, 0.3);
    // A hole threshold below the intact sampling's gaps still switches to Poisson.
    ReconstructionOptions tight;
    tight.holeThreshold = 0.5 * intact.largestHole;
    const TissueSurface p = surfaceOf(reconstructTissues(sphere, { 1 }, tight), 1);
    EXPECT_EQ(p.method, "poisson");
    EXPECT_EQ(p.methodReason.rfind("automatic: hole of ", 0), 0u) << p.methodReason;
  }
}

TEST(TissueReconstruction, NestedTissuesDoNotCross)
{
  const LabelMap m = nestedSpheres(Eigen::Vector3d(1, 1, 4), 12, 17);
  const auto s = reconstructTissues(m, {}, ReconstructionOptions{});
  const TriangleMesh& inner = surfaceOf(s, 1).mesh;
  const TriangleMesh& shell = surfaceOf(s, 2).mesh;
  ASSERT_TRUE(surfaceOf(s, 1).closed);
  ASSERT_TRUE(surfaceOf(s, 2).closed);
  EXPECT_EQ(surfaceOf(s, 1).method, "mls");
  EXPECT_EQ(surfaceOf(s, 2).method, "mls");
  EXPECT_EQ(surfaceOf(s, 2).components, 2u); // outer and inner boundary of the shell
  // The shell's inner surface and the inner tissue's surface are one interface: no vertex of
  // the shell lies inside the inner tissue by more than a hundredth of a voxel.
  vtkNew<vtkImplicitPolyDataDistance> distance;
  auto innerPoly = toPolyData(inner);
  distance->SetInput(innerPoly);
  std::size_t inside = 0;
  double deepest = 0;
  for (const auto& p : shell.points)
  {
    double x[3] = { p[0], p[1], p[2] };
    const double d = distance->EvaluateFunction(x);
    deepest = std::min(deepest, d);
    inside += d < -0.01 ? 1 : 0;
  }
  EXPECT_EQ(inside, 0u) << "deepest " << deepest << " mm";

}

TEST(TissueReconstruction, BadInputIsReported)
{
  const LabelMap m = nestedSpheres(Eigen::Vector3d(1, 1, 1), 5, 8);
  const auto s = reconstructTissues(m, { 9 }, ReconstructionOptions{});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_TRUE(s[0].mesh.empty());
  ASSERT_FALSE(s[0].warnings.empty());
  EXPECT_NE(s[0].warnings[0].find("not in the label map"), std::string::npos);
  ReconstructionOptions tiny;
  tiny.support = 0.5;
  EXPECT_THROW(reconstructTissues(m, {}, tiny), std::invalid_argument);
  // A single voxel is a speck: a warning, no mesh.
  LabelMap one = m;
  one.at(1, 1, 1) = 3;
  const auto t = reconstructTissues(one, { 3 }, ReconstructionOptions{});
  EXPECT_TRUE(t[0].mesh.empty());
  EXPECT_FALSE(t[0].warnings.empty());
  // An empty map: a warning per requested label, nothing else.
  const LabelMap empty(m.geometry, 0);
  EXPECT_TRUE(reconstructTissues(empty, {}, ReconstructionOptions{}).empty());
}

// A small sphere (an eye) across the plane between two large tissues: its surface comes in two
// patches of a few hundred samples, one per neighbour. Filtered patch by patch with k = 120, the
// patches got poor normals (the eyes of the 32-week phantom: +12 % volume); filtered within the
// small tissue's whole surface, it keeps its volume and shape.
TEST(TissueReconstruction, ASmallTissueBetweenTwoNeighboursKeepsItsShape)
{
  const double r = 6.5;
  const LabelMap m = anisotropicMap({ 40, 40, 12 },
    [r](const Eigen::Vector3d& p) -> LabelValue { return p.norm() < r ? 3 : p.x() < 0 ? 1 : 2; });
  const auto s = reconstructTissues(m, {}, ReconstructionOptions{});
  const TissueSurface& eye = surfaceOf(s, 3);
  ASSERT_TRUE(eye.closed);
  EXPECT_EQ(eye.components, 1u);
  const double volume = 4.0 / 3.0 * std::acos(-1.0) * r * r * r;
  // Patch by patch: +19 % and a mean radial error of 1.6 mm (5.3 mm at worst). The voxels
  // themselves hold 4 % less than the sphere.
  EXPECT_NEAR(eye.meshVolume, volume, 0.06 * volume);
  const Error e = radialError(eye.mesh, r);
  EXPECT_LT(e.mean, 0.35) << "max " << e.max;
}

TEST(TissueReconstruction, AThinSlabKeepsItsVolumeWithTheAdaptiveSupport)
{
  // A lateral ventricle: an ellipsoid of 2.5 x 18 x 6.3 mm (5 mm thin, three slices tall) of one
  // label inside a sphere of another, at 1 x 1 x 4 mm. With the support of 6.4 mm everywhere and
  // no bound the fit spans both walls and the slab comes out 23 % too large.
  const Eigen::Vector3d r(2.5, 18, 6.3);
  const LabelMap m = anisotropicMap({ 60, 60, 20 },
    [&r](const Eigen::Vector3d& p) -> LabelValue
    { return p.cwiseQuotient(r).norm() < 1 ? 8 : p.norm() < 26 ? 7 : 0; });
  ReconstructionOptions o;
  o.adaptiveSupport = true;
  const auto s = reconstructTissues(m, {}, o);
  const TissueSurface& slab = surfaceOf(s, 8);
  ASSERT_TRUE(slab.closed);
  EXPECT_EQ(slab.method, "mls");
  EXPECT_EQ(slab.components, 1u);
  // The three slices hold 1108 mm^3 of the ellipsoid's 1187.5 (-6.7 %: one phase of Cavalieri's
  // estimate); the mesh keeps the label map's volume and does not thicken beyond the ellipsoid.
  const double volume = 4.0 / 3.0 * std::acos(-1.0) * r.prod();
  EXPECT_NEAR(slab.labelVolume, 1108.0, 0.5);
  EXPECT_NEAR(slab.meshVolume, slab.labelVolume, 0.03 * slab.labelVolume);
  EXPECT_LT(slab.meshVolume, 1.02 * volume);
  // The sphere around it is as thick as the support everywhere else: its outer surface keeps
  // the full support and stays close to r = 26.
  const TissueSurface& ball = surfaceOf(s, 7);
  EXPECT_TRUE(ball.closed);
  EXPECT_NEAR(ball.meshVolume, 4.0 / 3.0 * std::acos(-1.0) * 26 * 26 * 26 - volume,
    0.02 * 4.0 / 3.0 * std::acos(-1.0) * 26 * 26 * 26);
}

TEST(TissueReconstruction, PiecesTheSegmentationDoesNotHoldAreRemoved)
{
  // Label 1 inside r = 12, with a ball of label 2 (r = 2.5) in it at x = +5; 1 mm voxels.
  ImageGeometry g;
  g.size = { 40, 40, 40 };
  g.origin = Eigen::Vector3d::Constant(-19.5 + 0.21);
  LabelMap m(g, 0);
  for (int k = 0; k < 40; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i)
      {
        const Eigen::Vector3d p = g.indexToWorld(Eigen::Vector3d(i, j, k));
        m.at(i, j, k) = (p - Eigen::Vector3d(5, 0, 0)).norm() < 2.5 ? 2 : p.norm() < 12 ? 1 : 0;
      }
  // Label 1's mesh: its outer surface; a bubble in the background; the cavity of label 2; and a
  // cavity around label 1's own voxels at x = -5.
  using gravida::testing::icosphere;
  TriangleMesh mesh = icosphere(12, 3);
  auto add = [&mesh](double r, const Eigen::Vector3d& at, bool cavity)
  {
    TriangleMesh s = icosphere(r, 3);
    for (auto& p : s.points)
    {
      p += at;
    }
    if (cavity)
    {
      flipOrientation(s);
    }
    appendMesh(mesh, s);
  };
  add(3, Eigen::Vector3d(0, 0, 16), false);
  add(3, Eigen::Vector3d(5, 0, 0), true);
  add(3, Eigen::Vector3d(-5, 0, 0), true);
  EXPECT_EQ(removeUnsupportedPieces(mesh, m, 1), 2u);
  const MeshProperties p = computeMeshProperties(mesh);
  EXPECT_EQ(p.components, 2u);
  EXPECT_NEAR(p.signedVolume, 4.0 / 3.0 * M_PI * (12 * 12 * 12 - 27), 0.02 * 7238);
  // Label 2's own outward ball (within its voxels) is held by them; as a cavity it is not.
  TriangleMesh ball = icosphere(2.2, 3);
  for (auto& q : ball.points)
  {
    q += Eigen::Vector3d(5, 0, 0);
  }
  TriangleMesh kept = ball;
  EXPECT_EQ(removeUnsupportedPieces(kept, m, 2), 0u);
  flipOrientation(ball);
  EXPECT_EQ(removeUnsupportedPieces(ball, m, 2), 1u);
  EXPECT_TRUE(ball.empty());
}

TEST(TissueReconstruction, DefaultsFollowTheSpacing)
{
  // The defaults of docs/reconstruction.md: 1 x 1 x 4 mm MRI and 0.6 mm isotropic ultrasound.
  ImageGeometry mri;
  mri.size = { 10, 10, 10 };
  mri.spacing = Eigen::Vector3d(1, 1, 4);
  const ReconstructionOptions m = resolvedOptions({}, mri);
  EXPECT_DOUBLE_EQ(m.resolution, 1.0);
  EXPECT_EQ(m.neighbours, 120);
  EXPECT_DOUBLE_EQ(m.support, 6.4);   // 1.6 slices
  EXPECT_DOUBLE_EQ(m.outlierThreshold, 2.4);
  EXPECT_DOUBLE_EQ(m.holeThreshold, 12.8);
  ImageGeometry us = mri;
  us.spacing = Eigen::Vector3d::Constant(0.6);
  const ReconstructionOptions u = resolvedOptions({}, us);
  EXPECT_DOUBLE_EQ(u.resolution, 0.6);
  EXPECT_EQ(u.neighbours, 50);
  EXPECT_DOUBLE_EQ(u.support, 1.5);   // 2.5 voxels, not 1.6 (0.96 mm)
  EXPECT_DOUBLE_EQ(u.holeThreshold, 10.0);
  ReconstructionOptions small;
  small.support = 0.5;
  EXPECT_THROW(resolvedOptions(small, us), std::invalid_argument);
  ReconstructionOptions negative;
  negative.resolution = -1;
  EXPECT_THROW(resolvedOptions(negative, us), std::invalid_argument);
}

// Label maps that say less than a surface needs get warnings, not a crash: a label on the image
// border, a label one slice thick, and more labels than one byte holds.
TEST(TissueReconstruction, HardShapesAreReportedAndStillMeshed)
{
  const LabelMap m = anisotropicMap({ 40, 40, 12 },
    [](const Eigen::Vector3d& p) -> LabelValue
    {
      if (p.x() < -8 && std::abs(p.y()) < 6 && std::abs(p.z()) < 10)
        return 1; // runs out of the image at x = -20
      if (p.x() > 4 && p.x() < 14 && std::abs(p.y()) < 5 && std::abs(p.z()) < 1.9)
        return 2; // one 4 mm slice
      return 0;
    });
  const auto s = reconstructTissues(m, {}, ReconstructionOptions{});
  auto has = [](const TissueSurface& t, const std::string& what)
  {
    return std::any_of(t.warnings.begin(), t.warnings.end(),
      [&what](const std::string& w) { return w.find(what) != std::string::npos; });
  };
  const TissueSurface& border = surfaceOf(s, 1);
  EXPECT_TRUE(has(border, "touches the image border"));
  EXPECT_FALSE(has(border, "one voxel thick"));
  EXPECT_TRUE(border.closed);
  const TissueSurface& plate = surfaceOf(s, 2);
  EXPECT_TRUE(has(plate, "one voxel thick along the k axis"));
  EXPECT_FALSE(has(plate, "touches the image border"));
  // Closed, and within 10 % of the plate's 400 mm^3 of voxels (379 mm^3; the shape they were
  // cut from, |z| < 1.9 mm, holds 380). Without the label map's bound on the partition the fits
  // carried the plate's rim outwards: 620 mm^3, +55 %.
  EXPECT_TRUE(plate.closed);
  EXPECT_NEAR(plate.meshVolume, plate.labelVolume, 0.1 * plate.labelVolume);
}

TEST(TissueReconstruction, MoreLabelsThanOneByteHoldsAreReconstructed)
{
  // 300 blocks of 6 x 6 x 3 voxels (1 x 1 x 4 mm), labels 1..300, 2 voxels of background apart.
  ImageGeometry g;
  g.spacing = Eigen::Vector3d(1, 1, 4);
  g.size = { 20 * 8 + 2, 15 * 8 + 2, 7 };
  LabelMap m(g, 0);
  for (int b = 0; b < 300; ++b)
    for (int k = 2; k < 5; ++k)
      for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 6; ++i)
          m.at(2 + 8 * (b % 20) + i, 2 + 8 * (b / 20) + j, k) = static_cast<LabelValue>(b + 1);
  ReconstructionOptions o;
  o.method = ReconstructionMethod::Slicer; // the count is the point here, not the method
  auto s = reconstructTissues(m, {}, o);
  ASSERT_EQ(s.size(), 300u);
  o.method = ReconstructionMethod::MLS;
  s = reconstructTissues(m, {}, o);
  ASSERT_EQ(s.size(), 300u);
  for (const auto& t : s)
  {
    ASSERT_FALSE(t.mesh.empty()) << t.label << ": " << (t.warnings.empty() ? "" : t.warnings[0]);
    EXPECT_TRUE(t.closed) << t.label;
    EXPECT_EQ(t.components, 1u) << t.label;
  }
  EXPECT_EQ(s.back().label, 300);
}
