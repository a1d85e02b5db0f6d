// The workstation's parts that need no display: its command line, the slice geometry and its
// radiological conventions, the slice picture's grey scale and overlay, and what the loader makes
// of folders and files.
#include "GuiTestSupport.h"
#include "TwoBlocks.h"

#include "DataLoader.h"
#include "IOError.h"
#include "ImageIO.h"
#include "LabelTableIO.h"
#include "ModelFolder.h"
#include "ReconstructCommand.h"
#include "SphericalWomanModel.h"
#include "VoxelizeCommand.h"
#include "SliceComposer.h"
#include "SliceGeometry.h"
#include "WorkstationArguments.h"

#include <vtkPolyData.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <random>
#include <sstream>

using namespace gravida;
namespace fs = std::filesystem;

namespace
{
WorkstationArguments parse(std::vector<std::string> args)
{
  args.insert(args.begin(), "gravida-workstation");
  std::vector<const char*> argv;
  for (const auto& a : args)
  {
    argv.push_back(a.c_str());
  }
  return parseWorkstationArguments(int(argv.size()), argv.data());
}

fs::path scratch(const std::string& name)
{
  return gravida::testing::scratchPath("workstation-unit", name);
}
} // namespace

TEST(WorkstationArguments, TheIssuesCommandLine)
{
  const fs::path dir = scratch("folder");
  fs::create_directories(dir);
  const auto a = parse({ dir.string(),
    "--layout",
    "three",
    "--screenshot",
    scratch("s.png").string(),
    "--size",
    "800x600",
    "--benchmark-slices",
    "40" });
  ASSERT_EQ(a.paths.size(), 1u);
  EXPECT_EQ(a.layout, ViewLayout::Three);
  EXPECT_EQ(a.width, 800);
  EXPECT_EQ(a.height, 600);
  EXPECT_EQ(a.benchmarkSlices, 40);
  ASSERT_TRUE(a.screenshot);
  const auto d = parse({});
  EXPECT_EQ(d.width, 1600);
  EXPECT_EQ(d.height, 1000);
  EXPECT_EQ(d.layout, ViewLayout::Four);
  EXPECT_FALSE(d.screenshot);
}

