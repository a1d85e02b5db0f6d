// The gprMax export read back two ways: by the HDF5 library (readGprMaxGeometry) and by h5dump,
// the HDF5 project's own tool, whose text shows the C order gprMax (numpy) sees: /data[i][j][k]
// is the voxel at x = i, y = j, z = k, air -1, each tissue the index of its line in materials.txt.
#include "GprMaxIO.h"
#include "IOError.h"
#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace fs = std::filesystem;
using namespace gravida;

namespace
{
fs::path scratch(const std::string& name)
{
  const fs::path p = gravida::testing::scratchPath("gprmax", name);
  fs::remove_all(p);
  return p;
}

ImageVolume<std::uint8_t> sampleGrid()
{
  ImageGeometry g;
  g.size = { 3, 4, 5 };
  g.spacing = Eigen::Vector3d(2, 1.5, 0.5);
  g.origin = Eigen::Vector3d(-10, 20, 5);
  ImageVolume<std::uint8_t> v(g, 0);
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 3; ++i)
      {
        const int c = (i + 2 * j + 3 * k) % 4; // 0 air, then labels 20, 4, 6
        v.at(i, j, k) = std::uint8_t(c == 0 ? 0 : c == 1 ? 20 : c == 2 ? 4 : 6);
      }
  return v;
}

const std::vector<GprMaxMaterial> sampleMaterials = {
  { 4, "amniotic fluid", 97.3, 2.07, 1, 0, {} },
  { 6, "fetal body {x}", 72.2, 0.688, 1, 0, {} },
  { 20, "maternal: body", 72.2, 0.688, 1, 0, {} },
};

std::string slurp(const fs::path& f)
{
  std::ifstream in(f);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::int16_t expectedIndex(std::uint8_t label)
{
  return label == 0 ? -1 : label == 4 ? 0 : label == 6 ? 1 : 2;
}
} // namespace

TEST(GprMaxIO, TheGeometryReadsBackThroughTheHdf5Library)
{
  const fs::path dir = scratch("read");
  const auto grid = sampleGrid();
  writeGprMaxModel(dir, grid, sampleMaterials, 64e6);
  Eigen::Vector3d d;
  const ImageVolume<std::int16_t> back = readGprMaxGeometry(dir / "model.h5", &d);
  ASSERT_EQ(back.geometry.size, grid.geometry.size);
  EXPECT_NEAR(d.x(), 0.002, 1e-15);
  EXPECT_NEAR(d.y(), 0.0015, 1e-15);
  EXPECT_NEAR(d.z(), 0.0005, 1e-15);
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 3; ++i)
      {
        EXPECT_EQ(back.at(i, j, k), expectedIndex(grid.at(i, j, k))) << i << " " << j << " " << k;
      }
  // One line per material in index order, names without spaces, ':' or braces.
  const std::string materials = slurp(dir / "materials.txt");
  EXPECT_EQ(materials,
    "#material: 97.3 2.07 1 0 amniotic_fluid\n"
    "#material: 72.2 0.688 1 0 fetal_body_x\n"
    "#material: 72.2 0.688 1 0 maternal_body\n");
  // The input: the domain holds the geometry and ten cells round it, the same cells.
  const std::string in = slurp(dir / "model.in");
  EXPECT_NE(in.find("#domain: 0.046 0.036 0.0125\n"), std::string::npos) << in;
  EXPECT_NE(in.find("#dx_dy_dz: 0.002 0.0015 0.0005\n"), std::string::npos) << in;
  EXPECT_NE(in.find("#geometry_objects_read: 0.02 0.015 0.005 model.h5 materials.txt\n"), std::string::npos) << in;
  EXPECT_NE(in.find("#time_window: "), std::string::npos) << in;
}

TEST(GprMaxIO, H5dumpSeesTheDatasetInCOrder)
{
#ifndef GRAVIDA_H5DUMP
  GTEST_SKIP() << "h5dump not found (Debian's hdf5-tools; scripts/install-deps.sh installs it)";
#else
  const fs::path dir = scratch("h5dump");
  const auto grid = sampleGrid();
  writeGprMaxModel(dir, grid, sampleMaterials, 64e6);
  const fs::path text = dir / "dump.txt";
  const std::string cmd = std::string(GRAVIDA_H5DUMP) + " -H " + (dir / "model.h5").string() + " > " +
                          (dir / "header.txt").string() + " && " + GRAVIDA_H5DUMP + " -d /data -y -w 0 -o " +
                          text.string() + " " + (dir / "model.h5").string() + " > /dev/null && " +
                          GRAVIDA_H5DUMP + " -a dx_dy_dz " + (dir / "model.h5").string() + " > " +
                          (dir / "attr.txt").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const std::string header = slurp(dir / "header.txt");
  EXPECT_NE(header.find("DATATYPE  H5T_STD_I16LE"), std::string::npos) << header;
  EXPECT_NE(header.find("DATASPACE  SIMPLE { ( 3, 4, 5 ) / ( 3, 4, 5 ) }"), std::string::npos) << header;
  // The values, in the order h5dump prints them: the last index fastest.
  std::vector<int> values;
  {
    std::string all = slurp(text);
    std::replace(all.begin(), all.end(), ',', ' ');
    std::istringstream s(all);
    int v;
    while (s >> v)
    {
      values.push_back(v);
    }
  }
  ASSERT_EQ(values.size(), 60u);
  std::size_t n = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 5; ++k)
      {
        EXPECT_EQ(values[n++], expectedIndex(grid.at(i, j, k))) << i << " " << j << " " << k;
      }
  const std::string attr = slurp(dir / "attr.txt");
  EXPECT_NE(attr.find("H5T_IEEE_F64LE"), std::string::npos) << attr;
  EXPECT_TRUE(std::regex_search(attr, std::regex(R"(0\.002,\s*0\.0015,\s*0\.0005)"))) << attr;
#endif
}

TEST(GprMaxIO, RefusesALabelWithoutAMaterialAndLeavesNoFile)
{
  const fs::path dir = scratch("missing");
  std::vector<GprMaxMaterial> two(sampleMaterials.begin(), sampleMaterials.begin() + 2);
  try
  {
    writeGprMaxModel(dir, sampleGrid(), two, 64e6);
    FAIL() << "no error";
  }
  catch (const IOError& e)
  {
    EXPECT_NE(std::string(e.what()).find("label 20 of the grid has no material"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "model.h5"));
  EXPECT_THROW(readGprMaxGeometry(dir / "model.h5"), IOError);
}
