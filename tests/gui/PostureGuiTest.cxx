// The physics tool driven as a user drives it: a model folder (an ellipsoidal trunk with a
// spherical unit, PhysicsSupport.h) opened, the posture stepped, run, paused, run to the end and
// reset. Truth: the unit's rotation by Rodrigues' formula about the femoral heads, the body's
// points back to what was read.
#include "GuiWindow.h"
#include "AnalyticMeshes.h"
#include "PhysicsSupport.h"
#include "TrunkModel.h"
#include "TestSupport.h"

#include "BackgroundJob.h"
#include "DataLoader.h"
#include "MainWindow.h"
#include "ModelFolder.h"
#include "PosturePanel.h"
#include "Scene.h"

#include <QElapsedTimer>
#include <QLabel>
#include <QSignalSpy>
#include <QTest>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

using namespace gravida;
namespace fs = std::filesystem;

namespace
{
const fs::path& modelFolder()
{
  return gravida::testing::trunkModelFolder("posture-gui");
}

template<typename Condition>
bool waitFor(Condition done, int ms)
{
  QElapsedTimer t;
  t.start();
  while (!done() && t.elapsed() < ms)
  {
    QTest::qWait(20);
  }
  return done();
}

SceneObjectPtr objectNamed(Scene* scene, const std::string& name, const std::string& group)
{
  for (const auto& o : scene->objects())
  {
    if (o->name == name && o->group == group)
    {
      return o;
    }
  }
  return nullptr;
}
} // namespace

TEST(PostureTool, StepsRunsPausesFinishesAndResets)
{
  MainWindow window;
  ASSERT_TRUE(gravida::testing::showWindow(window, { modelFolder() }));
  PosturePanel* panel = window.posturePanel();
  const QString group = QString::fromStdString(modelFolder().filename().string());
  ASSERT_TRUE(panel->modelGroups().contains(group)) << panel->modelGroups().join(",").toStdString();
  panel->selectModel(group);
  Scene* scene = window.scene();
  const auto body = objectNamed(scene, "body", group.toStdString());
  const auto uterus = objectNamed(scene, "uterine wall", group.toStdString() + "/ufu");
  ASSERT_TRUE(body && uterus);
  const auto bodyAtRest = body->mesh;
  const TriangleMesh uterusAtRest = *uterus->mesh;

  // One step: the lattice is built and the motion begins.
  QSignalSpy stopped(panel, &PosturePanel::stopped);
  ASSERT_TRUE(panel->step());
  ASSERT_TRUE(waitFor([&] { return !panel->isRunning(); }, 60000));
  ASSERT_NE(panel->simulator(), nullptr);
  EXPECT_EQ(panel->simulator()->stage(), PostureSimulator::Stage::Motion);
  EXPECT_NEAR(panel->simulator()->time(), 0.02, 1e-12);
  EXPECT_FALSE(window.currentJob());

  // Run, and pause at the first live frame the views receive.
  QSignalSpy updated(panel, &PosturePanel::updated);
  ASSERT_TRUE(panel->run());
  ASSERT_TRUE(waitFor([&] { return updated.count() > 0 || !panel->isRunning(); }, 60000));
  panel->pause();
  ASSERT_TRUE(waitFor([&] { return !panel->isRunning(); }, 60000));
  const double pausedAt = panel->simulator()->time();
  std::printf("paused at %.3f s: %s\n", pausedAt, panel->status()->text().toStdString().c_str());
  EXPECT_GT(pausedAt, 0.02);
  // Paused: the unit's meshes carry its motion so far (baked), exactly the rotation.
  const Eigen::Isometry3d m = panel->simulator()->ufuMotion();
  const auto& moved = objectNamed(scene, "uterine wall", group.toStdString() + "/ufu")->mesh;
  ASSERT_EQ(moved->points.size(), uterusAtRest.points.size());
  EXPECT_LT((moved->points[7] - m * uterusAtRest.points[7]).norm(), 1e-9);
  EXPECT_TRUE(uterus->motion.isApprox(Eigen::Isometry3d::Identity()));

  // Run to the end: converged, the unit turned by 35 degrees about the femoral heads.
  ASSERT_TRUE(panel->run());
  ASSERT_TRUE(waitFor([&] { return !panel->isRunning(); }, 120000));
  std::printf("after the run: %s\n", panel->status()->text().toStdString().c_str());
  ASSERT_TRUE(panel->result().has_value());
  EXPECT_TRUE(panel->result()->report.converged);
  EXPECT_EQ(panel->simulator()->stage(), PostureSimulator::Stage::Done);
  const Eigen::Vector3d pivot(0, 0, 800);
  const Eigen::Matrix3d R =
    Eigen::AngleAxisd(35 * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const auto& turned = objectNamed(scene, "uterine wall", group.toStdString() + "/ufu")->mesh;
  for (std::size_t i = 0; i < turned->points.size(); i += 101)
  {
    ASSERT_LT((turned->points[i] - (pivot + R * (uterusAtRest.points[i] - pivot))).norm(), 1e-6)
      << i;
  }
  // The body shown is the deformed one, point for point.
  const auto& shown = objectNamed(scene, "body", group.toStdString())->mesh;
  ASSERT_EQ(shown->points.size(), panel->result()->model.body.points.size());
  EXPECT_EQ(shown->points[123], panel->result()->model.body.points[123]);
  EXPECT_GT(panel->result()->report.maxDisplacement, 25);
  EXPECT_FALSE(panel->run()); // finished: Reset first

  // Reset: the model as it was read.
  panel->reset();
  EXPECT_EQ(panel->simulator(), nullptr);
  EXPECT_EQ(objectNamed(scene, "body", group.toStdString())->mesh, bodyAtRest);
  EXPECT_EQ(objectNamed(scene, "uterine wall", group.toStdString() + "/ufu")->mesh->points[7],
    uterusAtRest.points[7]);
  EXPECT_GE(stopped.count(), 3);
}
