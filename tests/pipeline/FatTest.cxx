// `gravida fat` (pipeline/FatCommand.cxx) end to end on the 12-week model (supine, from embed)
// and on that model stood up (from simulate): the layout (body.vtp the outer skin with fat_thickness_mm, fat/inner.vtp the
// input body point for point, fat/outer.vtp the same points in the same order, fat/fat.vtu), the
// volume between the skins against a prism sum over the triangles (independent of the
// tetrahedra) and the tetrahedra within 1 % of it, the default linea alba holding the midline
// between two pockets, the layer sagging down standing, a lying model stood up with its fat (the
// inner surface is the skin gravida simulate stands up); bad input refused with nothing written.
#include "CliRun.h"
#include "MeshIO.h"
#include "ModelFixtures.h"
#include "VolumeMeshIO.h"

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <algorithm>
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

const std::string strokes = std::string(GRAVIDA_SOURCE_DIR) + "/examples/fat/belly.strokes.json";

void writeText(const fs::path& file, const std::string& text)
{
  std::ofstream(file) << text;
}
} // namespace

TEST(FatCli, SupineLayerKeepsTheLayoutAndHoldsItsVolume)
{
  const fs::path out = scratch("fat12");
  const auto r = gravidaRun("fat " + model12().string() + " --strokes " + strokes +
                            " --settle --no-render -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const TriangleMesh body = readMesh(model12() / "body.vtp");
  const TriangleMesh inner = readMesh(out / "fat" / "inner.vtp");
  const TriangleMesh outer = readMesh(out / "fat" / "outer.vtp");
  const TriangleMesh skin = readMesh(out / "body.vtp");
  ASSERT_EQ(inner.points, body.points);
  ASSERT_EQ(outer.points.size(), body.points.size());
  ASSERT_EQ(outer.triangles, body.triangles);
  ASSERT_EQ(skin.points, outer.points);
  const VolumeMesh tets = readVolumeMesh(out / "fat" / "fat.vtu");
  EXPECT_EQ(tets.type, VolumeMesh::CellType::Tetrahedron);
  const auto report = readJson(out / "report.json");
  EXPECT_EQ(report["tetrahedra"].get<std::size_t>(), tets.cells.size());
  EXPECT_TRUE(report["settled"].get<bool>());
  EXPECT_TRUE(report["settle"]["converged"].get<bool>());
  EXPECT_EQ(report["posture"], "supine");
  EXPECT_EQ(report["no_fat"]["source"], "default");
  // The volume between the skins as prisms over the triangles: the mean of the inner and outer
  // areas times the mean lift along the triangle's normal.
  double prisms = 0;
  for (const auto& t : body.triangles)
  {
    const auto& a = body.points[std::size_t(t[0])];
    const auto& b = body.points[std::size_t(t[1])];
    const auto& c = body.points[std::size_t(t[2])];
    // The lift across the triangle (along its normal), at its three corners.
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    double thick = 0;
    for (int k = 0; k < 3; ++k)
    {
      const auto v = std::size_t(t[std::size_t(k)]);
      thick += (outer.points[v] - body.points[v]).dot(n) / 3;
    }
    const auto& a1 = outer.points[std::size_t(t[0])];
    const auto& b1 = outer.points[std::size_t(t[1])];
    const auto& c1 = outer.points[std::size_t(t[2])];
    // The mean of the two faces' areas: exact to O(t^3) for a spherical shell.
    prisms += 0.25 * ((b - a).cross(c - a).norm() + (b1 - a1).cross(c1 - a1).norm()) * thick;
  }
  const double ml = report["fat_volume_ml"].get<double>();
  EXPECT_GT(ml, 20.0);
  EXPECT_NEAR(ml, prisms / 1000, 0.05 * ml);
  EXPECT_NEAR(report["tetrahedra_volume_ml"].get<double>(), ml, 0.01 * ml);
  EXPECT_GT(report["min_dihedral_deg"].get<double>(), 0.0);
  EXPECT_GT(report["bridged_points"].get<int>(), 0); // the linea alba crosses the strokes
  // The two lower-belly strokes (x = -20 and +20, radius 40) reach the midline, where the
  // default linea alba holds the skin: no fat on its row of vertices but the 0.1 mm bridge that
  // keeps the layer one sheet under the line (FatVolume::bridgedPoints), fat on the next rows.
  int midline = 0, beside = 0;
  for (std::size_t v = 0; v < body.points.size(); ++v)
  {
    const Eigen::Vector3d& p = body.points[v];
    if (p.y() < -90 && p.z() > 930 && p.z() < 990)
    {
      const double t = (outer.points[v] - p).norm();
      if (std::abs(p.x()) < 2) // the built-in body's vertices lie every 4 mm: one row
      {
        EXPECT_TRUE(t == 0.0 || std::abs(t - 0.1) < 1e-6) << p.transpose() << ": " << t;
        ++midline;
      }
      else if (std::abs(p.x()) > 3 && std::abs(p.x()) < 8)
      {
        EXPECT_GT(t, 1.0) << p.transpose();
        ++beside;
      }
    }
  }
  EXPECT_GT(midline, 3);
  EXPECT_GT(beside, 6);
}

TEST(FatCli, StandingLayerSagsDown)
{
  const fs::path out = scratch("fat12-standing");
  const auto r = gravidaRun("fat " + standing12().string() + " --strokes " + strokes +
                            " --settle --no-render -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const auto report = readJson(out / "report.json");
  EXPECT_EQ(report["posture"], "standing");
  EXPECT_EQ(report["model_posture"], "standing");
  EXPECT_GT(report["no_fat"]["marked_vertices"].get<int>(), 100);
  const auto shift = report["layer_centroid_shift_mm"];
  EXPECT_LT(shift[2].get<double>(), -0.01) << shift.dump();
  EXPECT_LT(std::abs(shift[0].get<double>()), std::abs(shift[2].get<double>()));
  EXPECT_TRUE(report["warnings"].empty()) << report["warnings"].dump();
}

TEST(FatCli, ALyingModelStoodUpCarriesTheFatWithTheAbdominalWall)
{
  // --posture standing on the lying model runs the posture simulation: the fat's inner surface is
  // then the skin gravida simulate stands up (the same defaults), vertex for vertex.
  const fs::path out = scratch("fat12-stood");
  const auto r = gravidaRun("fat " + model12().string() + " --posture standing --strokes " +
                            strokes + " --settle --no-render -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const TriangleMesh inner = readMesh(out / "fat" / "inner.vtp");
  const TriangleMesh standing = readMesh(standing12() / "body.vtp");
  const TriangleMesh lying = readMesh(model12() / "body.vtp");
  ASSERT_EQ(inner.points.size(), standing.points.size());
  double apart = 0, moved = 0;
  for (std::size_t i = 0; i < inner.points.size(); ++i)
  {
    apart = std::max(apart, (inner.points[i] - standing.points[i]).norm());
    moved = std::max(moved, (standing.points[i] - lying.points[i]).norm());
  }
  EXPECT_GT(moved, 5.0);
  EXPECT_LT(apart, 1e-3);
  const auto report = readJson(out / "report.json");
  EXPECT_EQ(report["posture"], "standing");
  EXPECT_EQ(report["model_posture"], "supine");
  ASSERT_TRUE(report.contains("stood_up"));
  EXPECT_GT(report["stood_up"]["ufu_rotation_deg"].get<double>(), 10.0);
  EXPECT_LT(report["layer_centroid_shift_mm"][2].get<double>(), -0.01);
  EXPECT_NEAR(report["tetrahedra_volume_ml"].get<double>(), report["fat_volume_ml"].get<double>(),
    0.01 * report["fat_volume_ml"].get<double>());
}

TEST(FatCli, BadInputIsRefusedWithNothingWritten)
{
  const fs::path dir = scratch("fat-bad");
  fs::create_directories(dir);
  writeText(dir / "far.json",
    R"({"version": 1, "strokes": [{"points": [[0, -400, 1000]], "radius_mm": 30, "depth_mm": 5}]})");
  writeText(dir / "negative.json",
    R"({"version": 1, "strokes": [{"points": [[0, -100, 1000]], "radius_mm": -3, "depth_mm": 5}]})");
  writeText(dir / "broken.json", R"({"version": 1, "strokes": [)");
  writeText(dir / "marks.json", R"({"version": 1, "points": [[0, 0]]})");
  struct Case
  {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
    { "--strokes " + (dir / "missing.json").string(), "missing.json" },
    { "--strokes " + (dir / "broken.json").string(), "broken.json" },
    { "--strokes " + (dir / "negative.json").string(), "radius_mm" },
    { "--strokes " + (dir / "far.json").string(), "strokes[0].points[0]" },
    // ... and says what usually puts a stroke off the skin: strokes drawn on the body at rest.
    { "--strokes " + (dir / "far.json").string(), "--strokes-on-rest-body" },
    { "--strokes " + strokes + " --no-fat " + (dir / "marks.json").string(), "marks.json" },
    { "--strokes " + strokes + " --poisson 0.5", "oisson" },
  };
  for (const auto& c : cases)
  {
    const fs::path out = dir / "out";
    const auto r = gravidaRun("fat " + model12().string() + " " + c.args + " --no-render -o " +
                              out.string());
    EXPECT_EQ(r.code, 1) << c.args << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
}
