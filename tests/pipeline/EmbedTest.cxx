// First-trimester models end to end: a 12-week ultrasound phantom placed into the built-in body
// and into the same body read back as a user mesh (metres, Y up); bad input refused; the picture
// compared with its stored baseline (an image test: run under xvfb-run).
#include "CliRun.h"
#include "LandmarkIO.h"
#include "MeshIO.h"
#include "TestSupport.h"
#include "TriangleMesh.h"
#include "TriangleMeshDistance.h"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace gravida;

namespace
{
using gravida::testing::gravidaRun;

fs::path scratch(const std::string& name)
{
  return gravida::testing::scratchPath("embed", name);
}

nlohmann::json readJson(const fs::path& file)
{
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

// The 12 WA ultrasound phantom with its exact surfaces, made once for all tests.
const fs::path& ufu12()
{
  static const fs::path dir = []
  {
    const fs::path d = scratch("us12");
    const auto r = gravidaRun("phantom --ga 12 --modality us -o " + d.string());
    EXPECT_EQ(r.code, 0) << r.err;
    return d;
  }();
  return dir;
}

const fs::path& embeddedDefault()
{
  static const fs::path dir = []
  {
    const fs::path d = scratch("embed-default");
    const auto r = gravidaRun("embed --ufu " + ufu12().string() + " -o " + d.string());
    EXPECT_EQ(r.code, 0) << r.err << r.out;
    return d;
  }();
  return dir;
}

// Fraction of pixels that differ by more than `tolerance` (0-255) in some channel; 1 if the
// sizes differ.
double differingPixels(const fs::path& a, const fs::path& b, int tolerance)
{
  vtkNew<vtkPNGReader> ra, rb;
  ra->SetFileName(a.string().c_str());
  rb->SetFileName(b.string().c_str());
  ra->Update();
  rb->Update();
  vtkImageData* ia = ra->GetOutput();
  vtkImageData* ib = rb->GetOutput();
  int da[3], db[3];
  ia->GetDimensions(da);
  ib->GetDimensions(db);
  if (da[0] != db[0] || da[1] != db[1] ||
      ia->GetNumberOfScalarComponents() != ib->GetNumberOfScalarComponents())
  {
    return 1.0;
  }
  const int comps = ia->GetNumberOfScalarComponents();
  const auto* pa = static_cast<const unsigned char*>(ia->GetScalarPointer());
  const auto* pb = static_cast<const unsigned char*>(ib->GetScalarPointer());
  std::size_t differ = 0;
  const std::size_t n = std::size_t(da[0]) * std::size_t(da[1]);
  for (std::size_t i = 0; i < n; ++i)
  {
    for (int c = 0; c < std::min(comps, 3); ++c)
    {
      if (std::abs(int(pa[i * comps + c]) - int(pb[i * comps + c])) > tolerance)
      {
        ++differ;
        break;
      }
    }
  }
  return double(differ) / double(n);
}
} // namespace

TEST(Embed, FirstTrimesterUnitSitsInTheBuiltInBody)
{
  const fs::path out = embeddedDefault();
  const auto report = readJson(out / "embed.json");
  const auto& checks = report["checks"];
  EXPECT_TRUE(checks["inside_body"].get<bool>());
  EXPECT_TRUE(checks["clear_of_skeleton"].get<bool>());
  EXPECT_GE(checks["pelvic_region_fraction"].get<double>(), 0.99);
  EXPECT_GT(checks["skin_clearance_mm"].get<double>(), 3.0);
  // The phantom's landmarks are congruent with the 167 cm body's: a rigid fit leaves nothing.
  EXPECT_LT(report["registration"]["rms_mm"].get<double>(), 1e-6);
  for (const auto& w : report["warnings"])
  {
    // Without an X display the picture is skipped; nothing else may be wrong.
    EXPECT_EQ(w.get<std::string>().rfind("no X display", 0), 0u) << w;
  }
  for (const char* f : { "body.vtp",
         "transform.tfm",
         "landmarks.mrk.json",
         "collision/ufu.vtp",
         "collision/body.vtp",
         "collision/skeleton.vtp",
         "ufu/uterine_wall.vtp",
         "ufu/fetal_body.vtp",
         "skeleton/sacrum.vtp" })
  {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  // The placed unit is the phantom's, moved rigidly: volumes kept.
  const double before =
    computeMeshProperties(readMesh(ufu12() / "truth" / "uterine_wall.vtp")).signedVolume;
  const double after =
    computeMeshProperties(readMesh(out / "ufu" / "uterine_wall.vtp")).signedVolume;
  EXPECT_NEAR(after, before, 1e-6 * before);
  const auto& ufuRep = report["representations"]["ufu"];
  EXPECT_LE(ufuRep["collision_triangles"].get<int>(), 3000);
  EXPECT_LE(report["representations"]["body"]["collision_triangles"].get<int>(), 3000);
  // Each collision model is closed and encloses every vertex of its visual model (the body's
  // with the gap between the thighs closed).
  for (const char* name : { "ufu", "body" })
  {
    const TriangleMesh collision = readMesh(out / "collision" / (std::string(name) + ".vtp"));
    EXPECT_TRUE(computeMeshProperties(collision).closed) << name;
    const TriangleMeshDistance distance(collision);
    const TriangleMesh visual = std::string(name) == "body"
      ? readMesh(out / "body.vtp")
      : readMesh(out / "ufu" / "uterine_wall.vtp");
    std::size_t outside = 0;
    for (const auto& p : visual.points)
    {
      outside += distance.signedDistance(p) > -0.5 ? 1 : 0;
    }
    EXPECT_EQ(outside, 0u) << name << ": visual vertices less than the 0.5 mm margin inside";
  }
  EXPECT_GT(report["representations"]["body"]["collision_gaps_closed_mm"].get<double>(), 0);
  // The skeleton's: one closed model per bone, few thousand triangles, around every bone (every
  // 40th vertex, by the winding number: the bones' models overlap where the bones touch).
  const TriangleMesh bones = readMesh(out / "collision" / "skeleton.vtp");
  const MeshProperties bp = computeMeshProperties(bones);
  EXPECT_TRUE(bp.closed);
  EXPECT_LE(bones.triangles.size(), 4500u);
  std::size_t outsideBones = 0, checked = 0, boneComponents = 0;
  for (const auto& entry : fs::directory_iterator(out / "skeleton"))
  {
    const TriangleMesh bone = readMesh(entry.path());
    boneComponents += computeMeshProperties(bone).components; // the discs are five
    for (std::size_t i = 0; i < bone.points.size(); i += 40, ++checked)
    {
      double winding = 0;
      for (const auto& t : bones.triangles)
      {
        const Eigen::Vector3d a = bones.points[t[0]] - bone.points[i],
                              b = bones.points[t[1]] - bone.points[i],
                              c = bones.points[t[2]] - bone.points[i];
        const double la = a.norm(), lb = b.norm(), lc = c.norm();
        winding += 2 * std::atan2(a.dot(b.cross(c)),
                         la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la);
      }
      outsideBones += winding / (4 * M_PI) < 0.5 ? 1 : 0;
    }
  }
  EXPECT_GT(checked, 4000u);
  EXPECT_EQ(outsideBones, 0u);
  EXPECT_EQ(bp.components, boneComponents);
}

TEST(Embed, PictureMatchesItsBaseline)
{
  if (!std::getenv("DISPLAY"))
  {
    GTEST_SKIP() << "needs an X display (xvfb-run)";
  }
  const fs::path png = embeddedDefault() / "embed.png";
  ASSERT_TRUE(fs::exists(png));
  const fs::path baseline = fs::path(GRAVIDA_TEST_DATA) / "baselines" / "embed-12wa.png";
  if (std::getenv("GRAVIDA_UPDATE_BASELINES"))
  {
    fs::create_directories(baseline.parent_path());
    fs::copy_file(png, baseline, fs::copy_options::overwrite_existing);
  }
  ASSERT_TRUE(fs::exists(baseline))
    << "no baseline: look at " << png
    << " and, if it is right, rerun with GRAVIDA_UPDATE_BASELINES=1";
  EXPECT_LT(differingPixels(png, baseline, 40), 0.01) << "compare " << png << " with " << baseline;
}

TEST(Embed, UserBodyInMetresYUpGivesTheSamePlacement)
{
  // The built-in body as an exporter would write it: metres, +Y up, +Z front.
  const fs::path bodyDir = scratch("body");
  ASSERT_EQ(gravidaRun("body -o " + bodyDir.string()).code, 0);
  TriangleMesh body = readMesh(bodyDir / "body.vtp");
  Eigen::Matrix3d yUp;
  yUp << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  const Eigen::Affine3d toFile = Eigen::Affine3d(Eigen::Scaling(0.001) * yUp);
  for (auto& p : body.points)
  {
    p = toFile * p;
  }
  writeMesh(scratch("victoria_m_yup.obj"), body);
  LandmarkSet landmarks = readLandmarks(bodyDir / "landmarks.mrk.json");
  for (auto& l : landmarks)
  {
    l.position = toFile * l.position;
  }
  writeLandmarks(scratch("victoria_m_yup.mrk.json"), landmarks);

  const fs::path out = scratch("embed-user");
  const auto r = gravidaRun("embed --no-render --ufu " + ufu12().string() + " --body " +
                            scratch("victoria_m_yup.obj").string() + " --body-landmarks " +
                            scratch("victoria_m_yup.mrk.json").string() + " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("read as m, scaled by 1000"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("superior is +y"), std::string::npos) << r.out;
  const auto report = readJson(out / "embed.json");
  EXPECT_TRUE(report["checks"]["inside_body"].get<bool>());
  EXPECT_TRUE(report["checks"]["clear_of_skeleton"].get<bool>());
  // OBJ keeps single precision: the same placement to within a few micrometres.
  const TriangleMesh a = readMesh(embeddedDefault() / "ufu" / "fetal_body.vtp");
  const TriangleMesh b = readMesh(out / "ufu" / "fetal_body.vtp");
  ASSERT_EQ(a.points.size(), b.points.size());
  double worst = 0;
  for (std::size_t i = 0; i < a.points.size(); ++i)
  {
    worst = std::max(worst, (a.points[i] - b.points[i]).norm());
  }
  EXPECT_LT(worst, 0.01);
}

TEST(Embed, BadInputIsRefusedWithNothingWritten)
{
  // An open body mesh.
  TriangleMesh open;
  open.points = { { 0, 0, 0 }, { 1000, 0, 0 }, { 0, 0, 1700 } };
  open.triangles = { { 0, 1, 2 } };
  writeMesh(scratch("open_body.stl"), open);
  LandmarkSet lm = readLandmarks(ufu12() / "landmarks.mrk.json");
  writeLandmarks(scratch("lm.mrk.json"), lm);
  const fs::path out1 = scratch("bad1");
  auto r =
    gravidaRun("embed --ufu " + ufu12().string() + " --body " + scratch("open_body.stl").string() +
               " --body-landmarks " + scratch("lm.mrk.json").string() + " -o " + out1.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("open_body.stl: is not closed"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out1));

  // A user body without landmarks.
  r = gravidaRun("embed --ufu " + ufu12().string() + " --body " +
                 scratch("open_body.stl").string() + " -o " + out1.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--body-landmarks"), std::string::npos) << r.err;

  // Collinear UFU landmarks.
  lm[2].position = 0.5 * (lm[0].position + lm[1].position) + Eigen::Vector3d(1e-4, 0, 0);
  writeLandmarks(scratch("collinear.mrk.json"), lm);
  r = gravidaRun("embed --ufu " + ufu12().string() + " --ufu-landmarks " +
                 scratch("collinear.mrk.json").string() + " -o " + out1.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("collinear.mrk.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("collinear"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out1));

  // A UFU folder without meshes.
  fs::create_directories(scratch("empty"));
  r = gravidaRun("embed --ufu " + scratch("empty").string() + " -o " + out1.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("holds no mesh"), std::string::npos) << r.err;
}
