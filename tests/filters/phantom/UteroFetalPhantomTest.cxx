// The phantoms against the growth standards they claim, measured independently of how they were
// built: biometry on cuts of the meshed fetal envelope (flying edges + vtkCutter), weight from the
// enclosed volume, fluid and sac volumes by counting labelled voxels on the acquisition grid.
#include "GrowthCurves.h"
#include "ImplicitSurfaceMesher.h"
#include "MeshSelfIntersection.h"
#include "PhantomImaging.h"
#include "UteroFetalPhantom.h"
#include "VtkMeshConversion.h"

#include <vtkCutter.h>
#include <vtkPlane.h>
#include <vtkPolyData.h>
#include <vtkStripper.h>

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <set>

using namespace gravida;

namespace
{
struct Case
{
  double ga;
  Modality modality;
  Presentation presentation;
  PlacentaSite placenta;
  unsigned seed;
};

std::string name(const Case& c);
void PrintTo(const Case& c, std::ostream* os);

std::string name(const Case& c)
{
  return toString(c.modality) + "_" + std::to_string(int(c.ga)) + "_" + toString(c.presentation) + "_" +
    toString(c.placenta);
}

void PrintTo(const Case& c, std::ostream* os)
{
  *os << name(c) << " seed " << c.seed;
}

struct Built
{
  std::unique_ptr<UteroFetalPhantom> phantom;
  LabelMap labels;
  TriangleMesh envelope;
};

const Built& build(const Case& c)
{
  static std::map<std::string, Built> cache;
  auto it = cache.find(name(c));
  if (it != cache.end())
  {
    return it->second;
  }
  Built b;
  PhantomParameters p;
  p.gestationalAgeWeeks = c.ga;
  p.modality = c.modality;
  p.presentation = c.presentation;
  p.placenta = c.placenta;
  p.seed = c.seed;
  b.phantom = std::make_unique<UteroFetalPhantom>(p);
  b.labels = rasterizeLabels(*b.phantom, b.phantom->acquisitionGeometry());
  ImplicitMeshOptions o;
  o.spacing = std::clamp(b.phantom->biometry().biparietalDiameter / 60.0, 0.1, 1.0);
  const UteroFetalPhantom* ph = b.phantom.get();
  b.envelope = meshImplicitFunction([ph](const Eigen::Vector3d& x) { return ph->fetalEnvelope(x); },
    ph->fetusBounds(), o);
  return cache.emplace(name(c), std::move(b)).first->second;
}

// The cut of a closed mesh by a plane: the loop that encloses `center` with the largest area.
struct Loop
{
  double perimeter = 0, area = 0, widthAlong = 0;
};

Loop crossSection(const TriangleMesh& mesh, const Eigen::Vector3d& center, const Eigen::Vector3d& normal,
  const Eigen::Vector3d& widthAxis)
{
  vtkNew<vtkPlane> plane;
  plane->SetOrigin(center.data());
  plane->SetNormal(normal.data());
  vtkNew<vtkCutter> cutter;
  cutter->SetCutFunction(plane);
  cutter->SetInputData(toPolyData(mesh));
  vtkNew<vtkStripper> stripper;
  stripper->SetInputConnection(cutter->GetOutputPort());
  stripper->JoinContiguousSegmentsOn();
  stripper->Update();
  vtkPolyData* out = stripper->GetOutput();
  const Eigen::Vector3d e1 = widthAxis.normalized();
  const Eigen::Vector3d e2 = normal.normalized().cross(e1);
  Loop best;
  vtkIdType n;
  const vtkIdType* ids;
  auto lines = out->GetLines();
  lines->InitTraversal();
  while (lines->GetNextCell(n, ids))
  {
    std::vector<Eigen::Vector2d> q;
    for (vtkIdType k = 0; k < n; ++k)
    {
      double x[3];
      out->GetPoint(ids[k], x);
      const Eigen::Vector3d d = Eigen::Vector3d(x[0], x[1], x[2]) - center;
      q.emplace_back(d.dot(e1), d.dot(e2));
    }
    if (q.size() < 3 || (q.front() - q.back()).norm() > 1e-6)
    {
      continue; // not closed
    }
    double area = 0, per = 0, lo = 1e300, hi = -1e300;
    bool inside = false;
    for (std::size_t k = 0; k + 1 < q.size(); ++k)
    {
      const auto& a = q[k];
      const auto& b = q[k + 1];
      area += 0.5 * (a.x() * b.y() - b.x() * a.y());
      per += (b - a).norm();
      lo = std::min(lo, a.x());
      hi = std::max(hi, a.x());
      if ((a.y() > 0) != (b.y() > 0) && 0 < a.x() + (b.x() - a.x()) * (0 - a.y()) / (b.y() - a.y()))
      {
        inside = !inside;
      }
    }
    if (inside && std::abs(area) > best.area)
    {
      best = { per, std::abs(area), hi - lo };
    }
  }
  return best;
}

double labelVolumeMl(const LabelMap& labels, std::initializer_list<Tissue> tissues)
{
  std::set<LabelValue> want;
  for (Tissue t : tissues)
  {
    want.insert(labelOf(t));
  }
  std::size_t n = 0;
  for (LabelValue v : labels.data)
  {
    n += want.count(v);
  }
  return n * labels.geometry.voxelVolume() / 1000.0;
}

class PhantomBiometry : public ::testing::TestWithParam<Case>
{
};
} // namespace

