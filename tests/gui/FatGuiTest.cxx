// The fat tool driven as a user drives it: a model folder (an ellipsoidal trunk, PhysicsSupport.h)
// opened, a point picked on the body in the 3-D view (on the ellipsoid: its implicit equation),
// strokes brushed there (the body in the scene is the sculpted skin, moved outward by the depth
// at the centre), a stroke undone and redone through the scene's undo stack (the same bits as a
// replay of the strokes), fat removed with Shift, a no-fat line painted (its vertices stay on the
// skin; strokes and marks saved and replayed as `gravida fat` does give the same bits), the brush's
// circle under the mouse, the layer built in the background (its tetrahedra hold the volume
// between the skins within 1 %, and it is shown), and the model with its layer voxelised by the
// voxel tool.
#include "GuiWindow.h"
#include "AnalyticMeshes.h"
#include "PhysicsSupport.h"
#include "TrunkModel.h"
#include "TestSupport.h"

#include "DataLoader.h"
#include "FatStrokesIO.h"
#include "FatPanel.h"
#include "MainWindow.h"
#include "ModelFolder.h"
#include "Scene.h"
#include "VolumeView.h"
#include "VoxelPanel.h"

#include <QSignalSpy>
#include <QUndoStack>
#include <QTextBrowser>
#include <QTest>

#include <gtest/gtest.h>

#include <cstring>

using namespace gravida;
namespace fs = std::filesystem;

namespace
{
const fs::path& modelFolder()
{
  return gravida::testing::trunkModelFolder("fat-gui");
}
} // namespace

