// The standing posture on a model whose geometry is known: an ellipsoidal trunk, a spherical unit
// in front of the femoral-head axis. Turning it 35 degrees fundus forward must push the abdominal
// wall out, keep the wall thickness, leave the far body and the point order alone.
#include "AnalyticMeshes.h"
#include "PhysicsSupport.h"
#include "PostureSimulation.h"
#include "TriangleMeshDistance.h"
#include "VtkMeshConversion.h"
#include "vtkGravidaPostureDeformation.h"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <cmath>

using namespace gravida;

namespace
{
WomanModel sphereInTrunk()
{
  return gravida::testing::sphereInTrunkModel();
}
} // namespace

TEST(StandingPosture, TheUnitTurnsAndPushesTheAbdominalWallOut)
{
  const WomanModel model = sphereInTrunk();
  PostureOptions o;
  o.fixedBeyond = 250;
  const PostureResult r = simulatePosture(model, o);
  const PostureReport& rep = r.report;
  std::printf(
    "posture: %s in %d steps (%ld CG), %.2f s; max displacement %.1f mm, shortfall %.2f mm, "
    "penetration %.3f mm, skin-uterus min %.1f -> %.1f mm\n",
    rep.converged ? "converged" : "NOT converged",
    rep.steps,
    rep.cgIterations,
    rep.seconds,
    rep.maxDisplacement,
    rep.contactViolation,
    rep.maxPenetration,
    rep.skinToUterusBefore.min,
    rep.skinToUterusAfter.min);
  ASSERT_TRUE(rep.converged);
  EXPECT_EQ(rep.invertedCells, 0u);
  // The unit turned by 35 degrees about the femoral heads: its centre went by Rodrigues' formula.
  const Eigen::Vector3d pivot(0, 0, 800), c(0, -30, 880);
  const Eigen::Vector3d expected =
    pivot + Eigen::AngleAxisd(35 * M_PI / 180, Eigen::Vector3d::UnitX()) * (c - pivot);
  EXPECT_LT((r.ufuMotion * c - expected).norm(), 1e-6);
  EXPECT_NEAR(rep.ufuRotationDegrees, 35, 1e-6);
  // The same body points, in the same order, and the same triangles.
  ASSERT_EQ(r.model.body.points.size(), model.body.points.size());
  EXPECT_EQ(r.model.body.triangles, model.body.triangles);
  EXPECT_TRUE(computeMeshProperties(r.model.body).closed);
  // The unit would stand 25 mm out of the skin: the wall was pushed out by about that much and
  // more, forward.
  EXPECT_GT(rep.maxDisplacement, 25);
  double forward = 0;
  for (std::size_t i = 0; i < model.body.points.size(); ++i)
  {
    forward = std::max(forward, model.body.points[i].y() - r.model.body.points[i].y());
  }
  EXPECT_GT(forward, 25);
  // The wall thickness holds (within the stated tolerance) and no skin point is in the unit.
  EXPECT_LE(rep.contactViolation, o.contactTolerance);
  EXPECT_LE(rep.maxPenetration, 0.5);
  const TriangleMeshDistance ufu(r.model.ufuCollision);
  double closest = 1e9;
  for (const auto& p : r.model.body.points)
  {
    closest = std::min(closest, ufu.signedDistance(p));
  }
  EXPECT_GE(closest, o.wallThickness - o.contactTolerance);
  // Nothing farther than fixedBeyond from the uterus moved.
  EXPECT_EQ(rep.farPointsMoved, 0u);
  const TriangleMeshDistance uterus(model.ufu[0].mesh);
  std::size_t far = 0;
  for (std::size_t i = 0; i < model.body.points.size(); ++i)
  {
    if (uterus.closest(model.body.points[i]).distance > o.fixedBeyond)
    {
      ++far;
      ASSERT_EQ((r.model.body.points[i] - model.body.points[i]).norm(), 0.0) << i;
    }
  }
  EXPECT_GT(far, 100u);
  // The skin-to-uterus distance is kept near the wall thickness where it was pushed.
  EXPECT_GE(rep.skinToUterusAfter.min, o.wallThickness - o.contactTolerance);
}