static void checkHeadAndAbdomen(const Case& param, const Built& b)
{
  SCOPED_TRACE("head and abdomen");
  const FetalFrame fr = b.phantom->fetalFrame();
  const FetalBiometry& bio = b.phantom->biometry();
  const Loop head = crossSection(b.envelope, fr.headCenter, fr.headAxes.col(2), fr.headAxes.col(0));
  EXPECT_NEAR(head.widthAlong, bio.biparietalDiameter, 0.05 * bio.biparietalDiameter) << "BPD";
  EXPECT_NEAR(head.perimeter, bio.headCircumference, 0.05 * bio.headCircumference) << "HC";
  const Loop waist = crossSection(b.envelope, fr.abdomenCenter, fr.trunkAxes.col(2), fr.trunkAxes.col(0));
  EXPECT_NEAR(waist.perimeter, bio.abdominalCircumference, 0.05 * bio.abdominalCircumference) << "AC";
  const double fl = 0.5 * ((fr.hip[0] - fr.knee[0]).norm() + (fr.hip[1] - fr.knee[1]).norm());
  EXPECT_NEAR(fl, bio.femurLength, 0.05 * bio.femurLength) << "FL";
  if (bio.hadlock)
  {
    // The standards the targets come from, evaluated here, not taken from the phantom.
    const double ga = param.ga;
    EXPECT_NEAR(head.widthAlong, growth::biparietalDiameterMm(ga), 0.05 * growth::biparietalDiameterMm(ga));
    EXPECT_NEAR(head.perimeter, growth::headCircumferenceMm(ga), 0.05 * growth::headCircumferenceMm(ga));
    EXPECT_NEAR(waist.perimeter, growth::abdominalCircumferenceMm(ga), 0.05 * growth::abdominalCircumferenceMm(ga));
    EXPECT_NEAR(fl, growth::femurLengthMm(ga), 0.05 * growth::femurLengthMm(ga));
  }
}

static void checkWeightOrCrownRump(const Case& param, const Built& b)
{
  SCOPED_TRACE("weight or CRL");
  const double ga = param.ga;
  const MeshProperties p = computeMeshProperties(b.envelope);
  ASSERT_TRUE(p.closed);
  if (ga >= 14)
  {
    const double grams = p.signedVolume / 1000.0 * growth::fetalDensityGPerMl;
    EXPECT_NEAR(grams, growth::fetalWeightG(ga), 0.05 * growth::fetalWeightG(ga)) << "weight";
  }
  else
  {
    const FetalFrame fr = b.phantom->fetalFrame();
    // The crown and rump are extreme points of the body: on its surface.
    EXPECT_LT(std::abs(b.phantom->fetalEnvelope(fr.crown)), 0.05 * growth::crownRumpLengthMm(ga));
    EXPECT_NEAR((fr.crown - fr.rump).norm(), growth::crownRumpLengthMm(ga), 0.05 * growth::crownRumpLengthMm(ga))
      << "CRL";
  }
}

