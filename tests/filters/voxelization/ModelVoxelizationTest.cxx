// A model folder's tissues into the grid (voxelizeModel), against volumes known in closed form: the
// body, the unit's nested tissues, a bone and the fat layer as a shell (outer and inner surfaces,
// or the boundary of its tetrahedra) each hold their mesh volume minus what higher priorities
// take, within a tenth of a voxel layer over their surfaces; bad input is refused naming the part.
// And, on real data, marching-cubes surfaces of the JHU white-matter atlas (1 mm, 48 thin tracts
// that touch) voxelised on the atlas's own grid give the atlas back voxel for voxel: every voxel
// centre of a label is on the inside of that label's surface and of no other.
#include "AnalyticMeshes.h"
#include "SphericalWomanModel.h"
#include "CollisionModel.h"
#include "ImageIO.h"
#include "ModelVoxelization.h"
#include "TissueProperties.h"
#include "TissuePropertiesIO.h"
#include "TissueReconstruction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

using namespace gravida;

namespace
{
using gravida::testing::sphereAt;

const TissuePropertyTable& table()
{
  return defaultTissueProperties();
}

// Label -> voxels.
std::map<int, std::size_t> counts(const VoxelLabels& v)
{
  std::map<int, std::size_t> c;
  for (auto x : v.data)
  {
    ++c[x];
  }
  return c;
}

double area(const TriangleMesh& m)
{
  return computeMeshProperties(m).area;
}

using gravida::testing::sphericalModel;

// The cube [lo, lo + n * cell]^3 in n^3 cells, each split into the six Kuhn tetrahedra (they
// conform across cells), without the cells `skip` says.
void cubeTetrahedra(const Eigen::Vector3d& lo, double cell, int n,
  const std::function<bool(int, int, int)>& skip, std::vector<Eigen::Vector3d>& points,
  std::vector<std::array<int, 4>>& tets)
{
  auto id = [n](int i, int j, int k) { return (k * (n + 1) + j) * (n + 1) + i; };
  points.clear();
  tets.clear();
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
      {
        points.push_back(lo + cell * Eigen::Vector3d(i, j, k));
      }
  const int perms[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 }, { 2, 1, 0 } };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        if (skip(i, j, k))
        {
          continue;
        }
        for (const auto& p : perms)
        {
          int c[3] = { i, j, k };
          std::array<int, 4> t;
          t[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s)
          {
            ++c[p[s]];
            t[std::size_t(s + 1)] = id(c[0], c[1], c[2]);
          }
          tets.push_back(t);
        }
      }
}
} // namespace

TEST(ModelVoxelization, EveryTissueHoldsItsMeshVolumeLessHigherPriorities)
{
  const WomanModel m = sphericalModel();
  for (double h : { 2.0, 1.0 })
  {
    ModelVoxelizationOptions o;
    o.spacing = h;
    const VoxelModel v = voxelizeModel(m, table(), o);
    ASSERT_EQ(v.tissues.size(), 6u);
    const double voxel = v.labels.geometry.voxelVolume();
    auto volumeOf = [&](int label) { return double(counts(v.labels)[label]) * voxel; };
    auto vol = [](const TriangleMesh& x) { return signedVolume(x); };
    const double wall = vol(m.ufu[0].mesh), fluid = vol(m.ufu[1].mesh), fetus = vol(m.ufu[2].mesh),
                 bone = vol(m.skeleton[0].mesh), outer = vol(m.fatOuter), inner = vol(m.fatInner);
    // Priorities: fetal body 80 > amniotic fluid 60 > uterine wall 40 > bone 30 > fat 20 > body 10.
    struct Expect
    {
      int label;
      double volume;
      double surface; // mm^2 of the surfaces that bound what it holds
    };
    const Expect expect[] = {
      { 6, fetus, area(m.ufu[2].mesh) },
      { 4, fluid - fetus, area(m.ufu[1].mesh) + area(m.ufu[2].mesh) },
      { 2, wall - fluid, area(m.ufu[0].mesh) + area(m.ufu[1].mesh) },
      { 22, bone, area(m.skeleton[0].mesh) },
      { 21, outer - inner, area(m.fatOuter) + area(m.fatInner) },
      { 20, inner - wall - bone, area(m.fatInner) + area(m.ufu[0].mesh) + area(m.skeleton[0].mesh) },
    };
    for (const auto& e : expect)
    {
      EXPECT_NEAR(volumeOf(e.label), e.volume, 0.1 * h * e.surface)
        << "label " << e.label << " at " << h << " mm";
    }
    // The figures say the same, and nothing is lost to a note.
    for (const auto& f : v.figures)
    {
      EXPECT_TRUE(f.volumeAgrees) << f.name;
    }
    EXPECT_TRUE(v.notes.empty());
    // Air around it all: the margin of one voxel.
    EXPECT_EQ(v.labels.at(0, 0, 0), 0);
  }
}