TEST(StandingPosture, AUnitTurnedIntoABoneIsFound)
{
  // A ball of radius 50 (the unit) turned 35 degrees about the femoral-head axis, a bone ball of
  // radius 10 centred on the point of the turned unit farthest from where it was: after the turn
  // the unit reaches 10 mm into that bone, at rest not at all; a bone far away is left out.
  const Eigen::Vector3d c(0, -30, 880), pivot(0, 0, 800);
  const TriangleMesh unit = gravida::testing::icosphere(50, 5);
  TriangleMesh placed = unit;
  for (auto& p : placed.points)
  {
    p += c;
  }
  Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
  turn.translate(pivot).rotate(Eigen::AngleAxisd(35 * M_PI / 180, Eigen::Vector3d::UnitX())).translate(-pivot);
  Eigen::Vector3d far = turn * placed.points[0];
  for (const auto& p : placed.points)
  {
    if (((turn * p) - c).norm() > (far - c).norm())
    {
      far = turn * p;
    }
  }
  ASSERT_GT((far - c).norm(), 60); // the bone lies clear of the unit at rest
  std::vector<NamedMesh> skeleton(2);
  skeleton[0].name = "far bone";
  skeleton[0].mesh = gravida::testing::icosphere(10, 4);
  for (auto& p : skeleton[0].mesh.points)
  {
    p += Eigen::Vector3d(0, 200, 600);
  }
  skeleton[1].name = "pubis";
  skeleton[1].mesh = gravida::testing::icosphere(10, 5);
  for (auto& p : skeleton[1].mesh.points)
  {
    p += far;
  }
  EXPECT_TRUE(unitInsideBones(placed, Eigen::Isometry3d::Identity(), skeleton).empty());
  const std::vector<BoneOverlap> after = unitInsideBones(placed, turn, skeleton);
  ASSERT_EQ(after.size(), 1u);
  EXPECT_EQ(after[0].bone, "pubis");
  EXPECT_NEAR(after[0].depth, 10, 0.05);
  EXPECT_GT(after[0].points, 10u);
}

// Skin over a bone moves with the skeleton (the thin skin over L1's spinous process went inwards
// past it in the 32-week model standing): a bone ball just under the flank (its outside 1 mm under
// the skin) holds the skin within boneCover of it where it is, while the unit pushes the wall out;
// without the rule that skin moves.
TEST(StandingPosture, TheSkinOverABoneStaysWithTheSkeleton)
{
  WomanModel model = sphereInTrunk();
  NamedMesh bone{ "iliac crest", gravida::testing::icosphere(8, 4) };
  const double y = -40, z = 880;
  const double skinX = 150 * std::sqrt(1 - (y / 100) * (y / 100) - std::pow((z - 900) / 300, 2));
  for (auto& p : bone.mesh.points)
  {
    p += Eigen::Vector3d(skinX - 9, y, z);
  }
  model.skeleton.push_back(bone);
  const TriangleMeshDistance boneSurface(bone.mesh);
  auto largestMoveNearTheBone = [&](const PostureResult& r, double cover, std::size_t* count)
  {
    double largest = 0;
    *count = 0;
    for (std::size_t i = 0; i < model.body.points.size(); ++i)
    {
      if (boneSurface.closest(model.body.points[i]).distance < cover)
      {
        ++*count;
        largest = std::max(largest, (r.model.body.points[i] - model.body.points[i]).norm());
      }
    }
    return largest;
  };
  PostureOptions o;
  o.fixedBeyond = 250;
  o.keepClearOfSkeleton = false;
  const PostureResult held = simulatePosture(model, o);
  EXPECT_TRUE(held.report.converged);
  EXPECT_GT(held.report.boneCoverNodes, 0u);
  std::size_t near = 0;
  EXPECT_LT(largestMoveNearTheBone(held, o.boneCover, &near), 1e-9);
  EXPECT_GT(near, 3u);
  EXPECT_EQ(held.report.boneCoverSkinPoints, near);
  EXPECT_DOUBLE_EQ(held.report.boneCover, o.boneCover);

  o.boneCover = 0;
  const PostureResult free = simulatePosture(model, o);
  EXPECT_EQ(free.report.boneCoverNodes, 0u);
  EXPECT_GT(largestMoveNearTheBone(free, 5, &near), 0.1) << "the set-up must move that skin";
}