static void checkFluidSacAndPlacenta(const Case& param, const Built& b)
{
  SCOPED_TRACE("fluid, sac, placenta");
  const double ga = param.ga;
  if (param.modality == Modality::MRI)
  {
    const double afv = labelVolumeMl(b.labels, { Tissue::AmnioticFluid });
    EXPECT_NEAR(afv, growth::amnioticFluidVolumeMl(ga), 0.05 * growth::amnioticFluidVolumeMl(ga)) << "AFV";
  }
  else
  {
    const double sac = labelVolumeMl(b.labels, { Tissue::AmnioticFluid, Tissue::FetalBody }) * 1000.0;
    const double msd = std::cbrt(6.0 * sac / M_PI);
    EXPECT_NEAR(msd, growth::meanSacDiameterMm(ga), 0.05 * growth::meanSacDiameterMm(ga)) << "MSD";
  }
  // Placental thickness: its extent along the wall normal, outwards from its fetal surface.
  const auto [site, normal] = b.phantom->placentaInsertion();
  double inside = 0;
  const double step = 0.02;
  for (double t = 0; t < 80; t += step)
  {
    inside += b.phantom->regionFunction(Tissue::Placenta, site + (t + 0.5 * step) * normal) < 0 ? step : 0;
  }
  EXPECT_NEAR(inside, growth::placentalThicknessMm(ga), 0.05 * growth::placentalThicknessMm(ga)) << "placenta";
}

static void checkNesting(const Case& param, const Built& b)
{
  SCOPED_TRACE("nesting");
  // The fetus and its organs on a fine isotropic grid (the acquisition's 4 mm slices are coarser
  // than the tissue between an eye and the skin).
  ImageGeometry fine;
  const Box3 box = b.phantom->fetusBounds();
  const double h = param.modality == Modality::MRI ? 1.0 : 0.3;
  fine.spacing = Eigen::Vector3d::Constant(h);
  fine.origin = box.lo;
  for (int d = 0; d < 3; ++d)
  {
    fine.size[d] = static_cast<int>(box.size()[d] / h);
  }
  const LabelMap L = rasterizeLabels(*b.phantom, fine);
  const auto& n = L.geometry.size;
  std::set<LabelValue> fetal;
  for (Tissue t : { Tissue::FetalBody, Tissue::FetalBrain, Tissue::CerebrospinalFluid, Tissue::Spine, Tissue::Eyes,
         Tissue::Lungs, Tissue::Heart, Tissue::Stomach, Tissue::UrinaryBladder })
  {
    fetal.insert(labelOf(t));
  }
  std::set<LabelValue> intrauterine = fetal;
  for (Tissue t : { Tissue::AmnioticFluid, Tissue::Placenta, Tissue::UmbilicalCord, Tissue::UterineWall, Tissue::Endometrium })
  {
    intrauterine.insert(labelOf(t));
  }
  std::size_t organLeaks = 0, fetalLeaks = 0, fetal6 = 0;
  std::map<std::pair<int, int>, int> leaks;
  for (int k = 1; k + 1 < n[2]; ++k)
    for (int j = 1; j + 1 < n[1]; ++j)
      for (int i = 1; i + 1 < n[0]; ++i)
      {
        const LabelValue v = L.at(i, j, k);
        if (!fetal.count(v))
        {
          continue;
        }
        fetal6 += v == labelOf(Tissue::FetalBody);
        const LabelValue nb[6] = { L.at(i - 1, j, k), L.at(i + 1, j, k), L.at(i, j - 1, k), L.at(i, j + 1, k),
          L.at(i, j, k - 1), L.at(i, j, k + 1) };
        for (LabelValue w : nb)
        {
          if (v != labelOf(Tissue::FetalBody) && !fetal.count(w))
          {
            ++organLeaks; // an organ touching something outside the fetus
            leaks[{ v, w }]++;
          }
          if (!intrauterine.count(w))
          {
            ++fetalLeaks; // the fetus touching the mother outside the uterus
          }
        }
      }
  EXPECT_GT(fetal6, 0u);
  std::string which;
  for (const auto& [pair, count] : leaks)
  {
    which += " " + std::to_string(pair.first) + "->" + std::to_string(pair.second) + " x" + std::to_string(count);
  }
  EXPECT_EQ(organLeaks, 0u) << which;
  EXPECT_EQ(fetalLeaks, 0u);
}

static void checkLandmarks(const Built& b)
{
  SCOPED_TRACE("landmarks");
  const LandmarkSet lm = b.phantom->landmarks();
  ASSERT_EQ(lm.size(), 3u);
  EXPECT_EQ(lm[0].label, landmark_names::RightFemoralHead);
  EXPECT_LT(lm[0].position[0], lm[1].position[0]); // right is -L
  const double interFemoral = (lm[0].position - lm[1].position).norm();
  EXPECT_GT(interFemoral, 150);
  EXPECT_LT(interFemoral, 200);
  EXPECT_GT(lm[2].position[2], lm[0].position[2] + 100); // L3/L4 well above the hips
  EXPECT_GT(lm[2].position[1], lm[0].position[1]);       // and posterior
}