TEST(WorkstationArguments, BadArgumentsAreOneSentenceNamingThem)
{
  try
  {
    parse({ "/no/such/phantom" });
    FAIL();
  }
  catch (const IOError& e)
  {
    EXPECT_NE(std::string(e.what()).find("/no/such/phantom"), std::string::npos) << e.what();
  }
  std::ofstream(scratch("scene.json")) << "{}";
  try
  {
    parse({ scratch("scene.json").string() });
    FAIL();
  }
  catch (const IOError& e)
  {
    EXPECT_NE(std::string(e.what()).find("scene file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse({ "--size", "800" }), ArgumentError);
  EXPECT_THROW(parse({ "--size", "20x20" }), ArgumentError);
  EXPECT_THROW(parse({ "--layout", "five" }), ArgumentError);
  EXPECT_THROW(parse({ "--screenshot", scratch("s.jpg").string() }), ArgumentError);
  EXPECT_THROW(parse({ "--screenshot", "/no/such/folder/s.png" }), IOError);
  EXPECT_THROW(parse({ "--benchmark-slices", "0" }), ArgumentError);
}

TEST(SliceGeometry, RadiologicalConventions)
{
  // LPS: +x left, +y posterior, +z superior. Screen right and up of each view:
  const SliceFrame a = sliceFrame(SliceOrientation::Axial);
  EXPECT_EQ(a.right, Eigen::Vector3d(1, 0, 0));         // patient left on the right
  EXPECT_EQ(a.up, Eigen::Vector3d(0, -1, 0));           // anterior up
  EXPECT_EQ(a.viewDirection, Eigen::Vector3d(0, 0, 1)); // seen from the feet
  EXPECT_EQ(a.leftLabel, "R");
  const SliceFrame c = sliceFrame(SliceOrientation::Coronal);
  EXPECT_EQ(c.right, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(c.up, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(c.viewDirection, Eigen::Vector3d(0, 1, 0)); // from the front
  const SliceFrame s = sliceFrame(SliceOrientation::Sagittal);
  EXPECT_EQ(s.right, Eigen::Vector3d(0, 1, 0)); // posterior on the right: anterior left
  EXPECT_EQ(s.up, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(s.leftLabel, "A");
  for (const SliceFrame* f : { &a, &c, &s })
  {
    EXPECT_EQ(f->viewDirection.cross(f->up), f->right);
  }
}

TEST(SliceGeometry, PixelsAreTheVoxelsOfAnAxisAlignedGrid)
{
  ImageGeometry g;
  g.size = { 328, 417, 104 };
  g.spacing = Eigen::Vector3d(1, 1, 4);
  g.origin = Eigen::Vector3d(-160, -250, -100);
  const PlaneGrid sag = slicePlane(SliceOrientation::Sagittal, g, 3.0);
  EXPECT_EQ(sag.nu, 417);
  EXPECT_EQ(sag.nv, 104);
  EXPECT_DOUBLE_EQ(sag.du, 1);
  EXPECT_DOUBLE_EQ(sag.dv, 4);
  // Pixel (i, j) is voxel (x, i, j)'s centre.
  EXPECT_NEAR((sag.pixelToWorld(7, 9) - Eigen::Vector3d(3, -250 + 7, -100 + 36)).norm(), 0, 1e-9);
  const PlaneGrid ax = slicePlane(SliceOrientation::Axial, g, 12.0);
  EXPECT_EQ(ax.nu, 328);
  EXPECT_EQ(ax.nv, 417);
  // Up is anterior: the first row is the most posterior voxel row.
  EXPECT_NEAR(ax.pixelToWorld(0, 0).y(), -250 + 416, 1e-9);
  const SliceStack st = sliceStack(SliceOrientation::Axial, g);
  EXPECT_EQ(st.count, 104);
  EXPECT_DOUBLE_EQ(st.step, 4);
  EXPECT_EQ(st.indexOf(-100 + 4 * 37 + 1.9), 37);
  EXPECT_EQ(st.indexOf(1e6), 103);
  EXPECT_EQ(lpsToRas(Eigen::Vector3d(1, 2, 3)), Eigen::Vector3d(-1, -2, 3));
}

TEST(SliceComposer, WindowLevelAndOverlay)
{
  LabelTable t;
  t.set({ 3, "placenta", { 200, 100, 50 }, 1.0, true, true });
  t.set({ 5, "cord", { 10, 20, 30 }, 1.0, false, true }); // hidden
  const LabelColours colours = labelColours(t, 0.5);
  const float grey[4] = { 0, 50, 100, 150 };
  const LabelValue labels[4] = { 0, 3, 5, 3 };
  std::uint8_t rgb[12];
  // Window 100 around level 50: 0 -> black, 100 -> white.
  composeSlice(4, grey, 100, 50, nullptr, colours, rgb);
  EXPECT_EQ(rgb[0], 0);
  EXPECT_NEAR(rgb[3], 127.5, 0.5);
  EXPECT_EQ(rgb[6], 255);
  EXPECT_EQ(rgb[9], 255);
  composeSlice(4, grey, 100, 50, labels, colours, rgb);
  // Half the label's colour over half grey 128: (128 + 200) / 2 etc.; alpha 128 of 255.
  EXPECT_NEAR(rgb[3], (128 * 127 + 200 * 128) / 255.0, 1);
  EXPECT_NEAR(rgb[4], (128 * 127 + 100 * 128) / 255.0, 1);
  EXPECT_EQ(rgb[6], 255) << "a hidden label leaves the grey";
  // No image: the labels at full colour on black.
  composeSlice(4, nullptr, 1, 0, labels, colours, rgb);
  EXPECT_EQ(rgb[3], 200);
  EXPECT_EQ(rgb[5], 50);
  EXPECT_EQ(rgb[0], 0);
}

TEST(DataLoader, APhantomFolderAndSingleFiles)
{
  const auto p = gravida::testing::writeSmallPhantom(scratch("phantom"));
  const LoadedData d = loadPaths({ p.folder });
  std::map<ObjectKind, int> kinds;
  for (const auto& o : d.objects)
  {
    ++kinds[o->kind];
    if (o->kind == ObjectKind::Mesh)
    {
      EXPECT_EQ(o->group, "phantom/truth");
      EXPECT_TRUE(o->name == "fetal body" || o->name == "placenta") << o->name;
      // The outline colour is the label's.
      const auto* e = defaultLabelTable().findByName(o->name);
      EXPECT_NEAR(o->color[0], e->rgb[0] / 255.0, 1e-9);
      EXPECT_TRUE(o->display);
    }
    if (o->kind == ObjectKind::Labels)
    {
      EXPECT_EQ(o->table.nameOf(6), "fetal body");
      EXPECT_EQ(o->labels->at(38, 25, 10), 6); // the ball's centre voxel (8, 0, 0)
    }
    if (o->kind == ObjectKind::Image)
    {
      // The 1st and 99.5th percentiles: background 100, ball 400.
      EXPECT_NEAR(o->autoLevel - 0.5 * o->autoWindow, 100, 1e-3);
      EXPECT_NEAR(o->autoLevel + 0.5 * o->autoWindow, 400, 1e-3);
    }
  }
  EXPECT_EQ(kinds[ObjectKind::Image], 1);
  EXPECT_EQ(kinds[ObjectKind::Labels], 1);
  EXPECT_EQ(kinds[ObjectKind::Mesh], 2);
  EXPECT_EQ(kinds[ObjectKind::Landmarks], 1);

  // An integer image of few values is a label map, whatever its name; a float one an image.
  LabelMap few(p.grid, 0);
  few.at(1, 2, 3) = 9;
  writeLabelMap(scratch("anatomy.nrrd"), few);
  IntensityImage ramp(p.grid);
  for (std::size_t i = 0; i < ramp.data.size(); ++i)
  {
    ramp.data[i] = float(i % 1000);
  }
  writeIntensityImage(scratch("t2.nii.gz"), ramp);
  const LoadedData files = loadPaths({ scratch("anatomy.nrrd"),
    scratch("t2.nii.gz"),
    p.folder / "truth" / "placenta.vtp",
    p.folder / "landmarks.mrk.json" });
  ASSERT_EQ(files.objects.size(), 4u);
  EXPECT_EQ(files.objects[0]->kind, ObjectKind::Labels);
  EXPECT_EQ(files.objects[0]->table.nameOf(9), "spine") << "named from the project's table";
  // ... and said so, as gravida reconstruct says it; the phantom's map has its labels.txt.
  ASSERT_EQ(files.notes.size(), 1u);
  EXPECT_NE(files.notes[0].find("no label table for anatomy.nrrd"), std::string::npos) << files.notes[0];
  EXPECT_TRUE(d.notes.empty()) << d.notes.front();
  EXPECT_EQ(files.objects[1]->kind, ObjectKind::Image);
  EXPECT_EQ(files.objects[2]->kind, ObjectKind::Mesh);
  EXPECT_EQ(files.objects[3]->landmarks.size(), 3u);
  // Whole numbers both: 120 labels in blocks are a map (an atlas's, which the rule of at most
  // 64 values took for an image), 200 grey values changing from voxel to voxel an image (a T1).
  LabelMap atlas(p.grid, 0), grey(p.grid, 0);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> level(1, 200);
  for (int k = 0; k < p.grid.size[2]; ++k)
    for (int j = 0; j < p.grid.size[1]; ++j)
      for (int i = 0; i < p.grid.size[0]; ++i)
      {
        atlas.at(i, j, k) = static_cast<LabelValue>(1 + (i / 4 + 5 * (j / 4) + 25 * (k / 4)) % 120);
        grey.at(i, j, k) = static_cast<LabelValue>(level(rng));
      }
  writeLabelMap(scratch("atlas.nrrd"), atlas);
  writeLabelMap(scratch("t1.nrrd"), grey);
  const LoadedData whole = loadPaths({ scratch("atlas.nrrd"), scratch("t1.nrrd") });
  ASSERT_EQ(whole.objects.size(), 2u);
  EXPECT_EQ(whole.objects[0]->kind, ObjectKind::Labels);
  EXPECT_EQ(whole.objects[1]->kind, ObjectKind::Image);
  // The same atlas written as float (as FSL and others write segmentations): still a map; with
  // fractions among its values, an image.
  IntensityImage floatAtlas(p.grid, 0.0f), fractions(p.grid, 0.0f);
  for (std::size_t v = 0; v < atlas.data.size(); ++v)
  {
    floatAtlas.data[v] = static_cast<float>(atlas.data[v]);
    fractions.data[v] = static_cast<float>(atlas.data[v]) + 0.5f;
  }
  writeIntensityImage(scratch("atlas-float.nrrd"), floatAtlas);
  writeIntensityImage(scratch("fractions.nrrd"), fractions);
  const LoadedData floats = loadPaths({ scratch("atlas-float.nrrd"), scratch("fractions.nrrd") });
  ASSERT_EQ(floats.objects.size(), 2u);
  EXPECT_EQ(floats.objects[0]->kind, ObjectKind::Labels);
  ASSERT_TRUE(floats.objects[0]->labels);
  EXPECT_EQ(floats.objects[0]->labels->data, atlas.data);
  EXPECT_EQ(floats.objects[1]->kind, ObjectKind::Image);

  // A file that cannot be read: its name in the sentence.
  try
  {
    loadPaths({ fs::path(GRAVIDA_TEST_DATA) / "bad" / "truncated.nii.gz" });
    FAIL();
  }
  catch (const IOError& e)
  {
    EXPECT_NE(std::string(e.what()).find("truncated.nii.gz"), std::string::npos) << e.what();
  }
}

TEST(DataLoader, AReconstructFolderKeepsTheNamesItWasMadeWith)
{
  // A map from elsewhere (no table beside it) reconstructed with a table named on the command
  // line: the folder keeps that table (labels.txt, and report.json says where it came from), so
  // the workstation opening it later names the map and the meshes as reconstruct did, not by
  // Gravida's tissue table.
  const fs::path atlasDir = scratch("recon-atlas"), tables = scratch("recon-tables");
  fs::remove_all(atlasDir);
  fs::remove_all(tables);
  fs::create_directories(atlasDir);
  fs::create_directories(tables);
  const LabelMap map = gravida::testing::twoBlocks(6, 9);
  const ImageGeometry& g = map.geometry;
  writeLabelMap(atlasDir / "atlas.nii.gz", map);
  std::ofstream(tables / "names.txt") << "6 Frontal_Pole\n9 Insular_Cortex\n";
  ReconstructJob job;
  job.labels = atlasDir / "atlas.nii.gz";
  job.labelTable = tables / "names.txt";
  job.options.method = ReconstructionMethod::Slicer;
  job.outputFolder = scratch("recon-named");
  fs::remove_all(job.outputFolder);
  std::ostringstream log;
  runReconstructJob(job, log);
  ASSERT_TRUE(fs::exists(job.outputFolder / "Frontal_Pole.vtp")) << log.str();
  const auto report = nlohmann::json::parse(std::ifstream(job.outputFolder / "report.json"));
  EXPECT_EQ(report["label_table"], (tables / "names.txt").string());
  EXPECT_EQ(report["label_table_file"], "labels.txt");
  EXPECT_EQ(readLabelTable(job.outputFolder / "labels.txt").nameOf(9), "Insular Cortex");
  const LabelTable given = readLabelTable(tables / "names.txt");
  const LoadedData d = loadPaths({ job.outputFolder });
  EXPECT_TRUE(d.notes.empty()) << d.notes.front();
  int maps = 0, meshes = 0;
  for (const auto& o : d.objects)
  {
    if (o->kind == ObjectKind::Labels)
    {
      ++maps;
      EXPECT_EQ(o->table.nameOf(6), "Frontal Pole");
      EXPECT_EQ(o->table.nameOf(9), "Insular Cortex");
    }
    if (o->kind == ObjectKind::Mesh)
    {
      ++meshes;
      const LabelEntry* e = given.findByName(o->name);
      ASSERT_NE(e, nullptr) << o->name;
      EXPECT_NEAR(o->color[0], e->rgb[0] / 255.0, 1e-9) << o->name;
    }
  }
  EXPECT_EQ(maps, 1);
  EXPECT_EQ(meshes, 2);

  // Without a table: Gravida's names, no labels.txt in the folder, and the workstation says so.
  job.labelTable.reset();
  job.outputFolder = scratch("recon-unnamed");
  fs::remove_all(job.outputFolder);
  runReconstructJob(job, log);
  EXPECT_FALSE(fs::exists(job.outputFolder / "labels.txt"));
  const auto bare = nlohmann::json::parse(std::ifstream(job.outputFolder / "report.json"));
  EXPECT_TRUE(bare["label_table"].is_null());
  EXPECT_TRUE(bare["label_table_file"].is_null());
  const LoadedData u = loadPaths({ job.outputFolder });
  ASSERT_EQ(u.notes.size(), 1u);
  EXPECT_NE(u.notes[0].find("no label table for atlas.nii.gz"), std::string::npos) << u.notes[0];

  // Without a table, values beyond Gravida's tissues (16 is none): every label "label N", in
  // its distinct colour on the slices and in 3-D, the meshes in the order of their values.
  LabelMap other(g, 0);
  for (int k = 3; k < 9; ++k)
    for (int j = 3; j < 11; ++j)
      for (int i = 2; i < 14; ++i)
        other.at(i, j, k) = i < 6 ? 10 : i < 10 ? 2 : 16;
  writeLabelMap(atlasDir / "other.nii.gz", other);
  job.labels = atlasDir / "other.nii.gz";
  job.outputFolder = scratch("recon-numbered");
  fs::remove_all(job.outputFolder);
  runReconstructJob(job, log);
  EXPECT_TRUE(fs::exists(job.outputFolder / "label_2.vtp")) << log.str();
  EXPECT_FALSE(fs::exists(job.outputFolder / "labels.txt"));
  const LoadedData n = loadPaths({ job.outputFolder });
  ASSERT_EQ(n.notes.size(), 1u);
  EXPECT_NE(n.notes[0].find("its label 16 is none of Gravida's tissues"), std::string::npos) << n.notes[0];
  std::vector<std::string> order;
  for (const auto& o : n.objects)
  {
    if (o->kind == ObjectKind::Labels)
    {
      EXPECT_EQ(o->table.nameOf(2), "label 2"); // not Gravida's "maternal bone"
      EXPECT_EQ(o->table.find(16)->rgb, distinctColour(16));
    }
    if (o->kind == ObjectKind::Mesh)
    {
      order.push_back(o->name);
      const LabelValue v = static_cast<LabelValue>(std::stoi(o->name.substr(o->name.find_last_of(" _") + 1)));
      for (int c = 0; c < 3; ++c)
      {
        EXPECT_NEAR(o->color[c], distinctColour(v)[c] / 255.0, 1e-9) << o->name;
      }
    }
  }
  ASSERT_EQ(order.size(), 3u);
  EXPECT_EQ(order[0].substr(order[0].find_last_of(" _") + 1), "2");
  EXPECT_EQ(order[1].substr(order[1].find_last_of(" _") + 1), "10");
  EXPECT_EQ(order[2].substr(order[2].find_last_of(" _") + 1), "16");
}

TEST(DataLoader, AVoxelModelFolderWithItsTissuePropertiesAndItsModel)
{
  // A model of spheres voxelised by gravida voxelize at 128 MHz: the folder opens as the grid
  // (its label table, each tissue's properties for the status bar) and the model it came from.
  const fs::path model = scratch("spheres-model"), voxels = scratch("spheres-voxels");
  fs::remove_all(model);
  fs::remove_all(voxels);
  writeModelFolder(model, gravida::testing::sphericalModel());
  VoxelizeJob job;
  job.modelFolder = model;
  job.options.spacing = 4;
  job.frequencies = { 128e6 };
  job.formats = { "nifti" };
  job.pictures = false;
  job.outputFolder = voxels;
  std::ostringstream log;
  runVoxelizeJob(job, log);
  const LoadedData d = loadPaths({ voxels });
  int grids = 0, meshes = 0;
  for (const auto& o : d.objects)
  {
    if (o->kind == ObjectKind::Labels)
    {
      ++grids;
      EXPECT_EQ(o->name, "voxel model");
      EXPECT_EQ(o->table.nameOf(4), "amniotic fluid");
      ASSERT_TRUE(o->labelDetails.count(20)) << "maternal body";
      // Muscle at 128 MHz, Gabriel's model: 0.719 S/m, 63.5 (IFAC).
      const std::string& m = o->labelDetails.at(20);
      EXPECT_NE(m.find("Muscle"), std::string::npos) << m;
      EXPECT_NE(m.find("0.719 S/m"), std::string::npos) << m;
      EXPECT_NE(m.find("63.5"), std::string::npos) << m;
      EXPECT_NE(m.find("128 MHz"), std::string::npos) << m;
      EXPECT_NE(m.find("1090 kg"), std::string::npos) << m;
      EXPECT_TRUE(o->labelDetails.count(4)) << "amniotic fluid";
      EXPECT_EQ(o->labelDetails.count(0), 0u);
    }
    meshes += o->kind == ObjectKind::Mesh;
  }
  EXPECT_EQ(grids, 1);
  EXPECT_GE(meshes, 4) << "the body, the unit's tissues and the bone of the model folder";

  // As a gravida build output holds them (build.json, model/, voxelize/): the build folder opens
  // as its voxel model and that model, said in a note; without voxelize/, as its model.
  {
    const fs::path build = scratch("spheres-build");
    fs::remove_all(build);
    fs::create_directories(build);
    std::ofstream(build / "build.json") << "{}";
    writeModelFolder(build / "model", gravida::testing::sphericalModel());
    VoxelizeJob inBuild = job;
    inBuild.modelFolder = build / "model";
    inBuild.outputFolder = build / "voxelize";
    runVoxelizeJob(inBuild, log);
    const LoadedData b = loadPaths({ build });
    int buildGrids = 0, buildMeshes = 0;
    for (const auto& o : b.objects)
    {
      buildGrids += o->kind == ObjectKind::Labels;
      buildMeshes += o->kind == ObjectKind::Mesh;
    }
    EXPECT_EQ(buildGrids, 1);
    EXPECT_EQ(buildMeshes, meshes);
    ASSERT_FALSE(b.notes.empty());
    EXPECT_NE(b.notes.back().find("spheres-build is a gravida build output: its voxel model (voxelize/)"),
      std::string::npos)
      << b.notes.back();
    fs::remove_all(build / "voxelize");
    const LoadedData m = loadPaths({ build });
    int modelMeshes = 0;
    for (const auto& o : m.objects)
    {
      EXPECT_NE(o->kind, ObjectKind::Labels);
      modelMeshes += o->kind == ObjectKind::Mesh;
    }
    EXPECT_EQ(modelMeshes, meshes);
    fs::remove_all(build / "model");
    EXPECT_THROW(loadPaths({ build }), IOError);
  }

  // Its model gone: the voxels alone, with a note.
  fs::remove_all(model);
  const LoadedData alone = loadPaths({ voxels });
  ASSERT_EQ(alone.objects.size(), 1u);
  ASSERT_FALSE(alone.notes.empty());
  EXPECT_NE(alone.notes.front().find("is gone"), std::string::npos);
}
