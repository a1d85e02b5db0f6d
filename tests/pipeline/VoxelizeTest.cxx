// `gravida voxelize` as a user runs it, on a model folder of closed meshes known in closed form (a
// body, a unit, a vertebra, a fat layer): every output there and readable by other tools' readers
// (ITK for NIfTI and MetaImage, HDF5 for gprMax), the tissue volumes of the label map within a
// tenth of a voxel layer of the meshes', tissues.csv with its columns and, one table per
// frequency, the published dielectric values (IFAC, Gabriel's model) within 0.5 %; bad input
// refused with exit 1, a message naming the file or the problem, and nothing written.
#include "AnalyticMeshes.h"
#include "SphericalWomanModel.h"
#include "CliRun.h"
#include "GprMaxIO.h"
#include "ImageIO.h"
#include "LabelTableIO.h"
#include "MeshIO.h"
#include "ModelFolder.h"
#include "TestSupport.h"

#include <nlohmann/json.hpp>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;
using namespace gravida;
using gravida::testing::gravidaRun;

namespace
{
fs::path scratch(const std::string& name)
{
  return gravida::testing::scratchPath("voxelize", name);
}

using gravida::testing::sphereAt;

using gravida::testing::sphericalModel;

const fs::path& modelFolder()
{
  static const fs::path dir = []
  {
    const fs::path d = scratch("model");
    writeModelFolder(d, sphericalModel());
    return d;
  }();
  return dir;
}

std::string slurp(const fs::path& f)
{
  std::ifstream in(f);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::vector<std::string>> csvRows(const fs::path& f)
{
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(f);
  std::string line;
  while (std::getline(in, line))
  {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (char c : line)
    {
      if (c == '"')
      {
        quoted = !quoted;
      }
      else if (c == ',' && !quoted)
      {
        cells.push_back(cell);
        cell.clear();
      }
      else
      {
        cell += c;
      }
    }
    cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

const fs::path& voxelized()
{
  static const fs::path out = []
  {
    const fs::path o = scratch("out");
    const auto r = gravidaRun("voxelize " + modelFolder().string() + " --spacing 2 -o " + o.string());
    EXPECT_EQ(r.code, 0) << r.err << r.out;
    return o;
  }();
  return out;
}
} // namespace

TEST(Voxelize, WritesEveryOutputReadableByOtherTools)
{
  const fs::path out = voxelized();
  for (const char* f : { "labels.nii.gz", "labels.mha", "labels.txt", "tissues.csv", "axial.png",
         "coronal.png", "sagittal.png", "report.json", "gprmax/model.h5", "gprmax/materials.txt",
         "gprmax/model.in" })
  {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  // NIfTI and MetaImage hold the same labels (read by ITK); the volumes are the meshes'.
  const LabelMap nii = readLabelMap(out / "labels.nii.gz"), mha = readLabelMap(out / "labels.mha");
  ASSERT_EQ(nii.data.size(), mha.data.size());
  EXPECT_TRUE(nii.data == mha.data);
  EXPECT_NEAR((nii.geometry.spacing - Eigen::Vector3d(2, 2, 2)).norm(), 0, 1e-9);
  std::map<int, double> ml;
  for (auto v : nii.data)
  {
    ml[v] += 8e-3;
  }
  const WomanModel m = sphericalModel();
  auto vol = [](const TriangleMesh& x) { return signedVolume(x) / 1000; };
  auto layer = [](std::initializer_list<const TriangleMesh*> ms)
  {
    double a = 0;
    for (const auto* x : ms)
    {
      a += computeMeshProperties(*x).area;
    }
    return 0.1 * 2 * a / 1000; // a tenth of a 2 mm voxel layer, mL
  };
  EXPECT_NEAR(ml[6], vol(m.ufu[2].mesh), layer({ &m.ufu[2].mesh }));
  EXPECT_NEAR(ml[4], vol(m.ufu[1].mesh) - vol(m.ufu[2].mesh), layer({ &m.ufu[1].mesh, &m.ufu[2].mesh }));
  EXPECT_NEAR(ml[2], vol(m.ufu[0].mesh) - vol(m.ufu[1].mesh), layer({ &m.ufu[0].mesh, &m.ufu[1].mesh }));
  EXPECT_NEAR(ml[22], vol(m.skeleton[0].mesh), layer({ &m.skeleton[0].mesh }));
  EXPECT_NEAR(ml[21], vol(m.fatOuter) - vol(m.fatInner), layer({ &m.fatOuter, &m.fatInner }));
  EXPECT_NEAR(ml[20], vol(m.fatInner) - vol(m.ufu[0].mesh) - vol(m.skeleton[0].mesh),
    layer({ &m.fatInner, &m.ufu[0].mesh, &m.skeleton[0].mesh }));

  // gprMax: the same grid, air -1, every other voxel the index of its tissue's material line.
  const ImageVolume<std::int16_t> h5 = readGprMaxGeometry(out / "gprmax" / "model.h5");
  ASSERT_EQ(h5.geometry.size, nii.geometry.size);
  std::vector<std::string> names;
  {
    std::istringstream s(slurp(out / "gprmax" / "materials.txt"));
    std::string line;
    while (std::getline(s, line))
    {
      ASSERT_EQ(line.rfind("#material: ", 0), 0u) << line;
      names.push_back(line.substr(line.rfind(' ') + 1));
    }
  }
  EXPECT_EQ(names, (std::vector<std::string>{ "uterine_wall", "amniotic_fluid", "fetal_body", "maternal_body",
                     "subcutaneous_fat", "maternal_bone" }));
  const std::map<int, std::string> labelName{ { 2, "uterine_wall" }, { 4, "amniotic_fluid" }, { 6, "fetal_body" },
    { 20, "maternal_body" }, { 21, "subcutaneous_fat" }, { 22, "maternal_bone" } };
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < nii.data.size(); ++i)
  {
    const int index = h5.data[i];
    const int label = nii.data[i];
    wrong += label == 0 ? index != -1 : (index < 0 || names.at(std::size_t(index)) != labelName.at(label));
  }
  EXPECT_EQ(wrong, 0u);
  // The ITK-SNAP table names the labels there and air.
  const std::string snap = slurp(out / "labels.txt");
  EXPECT_NE(snap.find("\"subcutaneous fat\""), std::string::npos) << snap;
  EXPECT_EQ(snap.find("\"fetal brain\""), std::string::npos) << snap;
  // The slices are the grid's planes through the unit.
  const auto report = nlohmann::json::parse(slurp(out / "report.json"));
  EXPECT_EQ(report["grid"]["size"][0], nii.geometry.size[0]);
  EXPECT_EQ(report["tissues"].size(), 6u);
  EXPECT_TRUE(report["notes"].empty()) << report["notes"];
}

TEST(Voxelize, TissuesCsvHoldsItsColumnsAndTheMasses)
{
  const auto rows = csvRows(voxelized() / "tissues.csv");
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{ "id", "name", "gabriel_tissue", "conductivity_s_per_m",
                       "relative_permittivity", "density_kg_per_m3", "voxels", "volume_ml", "mass_g" }));
  for (std::size_t r = 1; r < rows.size(); ++r)
  {
    const auto& row = rows[r];
    ASSERT_EQ(row.size(), 9u);
    const double voxels = std::stod(row[6]), volume = std::stod(row[7]), mass = std::stod(row[8]);
    EXPECT_NEAR(volume, voxels * 8e-3, 1e-6 * volume) << row[1];
    EXPECT_NEAR(mass, volume * std::stod(row[5]) * 1e-3, 1e-6 * mass) << row[1];
  }
}

TEST(Voxelize, OneTablePerFrequencyWithThePublishedValuesAndOnlyTheFormatsAsked)
{
  const fs::path out = scratch("two-frequencies");
  const auto r = gravidaRun("voxelize " + modelFolder().string() +
                            " --frequency 900e6 2.45e9 --format nifti --no-pictures -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "tissues_900000000Hz.csv"));
  EXPECT_TRUE(fs::exists(out / "tissues_2450000000Hz.csv"));
  EXPECT_FALSE(fs::exists(out / "tissues.csv"));
  EXPECT_TRUE(fs::exists(out / "labels.nii.gz"));
  EXPECT_FALSE(fs::exists(out / "labels.mha"));
  EXPECT_FALSE(fs::exists(out / "gprmax"));
  EXPECT_FALSE(fs::exists(out / "axial.png"));
  // The IFAC-CNR calculator's values (niremf.ifac.cnr.it/tissprop, Gabriel's model), within 0.5 %.
  struct Value
  {
    const char* gabriel;
    double f, sigma, eps;
  };
  const Value ifac[] = {
    { "Muscle", 900e6, 0.94294, 55.032 },
    { "Muscle", 2.45e9, 1.7388, 52.729 },
    { "Fat (not infiltrated)", 900e6, 0.051043, 5.4617 },
    { "Fat (not infiltrated)", 2.45e9, 0.10452, 5.2801 },
    { "Bone (cortical)", 900e6, 0.14331, 12.454 },
    { "Cerebrospinal fluid", 900e6, 2.4126, 68.638 },
  };
  std::size_t checked = 0;
  for (const auto& v : ifac)
  {
    const auto rows = csvRows(out / (v.f == 900e6 ? "tissues_900000000Hz.csv" : "tissues_2450000000Hz.csv"));
    for (std::size_t i = 1; i < rows.size(); ++i)
    {
      if (rows[i][2] == v.gabriel)
      {
        EXPECT_NEAR(std::stod(rows[i][3]), v.sigma, 0.005 * v.sigma) << rows[i][1] << " at " << v.f;
        EXPECT_NEAR(std::stod(rows[i][4]), v.eps, 0.005 * v.eps) << rows[i][1] << " at " << v.f;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 8u); // muscle twice (the maternal and the fetal body) at both frequencies
}

TEST(Voxelize, TheSlicePicturesCarryALegendOfTheTissues)
{
  // axial.png: the slice at 1 mm pixels (the 2 mm grid twice), then one legend row of 22 pixels
  // a tissue with voxels, each row's swatch in that tissue's colour of labels.txt, in the order of
  // tissues.csv.
  const fs::path out = voxelized();
  const LabelMap nii = readLabelMap(out / "labels.nii.gz");
  const auto rows = csvRows(out / "tissues.csv");
  std::vector<int> ids;
  for (std::size_t i = 1; i < rows.size(); ++i)
  {
    if (std::stol(rows[i][6]) > 0)
    {
      ids.push_back(std::stoi(rows[i][0]));
    }
  }
  ASSERT_GE(ids.size(), 4u);
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName((out / "axial.png").string().c_str());
  reader->Update();
  vtkImageData* png = reader->GetOutput();
  int dims[3];
  png->GetDimensions(dims);
  const int H = nii.geometry.size[1] * 2;
  ASSERT_EQ(dims[1], H + 6 + 22 * int(ids.size()));
  const LabelTable table = readLabelTable(out / "labels.txt");
  for (std::size_t r = 0; r < ids.size(); ++r)
  {
    const int yTop = H + 6 + 22 * int(r) + 11, x = 18; // the swatch's middle, from the top
    const int y = dims[1] - 1 - yTop;                  // VTK's rows run bottom-up
    const auto* e = table.find(LabelValue(ids[r]));
    ASSERT_NE(e, nullptr) << ids[r];
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_EQ(int(png->GetScalarComponentAsDouble(x, y, 0, k)), e->rgb[std::size_t(k)]) << ids[r] << " " << k;
    }
  }
}

TEST(Voxelize, DebyeMaterialsForGprMaxReproduceThePublishedValues)
{
  // --dispersion debye: each #material line (e_inf, static sigma) has its #add_dispersion_debye
  // line; the medium written, evaluated here from the file, gives the IFAC values of muscle (the
  // maternal body) at 64 MHz, 900 MHz and 2.45 GHz within 1 %, and every relaxation time exceeds
  // the grid's Courant step.
  const fs::path out = scratch("debye");
  const auto r = gravidaRun("voxelize " + modelFolder().string() +
                            " --spacing 4 --dispersion debye --format gprmax --no-pictures -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out / "gprmax" / "materials.txt");
  std::map<std::string, std::pair<double, double>> material; // name: e_inf, sigma
  std::map<std::string, std::vector<std::pair<double, double>>> poles;
  std::string line;
  int materials = 0, dispersions = 0;
  while (std::getline(in, line))
  {
    std::istringstream s(line);
    std::string key, name;
    s >> key;
    if (key == "#material:")
    {
      double e, sigma, mu, loss;
      s >> e >> sigma >> mu >> loss >> name;
      material[name] = { e, sigma };
      ++materials;
    }
    else if (key == "#add_dispersion_debye:")
    {
      int n = 0;
      s >> n;
      std::vector<std::pair<double, double>> p(static_cast<std::size_t>(n));
      for (auto& [d, t] : p)
      {
        s >> d >> t;
      }
      s >> name;
      ASSERT_TRUE(s) << line;
      poles[name] = p;
      ++dispersions;
    }
  }
  EXPECT_GT(materials, 2);
  EXPECT_EQ(materials, dispersions);
  const double dt = 4e-3 / (299792458.0 * std::sqrt(3.0));
  for (const auto& [name, p] : poles)
  {
    EXPECT_TRUE(material.count(name)) << name;
    for (const auto& [d, t] : p)
    {
      EXPECT_GT(d, 0) << name;
      EXPECT_GT(t, dt) << name;
    }
  }
  ASSERT_TRUE(poles.count("maternal_body"));
  struct Value
  {
    double f, sigma, eps;
  };
  const double e0 = 8.8541878128e-12;
  for (const Value& v : { Value{ 64e6, 0.68821, 72.235 }, Value{ 900e6, 0.94294, 55.032 }, Value{ 2.45e9, 1.7388, 52.729 } })
  {
    const double w = 2 * M_PI * v.f;
    std::complex<double> e = material["maternal_body"].first + material["maternal_body"].second / (std::complex<double>(0, 1) * w * e0);
    for (const auto& [d, t] : poles["maternal_body"])
    {
      e += d / (1.0 + std::complex<double>(0, 1) * w * t);
    }
    EXPECT_NEAR(e.real(), v.eps, 0.01 * v.eps) << v.f;
    EXPECT_NEAR(-w * e0 * e.imag(), v.sigma, 0.01 * v.sigma) << v.f;
  }
  const auto report = nlohmann::json::parse(std::ifstream(out / "report.json"));
  EXPECT_TRUE(report["gprmax"]["dispersion"].is_object()) << report["gprmax"].dump();
}

TEST(Voxelize, BadInputIsRefusedWithNothingWritten)
{
  struct Case
  {
    std::string name;
    std::function<fs::path()> model; // the folder
    std::string options;
    std::vector<std::string> message; // all of these in the error
  };
  auto variant = [](const std::string& name, const std::function<void(WomanModel&)>& change)
  {
    return [name, change]
    {
      const fs::path d = scratch("bad-" + name);
      WomanModel m = sphericalModel();
      change(m);
      writeModelFolder(d, m);
      return d;
    };
  };
  const std::vector<Case> cases = {
    { "zero spacing", [] { return modelFolder(); }, "--spacing 0", { "spacing must be positive", "got 0 mm" } },
    { "negative spacing", [] { return modelFolder(); }, "--spacing -1", { "spacing must be positive" } },
    { "too fine", [] { return modelFolder(); }, "--spacing 0.002", { "needs", "GB", "the machine has" } },
    { "open body", variant("open", [](WomanModel& m) { m.body.triangles.pop_back(); }), "",
      { "body.vtp", "is not closed" } },
    { "crossing", variant("crossing",
                    [](WomanModel& m)
                    {
                      TriangleMesh two = sphereAt({ 0, -40, 0 }, 10, 3);
                      appendMesh(two, sphereAt({ 6, -40, 0 }, 10, 3));
                      m.ufu[2].mesh = two;
                    }),
      "", { "fetal_body.vtp", "crosses itself" } },
    { "unknown tissue", variant("unknown", [](WomanModel& m) { m.ufu.push_back({ "banana", sphereAt({ 0, -40, 0 }, 5) }); }),
      "", { "banana.vtp", "'banana' is not a tissue", "known: ", "fetal body", "maternal bone" } },
    { "bad frequency", [] { return modelFolder(); }, "--frequency 20e9", { "outside 10 Hz - 10 GHz" } },
    { "bad format", [] { return modelFolder(); }, "--format vtk", { "unknown format 'vtk'" } },
    { "no model", [] { return scratch("nowhere"); }, "", { "nowhere" } },
  };
  for (const auto& c : cases)
  {
    const fs::path model = c.model();
    const fs::path out = scratch("bad-out");
    const auto r = gravidaRun("voxelize " + model.string() + " " + c.options + " -o " + out.string());
    EXPECT_EQ(r.code, 1) << c.name << ": " << r.err;
    for (const auto& m : c.message)
    {
      EXPECT_NE(r.err.find(m), std::string::npos) << c.name << ": '" << m << "' not in: " << r.err;
    }
    EXPECT_FALSE(fs::exists(out)) << c.name << ": something was written";
  }
}
