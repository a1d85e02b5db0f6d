// Nested tissues stay nested on whole phantoms: every tissue of a phantom's label map is
// reconstructed with the defaults (MLS, one partition for all), and no vertex of one tissue's mesh
// may lie inside another tissue's mesh. Tissues that meet share their vertices there, so the
// tolerance is a millionth of a millimetre, not a fraction of a voxel.
#include "MeshChecks.h"
#include "PhantomImaging.h"
#include "TissueReconstruction.h"
#include "UteroFetalPhantom.h"
#include "deformation/TriangleMeshDistance.h"

#include <gtest/gtest.h>

using namespace gravida;

namespace
{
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
    const MeshProperties box = computeMeshProperties(b->mesh);
    for (const TissueSurface* a : meshed)
    {
      if (a == b)
      {
        continue;
      }
      // The check stage's test (MeshChecks.h): every vertex of a in b's box against b.
      const WrongSide c = pointsOnWrongSide(a->mesh.points, distance, box, false, 1e-6);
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