// One test per phantom: building it is the expensive part, and ctest runs each test alone.
TEST_P(PhantomBiometry, MeetsTheGrowthStandards)
{
  const Built& b = build(GetParam());
  checkHeadAndAbdomen(GetParam(), b);
  checkWeightOrCrownRump(GetParam(), b);
  checkFluidSacAndPlacenta(GetParam(), b);
  checkNesting(GetParam(), b);
  checkLandmarks(b);
}

INSTANTIATE_TEST_SUITE_P(Phantoms, PhantomBiometry,
  ::testing::Values(Case{ 32, Modality::MRI, Presentation::Cephalic, PlacentaSite::Anterior, 1 },
    Case{ 38, Modality::MRI, Presentation::Breech, PlacentaSite::Fundal, 2 },
    Case{ 26, Modality::MRI, Presentation::Transverse, PlacentaSite::Posterior, 3 },
    Case{ 12, Modality::Ultrasound, Presentation::Cephalic, PlacentaSite::Anterior, 1 },
    Case{ 8, Modality::Ultrasound, Presentation::Breech, PlacentaSite::Posterior, 4 }),
  [](const ::testing::TestParamInfo<Case>& param) { return name(param.param); });

TEST(Phantom, TruthSurfacesDoNotCrossThemselves)
{
  // The exact surfaces `gravida phantom` writes are the truth of every later check (`gravida
  // check` runs CGAL's self-intersection test on the meshes of a model folder). The 32-week
  // placenta and brain have thin parts (the placenta's rim, the brain's folds) where the
  // projection onto the zero set carried triangles through others, which the fold test between
  // neighbours did not see: before the crossing restore, 73 and 2 crossing pairs (CGAL).
  const Built& b = build(Case{ 32, Modality::MRI, Presentation::Cephalic, PlacentaSite::Anterior, 1 });
  for (Tissue t : { Tissue::Placenta, Tissue::FetalBrain })
  {
    const TriangleMesh m = b.phantom->regionMesh(t);
    const MeshProperties p = computeMeshProperties(m);
    EXPECT_TRUE(p.closed && p.manifold) << "label " << labelOf(t);
    const SelfIntersectionReport r = selfIntersections(m);
    EXPECT_TRUE(r.checked) << "label " << labelOf(t);
    EXPECT_EQ(r.crossingTriangles.size(), 0u) << "label " << labelOf(t);
    // Only corners near a crossing went back to the grid's interpolation: nearly every vertex
    // is on the exact surface.
    std::size_t off = 0;
    for (const auto& q : m.points)
    {
      off += std::abs(b.phantom->regionFunction(t, q)) > 1e-4 ? 1 : 0;
    }
    EXPECT_LT(off, m.points.size() / 100) << "label " << labelOf(t) << ": " << off << " of " << m.points.size();
  }
}

TEST(Phantom, SameSeedSameLabelsOtherSeedOtherLabels)
{
  PhantomParameters p;
  p.gestationalAgeWeeks = 10;
  p.modality = Modality::Ultrasound;
  const UteroFetalPhantom a(p), b(p);
  p.seed = 7;
  const UteroFetalPhantom c(p);
  const ImageGeometry g = a.acquisitionGeometry();
  ImageGeometry coarse = g;
  coarse.spacing *= 2;
  for (int d = 0; d < 3; ++d)
    coarse.size[d] = g.size[d] / 2;
  const LabelMap la = rasterizeLabels(a, coarse), lb = rasterizeLabels(b, coarse), lc = rasterizeLabels(c, coarse);
  EXPECT_EQ(la.data, lb.data);
  EXPECT_NE(la.data, lc.data);
  const IntensityImage ia = synthesizeImage(a, la), ib = synthesizeImage(b, lb);
  EXPECT_EQ(ia.data, ib.data);
}

TEST(Phantom, RejectsGestationalAgesOutsideTheRange)
{
  PhantomParameters p;
  p.gestationalAgeWeeks = 7.5;
  EXPECT_THROW(UteroFetalPhantom{ p }, std::invalid_argument);
  p.gestationalAgeWeeks = 41;
  EXPECT_THROW(UteroFetalPhantom{ p }, std::invalid_argument);
}