TEST(FatTool, PicksBrushesUndoesAndBuildsTheLayer)
{
  MainWindow window;
  ASSERT_TRUE(gravida::testing::showWindow(window, { modelFolder() }));
  FatPanel* panel = window.fatPanel();
  ASSERT_NE(panel, nullptr);
  const QString group = QString::fromStdString(modelFolder().filename().string());
  ASSERT_TRUE(panel->bodyGroups().contains(group)) << panel->bodyGroups().join(",").toStdString();
  panel->selectBody(group);
  panel->setNoFat("none");
  panel->setBrush(40, 3);
  panel->setBrushing(true);
  VolumeView* view = window.volumeView();
  EXPECT_TRUE(view->pickMode());

  // The pick where the trunk's front (0, -100, 900) appears in the 3-D view (looking posterior)
  // lies on the ellipsoid (0, 0, 900) + (150, 100, 300), in front.
  view->resetCamera();
  QTest::qWait(300);
  window.renderAll();
  Eigen::Vector3d p;
  const QPoint front = view->widgetPosition({ 0, -100, 900 });
  ASSERT_TRUE(view->rect().contains(front)) << front.x() << " " << front.y();
  const int id = view->pickAt(front, p);
  ASSERT_GE(id, 0);
  const auto picked = window.scene()->find(id);
  ASSERT_TRUE(picked);
  EXPECT_EQ(picked->role, MeshRole::Body);
  const Eigen::Vector3d q = (p - Eigen::Vector3d(0, 0, 900)).cwiseQuotient(Eigen::Vector3d(150, 100, 300));
  EXPECT_NEAR(q.norm(), 1.0, 0.01) << p.transpose();
  EXPECT_LT(p.y(), -90.0); // the front

  // The brush's circle follows the mouse over the body, and leaves with it.
  Eigen::Vector3d n;
  ASSERT_EQ(view->pickAt(front, p, &n), id);
  EXPECT_LT(n.y(), -0.9) << n.transpose(); // the front faces anterior (-y)
  emit view->hovered(id, p, n, Qt::NoModifier);
  EXPECT_TRUE(view->brushRingShown());
  emit view->hovered(-1, p, n, Qt::NoModifier);
  EXPECT_FALSE(view->brushRingShown());

  // Two strokes; the body in the scene follows the sculpture; each is one undo command.
  QUndoStack* undo = window.scene()->undoStack();
  const int commands = undo->count();
  ASSERT_TRUE(panel->brushAt(p, true));
  ASSERT_TRUE(panel->brushAt(p + Eigen::Vector3d(0, 0, 10), false));
  panel->finishStroke();
  ASSERT_TRUE(panel->brushAt(p + Eigen::Vector3d(20, 0, -30), true));
  panel->finishStroke();
  ASSERT_EQ(panel->strokes().size(), 2u);
  EXPECT_EQ(undo->count(), commands + 2);
  // The drag's 10 mm filled in a point every quarter radius (10 mm): one point.
  EXPECT_EQ(panel->strokes().front().points.size(), 2u);
  QTest::qWait(200);
  const TriangleMesh* sculpted = panel->sculpted();
  ASSERT_NE(sculpted, nullptr);
  const auto body = window.scene()->find(id);
  ASSERT_TRUE(body && body->mesh);
  EXPECT_EQ(body->mesh->points, sculpted->points);
  const TriangleMesh original = readModelFolder(modelFolder()).body;
  std::size_t nearest = 0;
  for (std::size_t i = 0; i < original.points.size(); ++i)
  {
    if ((original.points[i] - p).norm() < (original.points[nearest] - p).norm())
    {
      nearest = i;
    }
  }
  const double lift = (sculpted->points[nearest] - original.points[nearest]).norm();
  EXPECT_GT(lift, 3.0); // the depth at the centre, and the second point's share
  EXPECT_LT(lift, 9.0);

  const auto sameBits = [](const TriangleMesh& a, const TriangleMesh& b)
  {
    return a.points.size() == b.points.size() &&
      std::memcmp(a.points.data(), b.points.data(), sizeof(Eigen::Vector3d) * a.points.size()) == 0;
  };
  const std::vector<Eigen::Vector3d> twoStrokes = sculpted->points;

  // Undo: the same bits as the first stroke replayed alone; redo: both strokes again.
  undo->undo();
  ASSERT_EQ(panel->strokes().size(), 1u);
  FatSculpture replay(original);
  replay.apply(panel->strokes().front());
  EXPECT_TRUE(sameBits(*panel->sculpted(), replay.sculpted()));
  EXPECT_EQ(window.scene()->find(id)->mesh->points, panel->sculpted()->points);
  undo->redo();
  ASSERT_EQ(panel->strokes().size(), 2u);
  EXPECT_EQ(panel->sculpted()->points, twoStrokes);

  // Shift removes: a stroke of negative depth, and the fat there gets thinner (never below the skin).
  ASSERT_TRUE(panel->brushAt(p, true, Qt::ShiftModifier));
  panel->finishStroke();
  ASSERT_EQ(panel->strokes().size(), 3u);
  EXPECT_LT(panel->strokes().back().depth, 0);
  EXPECT_LT((panel->sculpted()->points[nearest] - original.points[nearest]).norm(), lift - 1.0);
  undo->undo();
  ASSERT_EQ(panel->strokes().size(), 2u);
  EXPECT_EQ(panel->sculpted()->points, twoStrokes);

  // A no-fat line painted across the brushed place: the vertices it marks stay on the skin.
  panel->setTool(FatPanel::Tool::PaintNoFat);
  ASSERT_TRUE(panel->brushAt(p + Eigen::Vector3d(-30, 0, 0), true));
  ASSERT_TRUE(panel->brushAt(p + Eigen::Vector3d(30, 0, 0), false));
  panel->finishStroke();
  panel->setTool(FatPanel::Tool::AddFat);
  ASSERT_EQ(panel->paintedLines().size(), 1u);
  EXPECT_EQ(panel->strokes().size(), 2u);
  EXPECT_LT((panel->sculpted()->points[nearest] - original.points[nearest]).norm(), 1e-9);
  // The files replayed as `gravida fat` does (marks, then the strokes): the same bits.
  const fs::path files = gravida::testing::scratchPath("fat-gui", "files");
  fs::create_directories(files);
  writeFatStrokes(files / "strokes.json", panel->strokes());
  writeNoFatMarks(files / "marks.json", panel->marks());
  FatSculpture fromFiles(original);
  fromFiles.markNoFat(readNoFatMarks(files / "marks.json"));
  for (const auto& s : readFatStrokes(files / "strokes.json"))
  {
    fromFiles.apply(s);
  }
  EXPECT_TRUE(sameBits(*panel->sculpted(), fromFiles.sculpted()));
  undo->undo(); // the line
  EXPECT_TRUE(panel->paintedLines().empty());
  EXPECT_EQ(panel->sculpted()->points, twoStrokes);
  undo->undo(); // the second stroke
  ASSERT_EQ(panel->strokes().size(), 1u);

  // The layer, in the background.
  QSignalSpy built(panel, &FatPanel::built);
  ASSERT_TRUE(panel->buildLayer(true));
  ASSERT_TRUE(built.wait(120000));
  ASSERT_EQ(built.count(), 1);
  EXPECT_TRUE(built.at(0).at(0).toBool());
  ASSERT_TRUE(panel->result());
  const FatLayerResult& r = *panel->result();
  EXPECT_GT(r.volume.tetrahedra.size(), 100u);
  EXPECT_NEAR(r.volume.tetrahedraVolume, r.betweenVolume, 0.01 * r.betweenVolume);
  ASSERT_TRUE(r.settled);
  EXPECT_TRUE(r.settled->settle.converged);
  bool shown = false;
  for (const auto& o : window.scene()->objects())
  {
    shown = shown || (o->name == "subcutaneous fat" && o->group == group.toStdString() + "/fat");
  }
  EXPECT_TRUE(shown);
  EXPECT_FALSE(panel->results()->toPlainText().isEmpty());
  // On request, the tetrahedra themselves: four faces each, drawn as edges, no slice outlines.
  panel->showTetrahedra(true);
  const auto tets = window.scene()->find(panel->tetrahedraObjectId());
  ASSERT_TRUE(tets && tets->mesh);
  EXPECT_EQ(tets->mesh->triangles.size(), 4 * r.volume.tetrahedra.size());
  EXPECT_TRUE(tets->wireframe);
  EXPECT_FALSE(tets->outline);
  panel->showTetrahedra(false);
  EXPECT_FALSE(window.scene()->find(tets->id));

  // The voxel tool takes the scene's model with its layer: the fat's voxels hold the tetrahedra's
  // volume within a tenth of a voxel layer over the layer's surface (the voxel model's own bound:
  // the layer is 0.5-6 mm thick, a few voxels at most).
  VoxelPanel* voxels = window.voxelPanel();
  voxels->selectModel(group);
  voxels->setSpacing(1.5);
  QSignalSpy voxelized(voxels, &VoxelPanel::voxelized);
  ASSERT_TRUE(voxels->voxelize());
  ASSERT_TRUE(voxelized.wait(120000));
  ASSERT_TRUE(voxelized.at(0).at(0).toBool());
  const VoxelModel& vm = *voxels->result();
  bool found = false;
  for (std::size_t i = 0; i < vm.tissues.size(); ++i)
  {
    if (vm.tissues[i]->name == "subcutaneous fat")
    {
      found = true;
      const auto& f = vm.figures[i];
      const double fat = double(f.voxels) * vm.labels.geometry.voxelVolume();
      EXPECT_NEAR(f.meshVolume, r.volume.tetrahedraVolume, 0.01 * r.volume.tetrahedraVolume);
      EXPECT_NEAR(fat, r.volume.tetrahedraVolume, 0.1 * f.meshArea * 1.5);
      EXPECT_TRUE(f.volumeAgrees);
    }
  }
  EXPECT_TRUE(found);

  // The body closed: its fat edits are not put back on another body (there is none left here).
  const std::size_t strokesBefore = panel->strokes().size();
  window.scene()->remove(id);
  EXPECT_FALSE(panel->bodyGroups().contains(group));
  undo->undo();
  undo->redo();
  EXPECT_TRUE(panel->strokes().empty()) << strokesBefore;
}
