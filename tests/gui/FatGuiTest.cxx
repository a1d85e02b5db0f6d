// The fat tool driven as a user drives it: a model folder (an ellipsoidal trunk, PhysicsSupport.h)
// opened, a point picked on the body in the 3-D view (on the ellipsoid: its implicit equation),
// strokes brushed there (the body in the scene is the sculpted skin, moved outward by the depth
// at the centre), a stroke undone (the same bits as a replay of the others), and the layer built
// in the background (its tetrahedra hold the volume between the skins within 1 %, and it is shown).
#include "AnalyticMeshes.h"
#include "PhysicsSupport.h"
#include "TrunkModel.h"
#include "TestSupport.h"

#include "DataLoader.h"
#include "FatPanel.h"
#include "MainWindow.h"
#include "ModelFolder.h"
#include "Scene.h"
#include "VolumeView.h"

#include <QSignalSpy>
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
  window.setQuiet(true);
  window.resize(1300, 850);
  window.addLoaded(loadPaths({ modelFolder() }));
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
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

  // Two strokes; the body in the scene follows the sculpture.
  ASSERT_TRUE(panel->brushAt(p, true));
  ASSERT_TRUE(panel->brushAt(p + Eigen::Vector3d(0, 0, 10), false));
  ASSERT_TRUE(panel->brushAt(p + Eigen::Vector3d(20, 0, -30), true));
  ASSERT_EQ(panel->strokes().size(), 2u);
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

  // Undo: the same bits as the first stroke replayed alone.
  panel->undoStroke();
  ASSERT_EQ(panel->strokes().size(), 1u);
  FatSculpture replay(original);
  replay.apply(panel->strokes().front());
  ASSERT_EQ(panel->sculpted()->points.size(), replay.sculpted().points.size());
  EXPECT_EQ(0,
    std::memcmp(panel->sculpted()->points.data(),
      replay.sculpted().points.data(),
      sizeof(Eigen::Vector3d) * replay.sculpted().points.size()));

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
    shown = shown || (o->name == "subcutaneous fat" && o->group == group.toStdString());
  }
  EXPECT_TRUE(shown);
  EXPECT_FALSE(panel->results()->toPlainText().isEmpty());
}
