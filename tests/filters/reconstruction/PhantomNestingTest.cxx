// Nested tissues stay nested on whole phantoms: every tissue of a phantom's label map is
// reconstructed with the defaults (MLS, one partition for all), and no vertex of one tissue's mesh
// may lie inside another tissue's mesh. Tissues that meet share their vertices there, so the
// tolerance is a millionth of a millimetre, not a fraction of a voxel.
#include "PhantomImaging.h"
#include "TissueReconstruction.h"
#include "UteroFetalPhantom.h"
#include "deformation/TriangleMeshDistance.h"

#include <gtest/gtest.h>

#include <vtkSMPTools.h>

#include <atomic>

using namespace gravida;

namespace
{
struct Crossing
{
  std::size_t vertices = 0;
  double deepest = 0; ///< mm, negative: inside
};

// Vertices of `a` inside the closed mesh `b` by more than `tolerance`; only vertices in b's box
// can be.
Crossing inside(const TriangleMesh& a, const TriangleMesh& b, const TriangleMeshDistance& distance,
  double tolerance)
{
  const MeshProperties box = computeMeshProperties(b);
  std::vector<double> depth(a.points.size(), 0.0);
  vtkSMPTools::For(0,
    static_cast<vtkIdType>(a.points.size()),
    [&](vtkIdType i0, vtkIdType i1)
    {
      for (vtkIdType i = i0; i < i1; ++i)
      {
        const Eigen::Vector3d& p = a.points[i];
        if ((p.array() >= box.boundsMin.array()).all() && (p.array() <= box.boundsMax.array()).all())
        {
          depth[i] = std::min(0.0, distance.signedDistance(p));
        }
      }
    });
  Crossing c;
  for (double d : depth)
  {
    c.vertices += d < -tolerance ? 1 : 0;
    c.deepest = std::min(c.deepest, d);
  }
  return c;
}

void expectNested(double ga, Modality modality)
{
  PhantomParameters p;
  p.gestationalAgeWeeks = ga;
  p.modality = modality;
  const UteroFetalPhantom phantom(p);
  const LabelMap labels = rasterizeLabels(phantom, phantom.acquisitionGeometry());
  const auto surfaces = reconstructTissues(labels, {}, ReconstructionOptions{});
  std::vector<const TissueSurface*> meshed;
  for (const auto& s : surfaces)
  {
    ASSERT_EQ(s.method, "mls") << "label " << s.label << ": " << s.methodReason;
    if (!s.mesh.empty())
    {
      EXPECT_TRUE(s.closed) << "label " << s.label;
      meshed.push_back(&s);
    }
  }
  ASSERT_GE(meshed.size(), 4u);
  for (const TissueSurface* b : meshed)
  {
    const TriangleMeshDistance distance(b->mesh);
    for (const TissueSurface* a : meshed)
    {
      if (a == b)
      {
        continue;
      }
      const Crossing c = inside(a->mesh, b->mesh, distance, 1e-6);
      EXPECT_EQ(c.vertices, 0u) << ga << " WA: " << c.vertices << " vertices of label " << a->label
                                << " inside label " << b->label << ", deepest " << c.deepest << " mm";
    }
  }
}
} // namespace

TEST(PhantomNesting, FirstTrimesterUltrasound)
{
  expectNested(12, Modality::Ultrasound);
}

TEST(PhantomNesting, ThirdTrimesterMri)
{
  expectNested(32, Modality::MRI);
}
