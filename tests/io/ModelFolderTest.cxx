// The model folder: what one stage writes the next reads back, with the body's points in their
// order and its point data; bad folders refused naming what is missing.
#include "ModelFolder.h"
#include "AnalyticMeshes.h"
#include "IOError.h"
#include "MeshIO.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace fs = std::filesystem;
using namespace gravida;

namespace
{
WomanModel smallModel()
{
  WomanModel m;
  m.body = gravida::testing::icosphere(200, 2);
  for (std::size_t i = 0; i < m.body.points.size(); ++i)
  {
    m.bodyRegions.push_back(std::uint8_t(1 + i % 6));
  }
  std::vector<double> thickness;
  for (std::size_t i = 0; i < m.body.points.size(); ++i)
  {
    thickness.push_back(0.25 * double(i));
  }
  m.bodyScalars.emplace_back("fat_thickness_mm", thickness);
  m.ufu.push_back({ "amniotic fluid", gravida::testing::icosphere(50, 2) });
  m.ufu.push_back({ "fetal body", gravida::testing::icosphere(30, 1) });
  m.skeleton.push_back(
    { "right femur", gravida::testing::box({ -90, -10, -10 }, { -70, 10, 10 }) });
  m.ufuCollision = gravida::testing::icosphere(52, 1);
  m.landmarks = { { "RightFemoralHead", { -80, 0, 0 }, "" },
    { "LeftFemoralHead", { 80, 0, 0 }, "" },
    { "L3L4Disc", { 0, 40, 150 }, "" } };
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  t.translation() = Eigen::Vector3d(1, 2, 3);
  m.transform = t;
  m.fatOuter = gravida::testing::icosphere(200, 2);
  m.fatInner = gravida::testing::icosphere(190, 2);
  m.fatPoints = { { 0, 0, 0 }, { 10, 0, 0 }, { 0, 10, 0 }, { 0, 0, 10 }, { 10, 10, 10 } };
  m.fatTetrahedra = { { 0, 1, 2, 3 }, { 1, 2, 3, 4 } };
  return m;
}
} // namespace

TEST(ModelFolder, ABodyWithItsLandmarksIsAModelAndAMeshAloneIsNot)
{
  WomanModel m;
  m.body = gravida::testing::icosphere(300, 2);
  const fs::path alone = gravida::testing::scratchPath("modelfolder", "body-alone");
  writeModelFolder(alone, m);
  EXPECT_FALSE(isModelFolder(alone)); // body.vtp only: a folder of meshes
  m.landmarks = { { landmark_names::L3L4Disc, { 0, 40, 950 }, "" } };
  const fs::path withLandmarks = gravida::testing::scratchPath("modelfolder", "body-landmarks");
  writeModelFolder(withLandmarks, m);
  EXPECT_TRUE(isModelFolder(withLandmarks)); // as gravida body writes it
  ModelFolderReadOptions options;
  options.requireUfu = false;
  EXPECT_EQ(readModelFolder(withLandmarks, options).landmarks.size(), 1u);
}

TEST(ModelFolder, WhatIsWrittenIsReadBack)
{
  const fs::path dir = gravida::testing::scratchPath("modelfolder", "model");
  const WomanModel m = smallModel();
  writeModelFolder(dir, m);
  ASSERT_TRUE(isModelFolder(dir));
  EXPECT_TRUE(fs::exists(dir / "ufu" / "amniotic_fluid.vtp"));
  const WomanModel r = readModelFolder(dir);
  ASSERT_EQ(r.body.points.size(), m.body.points.size());
  for (std::size_t i = 0; i < m.body.points.size(); ++i)
  {
    ASSERT_LT((r.body.points[i] - m.body.points[i]).norm(), 1e-4) << i; // VTP stores floats
  }
  EXPECT_EQ(r.body.triangles, m.body.triangles);
  EXPECT_EQ(r.bodyRegions, m.bodyRegions);
  ASSERT_NE(r.findBodyScalar("fat_thickness_mm"), nullptr);
  EXPECT_EQ(*r.findBodyScalar("fat_thickness_mm"), m.bodyScalars[0].second);
  ASSERT_EQ(r.ufu.size(), 2u);
  EXPECT_EQ(r.ufu[0].name, "amniotic fluid");
  EXPECT_NE(r.findUfuTissue("fetal body"), nullptr);
  ASSERT_EQ(r.skeleton.size(), 1u);
  EXPECT_EQ(r.skeleton[0].name, "right femur");
  EXPECT_EQ(r.ufuCollision.triangles.size(), m.ufuCollision.triangles.size());
  EXPECT_TRUE(r.bodyCollision.empty());
  ASSERT_EQ(r.landmarks.size(), 3u);
  EXPECT_NEAR((r.landmarks[2].position - Eigen::Vector3d(0, 40, 150)).norm(), 0, 1e-9);
  ASSERT_TRUE(r.transform.has_value());
  EXPECT_NEAR((r.transform->translation() - Eigen::Vector3d(1, 2, 3)).norm(), 0, 1e-12);
  EXPECT_EQ(r.fatOuter.triangles.size(), m.fatOuter.triangles.size());
  EXPECT_EQ(r.fatInner.triangles.size(), m.fatInner.triangles.size());
  EXPECT_TRUE(fs::exists(dir / "fat" / "fat.vtu"));
  EXPECT_EQ(r.fatTetrahedra, m.fatTetrahedra);
  ASSERT_EQ(r.fatPoints.size(), m.fatPoints.size());
  EXPECT_NEAR((r.fatPoints[4] - Eigen::Vector3d(10, 10, 10)).norm(), 0, 1e-9);
}

TEST(ModelFolder, BadFoldersAreRefusedNamingWhatIsMissing)
{
  const fs::path dir = gravida::testing::scratchPath("modelfolder", "bad");
  fs::create_directories(dir);
  try
  {
    readModelFolder(dir);
    FAIL() << "a folder without body.vtp was read";
  }
  catch (const IOError& e)
  {
    EXPECT_NE(std::string(e.what()).find("body.vtp"), std::string::npos) << e.what();
  }
  writeMesh(dir / "body.vtp", gravida::testing::icosphere(100, 1));
  try
  {
    readModelFolder(dir);
    FAIL() << "a folder without ufu/ was read";
  }
  catch (const IOError& e)
  {
    EXPECT_NE(std::string(e.what()).find("ufu/"), std::string::npos) << e.what();
  }
  ModelFolderReadOptions noUfu;
  noUfu.requireUfu = false;
  EXPECT_NO_THROW(readModelFolder(dir, noUfu));
  // An open tissue mesh: one triangle less.
  TriangleMesh open = gravida::testing::icosphere(40, 1);
  open.triangles.pop_back();
  fs::create_directories(dir / "ufu");
  writeMesh(dir / "ufu" / "placenta.vtp", open);
  try
  {
    readModelFolder(dir);
    FAIL() << "an open UFU mesh was read";
  }
  catch (const IOError& e)
  {
    EXPECT_NE(std::string(e.what()).find("placenta.vtp"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not closed"), std::string::npos) << e.what();
  }
}
