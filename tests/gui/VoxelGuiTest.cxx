// The voxel tool driven as a user drives it: a model folder (an ellipsoidal trunk holding a ball,
// PhysicsSupport.h) opened, voxelised in the background at 3 mm, the grid shown as the slices'
// label map (the others hidden) and paged voxel by voxel, the status bar naming the tissue under
// the crosshair with its properties, the table's volumes against the ellipsoid's and the ball's
// own, and the voxel model saved as `gravida voxelize` writes it (read back: the same voxels).
#include "GuiWindow.h"
#include "PhysicsSupport.h"
#include "TrunkModel.h"
#include "TestSupport.h"

#include "DataLoader.h"
#include "MainWindow.h"
#include "ModelFolder.h"
#include "TriangleMesh.h"
#include "Scene.h"
#include "SliceView.h"
#include "ViewGrid.h"
#include "VoxelPanel.h"

#include <QSignalSpy>
#include <QTableWidget>
#include <QTest>

#include <gtest/gtest.h>

#include <cmath>

using namespace gravida;
namespace fs = std::filesystem;

TEST(VoxelTool, VoxelisesAModelPagesItAndSavesIt)
{
  const fs::path& folder = gravida::testing::trunkModelFolder("voxel-gui");
  MainWindow window;
  ASSERT_TRUE(gravida::testing::showWindow(window, { folder }));
  VoxelPanel* panel = window.voxelPanel();
  ASSERT_NE(panel, nullptr);
  const QString group = QString::fromStdString(folder.filename().string());
  ASSERT_TRUE(panel->modelGroups().contains(group));
  panel->selectModel(group);
  panel->setSpacing(3);
  panel->setFrequency(128e6);

  QSignalSpy done(panel, &VoxelPanel::voxelized);
  ASSERT_TRUE(panel->voxelize());
  ASSERT_TRUE(done.wait(120000));
  ASSERT_TRUE(done.at(0).at(0).toBool());
  ASSERT_TRUE(panel->result());
  const VoxelModel& vm = *panel->result();
  const ImageGeometry& g = vm.labels.geometry;
  EXPECT_DOUBLE_EQ(g.spacing[0], 3.0);

  // Volumes: the trunk (body and the ball together) and the ball, against their own meshes and
  // the closed forms 4/3 pi abc.
  const WomanModel model = readModelFolder(folder);
  double body = 0, ball = 0;
  for (std::size_t i = 0; i < vm.tissues.size(); ++i)
  {
    const double v = double(vm.figures[i].voxels) * g.voxelVolume();
    (vm.tissues[i]->name == "uterine wall" ? ball : body) += v;
  }
  const double trunk = 4.0 / 3.0 * M_PI * 150 * 100 * 300, sphere = 4.0 / 3.0 * M_PI * 50 * 50 * 50;
  EXPECT_NEAR(body + ball, signedVolume(model.body), 0.01 * trunk);
  EXPECT_NEAR(body + ball, trunk, 0.02 * trunk);
  EXPECT_NEAR(ball, signedVolume(model.ufu.front().mesh), 0.03 * sphere);
  EXPECT_EQ(panel->table()->rowCount(), int(vm.tissues.size()));

  // The voxel model is the label map the slices show; the others are hidden.
  const auto shown = window.scene()->firstVisible(ObjectKind::Labels);
  ASSERT_TRUE(shown);
  EXPECT_EQ(shown->id, panel->voxelObjectId());
  const auto reference = window.scene()->referenceGeometry();
  ASSERT_TRUE(reference);
  EXPECT_EQ(reference->size, g.size);

  // The crosshair in the ball: the status bar names it with its properties at 128 MHz.
  window.scene()->setCrosshair({ 0, -30, 880 });
  QTest::qWait(50);
  const QString status = window.statusText();
  EXPECT_TRUE(status.contains("uterine wall")) << status.toStdString();
  EXPECT_TRUE(status.contains("S/m")) << status.toStdString();
  EXPECT_TRUE(status.contains("128 MHz")) << status.toStdString();

  // Paging: one step of the axial view is one voxel layer, on the voxels' centres.
  SliceView* axial = window.views()->slice(0);
  axial->stepSlice(1);
  const double z0 = window.scene()->crosshair().z();
  const double k0 = (z0 - g.origin.z()) / g.spacing[2];
  EXPECT_NEAR(k0, std::round(k0), 1e-9);
  axial->stepSlice(1);
  EXPECT_NEAR(window.scene()->crosshair().z() - z0, 3.0, 1e-9);
  axial->stepSlice(-2);

  // Saved as gravida voxelize writes it, and read back: the same voxels.
  const fs::path out = gravida::testing::scratchPath("voxel-gui", "voxels");
  panel->save(out);
  for (const char* f : { "labels.nii.gz", "labels.mha", "labels.txt", "tissues.csv", "report.json",
         "axial.png", "gprmax/model.h5" })
  {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const LoadedData back = loadPaths({ out });
  bool same = false;
  for (const auto& o : back.objects)
  {
    if (o->kind == ObjectKind::Labels)
    {
      ASSERT_EQ(o->labels->data.size(), vm.labels.data.size());
      same = std::equal(vm.labels.data.begin(), vm.labels.data.end(), o->labels->data.begin());
    }
  }
  EXPECT_TRUE(same);
}
