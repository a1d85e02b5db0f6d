// Scene files in the workstation: the session saved as a scene (the unit from the phantom folder
// opened, the tools' settings, the fat tool's strokes and painted line as files beside it) is a
// scene `gravida build` takes, and opening it sets the tools back; and a scene opened is built in
// the background (its stages cached in the user's cache) and what it made is shown.
#include "GuiWindow.h"
#include "GuiTestSupport.h"
#include "PhysicsSupport.h"
#include "TrunkModel.h"
#include "TestSupport.h"

#include "DataLoader.h"
#include "EmbeddingPanel.h"
#include "FatPanel.h"
#include "FatStrokesIO.h"
#include "MainWindow.h"
#include "PosturePanel.h"
#include "ReconstructionPanel.h"
#include "Scene.h"
#include "SceneSession.h"
#include "VoxelPanel.h"

#include <QSignalSpy>
#include <QTest>

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

using namespace gravida;
namespace fs = std::filesystem;

TEST(SceneFiles, TheSessionSavedIsASceneAndOpensTheToolsBack)
{
  // A phantom folder (its parameters in phantom.json, as gravida phantom writes them) and a model.
  const fs::path phantom = gravida::testing::scratchPath("scene-gui", "phantom");
  gravida::testing::writeSmallPhantom(phantom);
  std::ofstream(phantom / "phantom.json") << R"({"generator": "gravida phantom", "parameters":
    {"gestational_age_weeks": 12.0, "modality": "us", "presentation": "breech",
     "placenta": "fundal", "seed": 7}})";
  const fs::path& model = gravida::testing::trunkModelFolder("scene-gui");
  MainWindow window;
  ASSERT_TRUE(gravida::testing::showWindow(window, { phantom, model }));

  // The tools set away from their defaults.
  ReconstructionOptions r;
  r.method = ReconstructionMethod::MarchingCubes;
  r.resolution = 0.5;
  window.reconstructionPanel()->setOptions(r);
  window.embeddingPanel()->setBodyChoice(1720, true);
  PostureOptions p;
  p.posture = Posture::Standing;
  p.angleDegrees = 20;
  p.material = { 30, 0.4 };
  p.cellSize = 25;
  window.posturePanel()->setControls(p);
  window.voxelPanel()->setSpacing(3);
  window.voxelPanel()->setFrequency(128e6);
  FatPanel* fat = window.fatPanel();
  fat->selectBody(QString::fromStdString(model.filename().string()));
  fat->setNoFat("none");
  fat->setBrush(40, 3);
  ASSERT_TRUE(fat->brushAt({ 0, -100, 900 }, true));
  fat->finishStroke();
  fat->setTool(FatPanel::Tool::PaintNoFat);
  ASSERT_TRUE(fat->brushAt({ -20, -99, 880 }, true));
  ASSERT_TRUE(fat->brushAt({ 20, -99, 880 }, false));
  fat->finishStroke();

  const fs::path file = gravida::testing::scratchPath("scene-gui", "saved/session.json");
  fs::create_directories(file.parent_path());
  ASSERT_TRUE(window.saveScene(file));
  const SceneDescription d = readScene(file);
  ASSERT_TRUE(d.phantom);
  EXPECT_EQ(d.phantom->gestationalAgeWeeks, 12);
  EXPECT_EQ(d.phantom->modality, Modality::Ultrasound);
  EXPECT_EQ(d.phantom->presentation, Presentation::Breech);
  EXPECT_EQ(d.phantom->seed, 7u);
  EXPECT_EQ(d.reconstruction.method, ReconstructionMethod::MarchingCubes);
  EXPECT_EQ(d.reconstruction.resolution, 0.5);
  EXPECT_EQ(d.bodyParameters.stature, 1720);
  EXPECT_TRUE(d.similarity);
  EXPECT_EQ(d.posture.posture, Posture::Standing);
  EXPECT_EQ(d.posture.angleDegrees, 20);
  EXPECT_EQ(d.posture.material.youngModulus, 30);
  EXPECT_EQ(d.posture.cellSize, 25);
  ASSERT_TRUE(d.voxels);
  EXPECT_EQ(d.voxels->spacing, 3);
  EXPECT_EQ(d.frequencies, std::vector<double>{ 128e6 });
  ASSERT_TRUE(d.fat);
  EXPECT_EQ(d.fat->drawnOn, "model");
  EXPECT_EQ(readFatStrokes(d.fat->strokes).size(), 1u);
  EXPECT_EQ(readFatStrokes(d.fat->strokes).front().points, fat->strokes().front().points);
  ASSERT_TRUE(fs::exists(d.fat->noFat)) << d.fat->noFat; // the painted line
  EXPECT_EQ(readNoFatMarks(d.fat->noFat).lines.size(), 1u);

  // Opened in another window, the tools take the scene's settings.
  MainWindow other;
  other.setQuiet(true);
  applySceneToTools(other, d);
  EXPECT_EQ(other.reconstructionPanel()->options().method, ReconstructionMethod::MarchingCubes);
  EXPECT_EQ(other.embeddingPanel()->stature(), 1720);
  EXPECT_EQ(other.posturePanel()->controls().posture, Posture::Standing);
  EXPECT_EQ(other.posturePanel()->controls().angleDegrees, 20);
  EXPECT_EQ(other.voxelPanel()->spacing(), 3);
  EXPECT_EQ(other.voxelPanel()->frequency(), 128e6);
}

TEST(SceneFiles, ASceneOpenedIsBuiltAndShown)
{
  // The build goes to the user's cache: here a scratch one.
  const fs::path cache = gravida::testing::scratchPath("scene-gui", "xdg-cache");
  ::setenv("XDG_CACHE_HOME", cache.c_str(), 1);
  const fs::path scene = gravida::testing::scratchPath("scene-gui", "eight.json");
  std::ofstream(scene) << R"({"gravida_scene": 1,
    "unit": {"phantom": {"ga_weeks": 8, "modality": "us"}},
    "reconstruction": {"method": "truth"}, "voxels": {"spacing_mm": 6}, "posture": {"angle_deg": 25},
    "outputs": {"pictures": false}})";
  MainWindow window;
  ASSERT_TRUE(gravida::testing::showWindow(window));
  QSignalSpy added(window.scene(), &Scene::objectsAdded);
  window.openPaths({ scene });
  ASSERT_TRUE(added.wait(600000));
  const fs::path out = sceneBuildFolder(scene);
  EXPECT_TRUE(fs::exists(out / "build.json"));
  EXPECT_EQ(out.parent_path().parent_path().parent_path(), cache);
  bool labels = false, body = false, voxels = false;
  for (const auto& o : window.scene()->objects())
  {
    labels = labels || (o->kind == ObjectKind::Labels && o->group == "phantom");
    voxels = voxels || (o->kind == ObjectKind::Labels && o->group == "voxelize");
    body = body || (o->kind == ObjectKind::Mesh && o->role == MeshRole::Body && o->group == "embed");
  }
  EXPECT_TRUE(labels);
  EXPECT_TRUE(voxels);
  EXPECT_TRUE(body);
  ASSERT_TRUE(window.openedScene());
  EXPECT_EQ(window.posturePanel()->controls().angleDegrees, 25);
  EXPECT_EQ(window.voxelPanel()->spacing(), 6);
}
