// The partition's promises on whole label maps: every tissue reconstructed with the defaults
// (MLS, one partition for all), no vertex of one tissue's mesh inside another tissue's mesh, and
// no mesh crossing or touching itself (CGAL's self_intersections). Tissues that meet share their
// vertices there, so the nesting tolerance is a millionth of a millimetre, not a fraction of a
// voxel. On the built-in phantoms (12 weeks ultrasound, 32 weeks MRI) and on two real atlases of
// Debian's mricron-data cut to 1 x 1 x 4 mm (every fourth slice kept), the mosaic of many
// touching labels where three or more meet in a cell (issue 14).
#include "ImageIO.h"
#include "MeshChecks.h"
#include "PhantomImaging.h"
#include "TissueReconstruction.h"
#include "UteroFetalPhantom.h"
#include "deformation/TriangleMeshDistance.h"
#include "reconstruction/MeshSelfIntersection.h"
#include "reconstruction/SliceSubsampling.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

using namespace gravida;

namespace
{
void expectPartitionKept(const LabelMap& labels, const std::string& what, std::size_t atLeast)
{
  const auto surfaces = reconstructTissues(labels, {}, ReconstructionOptions{});
  std::vector<const TissueSurface*> meshed;
  for (const auto& s : surfaces)
  {
    ASSERT_EQ(s.method, "mls") << what << ", label " << s.label << ": " << s.methodReason;
    if (!s.mesh.empty())
    {
      EXPECT_TRUE(s.closed) << what << ", label " << s.label;
      const SelfIntersectionReport self = selfIntersections(s.mesh);
      EXPECT_TRUE(self.checked) << what << ", label " << s.label << " is not manifold";
      EXPECT_EQ(self.pairs, 0u) << what << ", label " << s.label << ": " << self.pairs
                                << " pairs of intersecting triangles (" << self.touching << " touching at a point)";
      meshed.push_back(&s);
    }
  }
  ASSERT_GE(meshed.size(), atLeast) << what;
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
      EXPECT_EQ(c.vertices, 0u) << what << ": " << c.vertices << " vertices of label " << a->label
                                << " inside label " << b->label << ", deepest " << c.deepest << " mm";
    }
  }
}

void expectNested(double ga, Modality modality)
{
  PhantomParameters p;
  p.gestationalAgeWeeks = ga;
  p.modality = modality;
  const UteroFetalPhantom phantom(p);
  expectPartitionKept(rasterizeLabels(phantom, phantom.acquisitionGeometry()), std::to_string(ga) + " WA", 4);
}

void expectAtlasNested(const std::filesystem::path& atlas)
{
  if (!std::filesystem::exists(atlas))
  {
    GTEST_SKIP() << atlas << " is missing (Debian's mricron-data; scripts/install-deps.sh installs it)";
  }
  // 48 labels each; the thick map is MRI-like, 1 x 1 x 4 mm.
  expectPartitionKept(keepEveryNthSlice(readLabelMap(atlas.string()), 4), atlas.filename().string(), 48);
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

TEST(AtlasNesting, JhuWhiteMatterAtOneByOneByFourMillimetres)
{
  expectAtlasNested("/usr/share/mricron/templates/JHU-WhiteMatter-labels-1mm.nii.gz");
}

TEST(AtlasNesting, HarvardOxfordCortexAtOneByOneByFourMillimetres)
{
  expectAtlasNested("/usr/share/mricron/templates/HarvardOxford-cort-maxprob-thr0-1mm.nii.gz");
}