TEST(StandingPosture, SupineLeavesTheModelAsItWas)
{
  const WomanModel model = sphereInTrunk();
  PostureOptions o;
  o.posture = Posture::Supine;
  const PostureResult r = simulatePosture(model, o);
  EXPECT_TRUE(r.report.converged);
  EXPECT_LT(r.report.maxDisplacement, 1e-9);
  EXPECT_LT((r.ufuMotion.matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
}

TEST(StandingPosture, BadModelsAndOptionsAreRefusedByName)
{
  WomanModel model = sphereInTrunk();
  PostureOptions o;
  o.material.poissonRatio = 0.5;
  EXPECT_THROW(simulatePosture(model, o), std::invalid_argument);
  o = {};
  o.material.youngModulus = 0;
  EXPECT_THROW(simulatePosture(model, o), std::invalid_argument);
  o = {};
  o.boneCover = -1;
  EXPECT_THROW(simulatePosture(model, o), std::invalid_argument);
  o = {};
  o.solver.timeStep = -0.01;
  EXPECT_THROW(simulatePosture(model, o), std::invalid_argument);
  o = {};
  WomanModel noLandmark = model;
  noLandmark.landmarks.pop_back();
  try
  {
    simulatePosture(noLandmark, o);
    FAIL() << "a model without its L3/L4 disc was simulated";
  }
  catch (const PostureInputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("L3L4Disc"), std::string::npos) << e.what();
  }
  WomanModel noCollision = model;
  noCollision.ufuCollision = {};
  EXPECT_THROW(simulatePosture(noCollision, o), PostureInputError);
}

TEST(StandingPosture, TheVtkFilterDeformsTheBodyAndReportsItsFigures)
{
  const WomanModel model = sphereInTrunk();
  vtkNew<vtkGravidaPostureDeformation> filter;
  filter->SetInputData(0, toPolyData(model.body));
  filter->SetInputData(1, toPolyData(model.ufuCollision));
  filter->SetInputData(2, toPolyData(model.ufu[0].mesh));
  filter->SetRightFemoralHead(-80, 0, 800);
  filter->SetLeftFemoralHead(80, 0, 800);
  filter->SetL3L4Disc(0, 40, 950);
  filter->Update();
  ASSERT_TRUE(filter->GetLastError().empty()) << filter->GetLastError();
  vtkPolyData* out = filter->GetOutput();
  ASSERT_EQ(out->GetNumberOfPoints(), vtkIdType(model.body.points.size()));
  EXPECT_EQ(out->GetNumberOfPolys(), vtkIdType(model.body.triangles.size()));
  vtkDataArray* d = out->GetPointData()->GetArray("displacement_mm");
  ASSERT_NE(d, nullptr);
  EXPECT_GT(d->GetRange()[1], 25);
  EXPECT_EQ(out->GetFieldData()->GetArray("Converged")->GetTuple1(0), 1.0);
  // Coincident femoral heads: an error, no output.
  vtkNew<vtkGravidaPostureDeformation> bad;
  bad->SetInputData(0, toPolyData(model.body));
  bad->SetInputData(1, toPolyData(model.ufuCollision));
  bad->SetRightFemoralHead(0, 0, 800);
  bad->SetLeftFemoralHead(0, 0, 800);
  bad->SetL3L4Disc(0, 40, 950);
  vtkObject::GlobalWarningDisplayOff();
  bad->Update();
  vtkObject::GlobalWarningDisplayOn();
  EXPECT_NE(bad->GetLastError().find("coincide"), std::string::npos) << bad->GetLastError();
}

TEST(StandingPosture, StepByStepGivesTheSameModelAsOneCall)
{
  const WomanModel model = sphereInTrunk();
  PostureOptions o;
  o.fixedBeyond = 250;
  PostureSimulator sim(model, o);
  EXPECT_EQ(sim.stage(), PostureSimulator::Stage::Motion);
  EXPECT_NEAR(sim.duration(), 1.0, 1e-12);
  int motion = 0, equilibrium = 0;
  double lastTime = 0;
  while (sim.stage() != PostureSimulator::Stage::Done)
  {
    const bool inMotion = sim.stage() == PostureSimulator::Stage::Motion;
    sim.step();
    if (inMotion)
    {
      ++motion;
      EXPECT_NEAR(sim.time() - lastTime, o.solver.timeStep, 1e-12);
      lastTime = sim.time();
    }
    else
    {
      ++equilibrium;
    }
    if (motion == 25 && inMotion)
    {
      // Half way: the unit has turned part of the way (eased motion: half the angle at half time).
      const double angle = Eigen::AngleAxisd(sim.ufuMotion().linear()).angle() * 180 / M_PI;
      EXPECT_NEAR(angle, 17.5, 1e-6);
    }
  }
  EXPECT_EQ(motion, 50);
  EXPECT_GT(equilibrium, 0);
  const std::vector<Eigen::Vector3d> stepped = sim.body();
  const PostureResult r = sim.result();
  const PostureResult once = simulatePosture(model, o);
  ASSERT_EQ(stepped.size(), once.model.body.points.size());
  for (std::size_t i = 0; i < stepped.size(); ++i)
  {
    ASSERT_EQ(stepped[i], r.model.body.points[i]) << i;
    ASSERT_LT((stepped[i] - once.model.body.points[i]).norm(), 1e-9) << i;
  }
  EXPECT_EQ(r.report.steps, once.report.steps);
}