TEST(ModelVoxelization, TheFatLayerMayBeTetrahedra)
{
  // The fat layer as the fat stage leaves it: tetrahedra of a cubic shell, 60 mm outside, 20 mm
  // cavity; the body is the same cube, a fluid-filled ball (r 8) sits in the cavity.
  WomanModel m;
  m.body = gravida::testing::box({ -30, -30, -30 }, { 30, 30, 30 });
  m.ufu.push_back({ "amniotic fluid", sphereAt({ 0, 0, 0 }, 8, 4) });
  cubeTetrahedra({ -30, -30, -30 }, 20, 3, [](int i, int j, int k) { return i == 1 && j == 1 && k == 1; },
    m.fatPoints, m.fatTetrahedra);
  const TriangleMesh boundary = tetrahedralBoundary(m.fatPoints, m.fatTetrahedra);
  ModelVoxelizationOptions o;
  o.spacing = 2;
  const VoxelModel v = voxelizeModel(m, table(), o);
  const auto c = counts(v.labels);
  const double voxel = 8;
  EXPECT_NEAR(c.at(21) * voxel, 26 * 8000.0, 0.1 * 2 * area(boundary));
  EXPECT_NEAR(c.at(20) * voxel, 8000.0 - signedVolume(m.ufu[0].mesh),
    0.1 * 2 * (6 * 400 + area(m.ufu[0].mesh)));
  EXPECT_NEAR(c.at(4) * voxel, signedVolume(m.ufu[0].mesh), 0.1 * 2 * area(m.ufu[0].mesh));
}

TEST(ModelVoxelization, RefusesBadInputNamingThePart)
{
  ModelVoxelizationOptions o;
  for (double h : { 0.0, -1.0, std::nan("") })
  {
    o.spacing = h;
    EXPECT_THROW(voxelizeModel(sphericalModel(), table(), o), std::invalid_argument) << h;
  }
  o.spacing = 2;
  auto failure = [&](const WomanModel& m) -> std::pair<std::string, std::string>
  {
    try
    {
      voxelizeModel(m, table(), o);
    }
    catch (const VoxelizationInputError& e)
    {
      return { e.part(), e.what() };
    }
    return { "", "no error" };
  };
  {
    WomanModel m = sphericalModel();
    m.ufu.push_back({ "banana", sphereAt({ 0, -40, 0 }, 5) });
    const auto [part, what] = failure(m);
    EXPECT_EQ(part, "ufu/banana");
    EXPECT_NE(what.find("'banana' is not a tissue"), std::string::npos) << what;
    EXPECT_NE(what.find("fetal body"), std::string::npos) << what; // the known ones are listed
    EXPECT_NE(what.find("subcutaneous fat"), std::string::npos) << what;
  }
  {
    WomanModel m = sphericalModel();
    m.body.triangles.pop_back();
    const auto [part, what] = failure(m);
    EXPECT_EQ(part, "body.vtp");
    EXPECT_NE(what.find("is not closed (3 boundary edges)"), std::string::npos) << what;
  }
  {
    // Two overlapping balls as one mesh: it crosses itself.
    WomanModel m = sphericalModel();
    TriangleMesh two = sphereAt({ 0, -40, 0 }, 10, 3);
    appendMesh(two, sphereAt({ 6, -40, 0 }, 10, 3));
    m.ufu[2].mesh = two;
    const auto [part, what] = failure(m);
    EXPECT_EQ(part, "ufu/fetal body");
    EXPECT_NE(what.find("crosses itself"), std::string::npos) << what;
    // Asked to, it is voxelised by its winding number: the union of the balls.
    ModelVoxelizationOptions lenient = o;
    lenient.checkSelfIntersections = false;
    const VoxelModel v = voxelizeModel(m, table(), lenient);
    EXPECT_GT(counts(v.labels)[6], 0u);
  }
  {
    // More memory than the machine has: the message says how much it would need.
    ModelVoxelizationOptions tight = o;
    tight.memoryLimit = 1 << 20;
    const auto [part, what] = [&]() -> std::pair<std::string, std::string>
    {
      try
      {
        voxelizeModel(sphericalModel(), table(), tight);
      }
      catch (const VoxelizationInputError& e)
      {
        return { e.part(), e.what() };
      }
      return { "", "no error" };
    }();
    const std::size_t need = voxelModelBytes(sphericalModel(), 2);
    EXPECT_GT(need, std::size_t(1) << 20);
    EXPECT_NE(what.find("needs"), std::string::npos) << what;
    EXPECT_NE(what.find("GB"), std::string::npos) << what;
  }
}

