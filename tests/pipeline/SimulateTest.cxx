// `gravida simulate` end to end on a first-trimester model (the 12-week ultrasound phantom placed
// into the built-in body): the standing model in the same layout, the same body points in the same
// order, nothing far away moved, no penetration; a BVH file with a known rotation turns the unit by
// exactly that; the time series; bad input refused with nothing written.
#include "BvhIO.h"
#include "CliRun.h"
#include "IOError.h"
#include "MeshIO.h"
#include "ModelFixtures.h"
#include "ModelFolder.h"
#include "TestSupport.h"
#include "TriangleMeshDistance.h"
#include "VolumeMeshIO.h"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace gravida;
using gravida::testing::gravidaRun;
using gravida::testing::readJson;
using gravida::testing::scratch;
using gravida::testing::model12;
using gravida::testing::standing12;

namespace
{

} // namespace

TEST(Simulate, ThroughBoneTurnsTheFullAngleAndWarns)
{
  const fs::path out = scratch("through-bone");
  const auto r = gravidaRun("simulate " + model12().string() + " --through-bone --no-render -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const auto report = readJson(out / "report.json");
  EXPECT_NEAR(report["ufu_rotation_deg"].get<double>(), 35, 1e-6);
  ASSERT_FALSE(report["uterus_inside_bone"]["end"].empty());
  for (const auto& b : report["uterus_inside_bone"]["end"])
  {
    EXPECT_GT(b["depth_mm"].get<double>(), 1.0) << b.dump();
  }
  EXPECT_NE((r.out + r.err).find("into the"), std::string::npos) << r.out << r.err;
}

TEST(Simulate, StandsAFirstTrimesterModelUp)
{
  const fs::path out = standing12();
  for (const char* f : { "body.vtp",
         "landmarks.mrk.json",
         "lattice.vtu",
         "posture.bvh",
         "report.json",
         "collision/ufu.vtp",
         "collision/body.vtp",
         "transform.tfm",
         "simulate.pvd" })
  {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  EXPECT_TRUE(fs::exists(out / "ufu" / "uterine_wall.vtp"));
  EXPECT_FALSE(fs::is_empty(out / "skeleton"));
  if (std::getenv("DISPLAY"))
  {
    EXPECT_TRUE(fs::exists(out / "simulate.png"));
  }
  const auto report = readJson(out / "report.json");
  EXPECT_TRUE(report["converged"].get<bool>()) << report.dump(2);
  EXPECT_LE(report["max_penetration_mm"].get<double>(), 0.5);
  EXPECT_GT(report["lattice"]["cells"].get<int>(), 1000);
  ASSERT_TRUE(report["lattice"].contains("bone_cover")) << report["lattice"].dump();
  EXPECT_EQ(report["lattice"]["bone_cover"]["skin_points"].get<int>() > 0,
    report["lattice"]["bone_cover"]["mm"].get<double>() == 5.0);
  EXPECT_GT(report["cg_iterations"].get<long>(), 0);
  EXPECT_TRUE(report.contains("relative_residual"));
  // The 12-week unit lies low in the pelvis: turned the full 35 degrees its uterine wall would
  // reach about 10 mm into the hip bones, so it turns as far as it stays clear of them.
  const double turned = report["ufu_rotation_deg"].get<double>();
  EXPECT_GT(turned, 10);
  EXPECT_LT(turned, 35);
  EXPECT_TRUE(report["uterus_inside_bone"]["end"].empty()) << report["uterus_inside_bone"].dump();
  EXPECT_TRUE(report["warnings"].empty()) << report["warnings"].dump();
  // Checked on the files written: no vertex of the uterine wall inside a bone.
  const TriangleMesh wall = readMesh(out / "ufu" / "uterine_wall.vtp");
  for (const auto& f : fs::directory_iterator(out / "skeleton"))
  {
    const TriangleMeshDistance bone(readMesh(f.path()));
    std::size_t inside = 0;
    for (const auto& p : wall.points)
    {
      inside += bone.signedDistance(p) < 0;
    }
    EXPECT_EQ(inside, 0u) << f.path();
  }
  for (const char* when : { "before", "after" })
  {
    for (const char* stat : { "min", "p5", "median" })
    {
      EXPECT_TRUE(report["skin_to_uterine_wall_mm"][when].contains(stat)) << when << stat;
    }
  }
  EXPECT_EQ(report["far_points_moved"].get<int>(), 0);
  // The same body points in the same order: those far from the uterus have not moved at all.
  const WomanModel before = readModelFolder(model12());
  const WomanModel after = readModelFolder(out);
  ASSERT_EQ(after.body.points.size(), before.body.points.size());
  EXPECT_EQ(after.body.triangles, before.body.triangles);
  EXPECT_EQ(after.bodyRegions, before.bodyRegions);
  const TriangleMeshDistance uterus(before.findUfuTissue("uterine wall")->mesh);
  std::size_t far = 0, moved = 0;
  double largest = 0;
  for (std::size_t i = 0; i < before.body.points.size(); ++i)
  {
    const double d = (after.body.points[i] - before.body.points[i]).norm();
    largest = std::max(largest, d);
    if (uterus.closest(before.body.points[i]).distance > 400)
    {
      ++far;
      moved += d > 1e-4; // VTP keeps floats
    }
  }
  EXPECT_GT(far, 10000u);
  EXPECT_EQ(moved, 0u);
  EXPECT_GT(largest, 5.0);
  // The skeleton and landmarks stay.
  ASSERT_EQ(after.landmarks.size(), before.landmarks.size());
  EXPECT_LT((after.landmarks[0].position - before.landmarks[0].position).norm(), 1e-9);
  // The time series: 4 frames and the last one, three parts each.
  const VolumeMesh lattice = readVolumeMesh(out / "lattice.vtu");
  EXPECT_EQ(int(lattice.cells.size()), report["lattice"]["cells"].get<int>());
  EXPECT_EQ(report["frames"].get<int>(), 5);
  EXPECT_TRUE(fs::exists(out / "frames" / "body_004.vtp"));
  EXPECT_TRUE(fs::exists(out / "frames" / "lattice_004.vtu"));
}

TEST(Simulate, ABvhFileWithAKnownRotationTurnsTheUnitByIt)
{
  const WomanModel model = readModelFolder(model12());
  Eigen::Vector3d right = Eigen::Vector3d::Zero(), left = Eigen::Vector3d::Zero();
  for (const auto& l : model.landmarks)
  {
    if (l.label == "RightFemoralHead")
    {
      right = l.position;
    }
    else if (l.label == "LeftFemoralHead")
    {
      left = l.position;
    }
  }
  // 20 degrees about the femoral-head axis in 11 frames, written as a user would.
  const fs::path bvh = scratch("turn20.bvh");
  writeBvh(bvh, rotationAboutAxisMotion(right, left, 20, 11, 0.05));
  const fs::path out = scratch("bvh20");
  const auto r = gravidaRun("simulate " + model12().string() + " --no-render --bvh " +
                            bvh.string() + " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const WomanModel turned = readModelFolder(out);
  const Eigen::Vector3d c = 0.5 * (right + left);
  const Eigen::Matrix3d R =
    Eigen::AngleAxisd(20 * M_PI / 180, (left - right).normalized()).toRotationMatrix();
  const auto& a = model.findUfuTissue("uterine wall")->mesh.points;
  const auto& b = turned.findUfuTissue("uterine wall")->mesh.points;
  ASSERT_EQ(a.size(), b.size());
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); i += 97)
  {
    worst = std::max(worst, (b[i] - (c + R * (a[i] - c))).norm());
  }
  EXPECT_LT(worst, 1e-3); // the BVH keeps 6 decimals of degrees, VTP floats
  EXPECT_NEAR(readJson(out / "report.json")["ufu_rotation_deg"].get<double>(), 20, 1e-3);
}

TEST(Simulate, BadInputIsRefusedAndNothingIsWritten)
{
  const std::string model = model12().string();
  auto refused = [&](const std::string& args, const std::string& what)
  {
    const fs::path out = scratch("refused");
    fs::remove_all(out);
    const auto r = gravidaRun("simulate " + args + " --no-render -o " + out.string());
    EXPECT_EQ(r.code, 1) << args << "\n" << r.out;
    EXPECT_NE(r.err.find(what), std::string::npos) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out / "body.vtp")) << args;
    EXPECT_FALSE(fs::exists(out / "report.json")) << args;
  };
  refused(model + " --poisson 0.5", "Poisson ratio");
  refused(model + " --poisson -0.1", "Poisson ratio");
  refused(model + " --young 0", "Young's modulus");
  refused(model + " --time-step 0", "time step");
  refused(model + " --cell -5", "cell size");
  const fs::path bad = scratch("bad.bvh");
  std::ofstream(bad) << "HIERARCHY\nROOT A\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Zrotation Xrotation\n";
  refused(model + " --bvh " + bad.string(), "bad.bvh: line 5");
  const fs::path empty = scratch("empty-model");
  fs::create_directories(empty);
  refused(empty.string(), "body.vtp");
  refused((scratch("nowhere")).string(), "nowhere");
  // A model whose UFU has no collision model.
  const fs::path partial = scratch("partial-model");
  fs::remove_all(partial);
  fs::copy(model12(), partial, fs::copy_options::recursive);
  fs::remove(partial / "collision" / "ufu.vtp");
  refused(partial.string(), "collision/ufu.vtp");
}