TEST(SelfIntersections, TwoSurfacesTouchingAtAGridNodeDoNotCross)
{
  // Marching cubes leaves two vertices at one grid node where the surface runs through it: two
  // tetrahedra meeting at a point, with a vertex each there, touch and do not cross; pushed into
  // each other they do.
  TriangleMesh m;
  auto tet = [&](const Eigen::Vector3d& apex, double s)
  {
    const int o = int(m.points.size());
    m.points.push_back(apex);
    m.points.push_back(apex + Eigen::Vector3d(s, 0, 0));
    m.points.push_back(apex + Eigen::Vector3d(0, s, 0));
    m.points.push_back(apex + Eigen::Vector3d(0, 0, s));
    for (std::array<int, 3> t : { std::array<int, 3>{ 0, 2, 1 }, { 0, 1, 3 }, { 0, 3, 2 }, { 1, 2, 3 } })
    {
      m.triangles.push_back({ o + t[0], o + t[1], o + t[2] });
    }
  };
  tet({ 0, 0, 0 }, 1);
  tet({ 0, 0, 0 }, -1);
  EXPECT_EQ(countSelfIntersections(m), 0u);
  m = {};
  tet({ 0, 0, 0 }, 1);
  tet({ 0.2, 0.2, 0.2 }, -1);
  EXPECT_GT(countSelfIntersections(m), 0u);
}

TEST(ModelVoxelization, MarchingCubesSurfacesOfARealAtlasGiveItBackVoxelForVoxel)
{
  const std::filesystem::path atlas = "/usr/share/mricron/templates/JHU-WhiteMatter-labels-1mm.nii.gz";
  if (!std::filesystem::exists(atlas))
  {
    GTEST_SKIP() << atlas << " is missing (Debian's mricron-data; scripts/install-deps.sh installs it)";
  }
  const LabelMap labels = readLabelMap(atlas);
  ReconstructionOptions ro;
  ro.method = ReconstructionMethod::MarchingCubes;
  const std::vector<TissueSurface> surfaces = reconstructTissues(labels, {}, ro);
  ASSERT_GE(surfaces.size(), 40u);
  std::vector<VoxelTissue> tissues;
  for (const auto& s : surfaces)
  {
    VoxelTissue t;
    t.label = std::uint8_t(s.label);
    t.name = "label " + std::to_string(s.label);
    t.priority = 1;
    t.meshes.push_back(s.mesh);
    tissues.push_back(std::move(t));
  }
  std::vector<VoxelTissueFigures> figures;
  const VoxelLabels v = voxelizeTissues(tissues, labels.geometry, &figures);
  std::size_t disagree = 0, labelled = 0;
  for (std::size_t i = 0; i < v.data.size(); ++i)
  {
    disagree += v.data[i] != labels.data[i];
    labelled += labels.data[i] != 0;
  }
  EXPECT_GT(labelled, 100000u);
  EXPECT_EQ(disagree, 0u) << "of " << labelled << " labelled voxels";
  // No voxel was claimed by two surfaces: what each holds is what is inside it.
  for (const auto& f : figures)
  {
    EXPECT_EQ(f.insideVoxels, f.voxels) << f.name;
    EXPECT_EQ(f.unionVoxels, f.voxels) << f.name;
  }
}
