// The deformation that makes a body host the uterus, on analytic shapes whose answer is known:
// a ball of a body around a uterus ball that sticks out of it, with and without a maternal bulk
// (a larger ball cut by a field of view), and the lateral misfit of a uterus wider than the body.
#include "ImplicitSurfaceMesher.h"
#include "MeshSelfIntersection.h"
#include "TriangleMeshDistance.h"
#include "UterusHosting.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace gravida;
using Vec = Eigen::Vector3d;

namespace
{
TriangleMesh ball(const Vec& c, double r, double spacing = 3.0)
{
  ImplicitMeshOptions o;
  o.spacing = spacing;
  return meshImplicitFunction([&](const Vec& p) { return (p - c).norm() - r; },
    Box3{ c - Vec::Constant(r + 2 * spacing), c + Vec::Constant(r + 2 * spacing) },
    o);
}

/// A ball cut by a box: max of the ball and the box (a reconstruction's cap at the image's edge).
TriangleMesh cutBall(const Vec& c, double r, const Box3& view)
{
  ImplicitMeshOptions o;
  o.spacing = 3.0;
  auto f = [&](const Vec& p)
  {
    const double box = std::max((view.lo - p).maxCoeff(), (p - view.hi).maxCoeff());
    return std::max((p - c).norm() - r, box);
  };
  return meshImplicitFunction(f, Box3{ c - Vec::Constant(r + 6), c + Vec::Constant(r + 6) }, o);
}

/// The body points farther than fixedBeyond from the uterus, each checked unmoved (a failure
/// names the point); how many there were.
std::size_t farPointsUnmoved(const TriangleMesh& body,
  const std::vector<Vec>& moved,
  const TriangleMesh& uterus,
  double fixedBeyond)
{
  const TriangleMeshDistance u(uterus);
  std::size_t far = 0, farMoved = 0;
  for (std::size_t i = 0; i < body.points.size(); ++i)
  {
    if (u.closest(body.points[i]).distance > fixedBeyond)
    {
      ++far;
      if (moved[i] != body.points[i] && farMoved++ == 0)
      {
        ADD_FAILURE() << "point " << i << " moved, " << u.closest(body.points[i]).distance
                      << " mm from the uterus";
      }
    }
  }
  EXPECT_EQ(farMoved, 0u);
  return far;
}

double largestMove(const TriangleMesh& before, const std::vector<Vec>& after)
{
  double m = 0;
  for (std::size_t i = 0; i < after.size(); ++i)
  {
    m = std::max(m, (after[i] - before.points[i]).norm());
  }
  return m;
}
} // namespace

// The uterus (r 60 at 80 mm in front of the body's centre) sticks 40 mm out of a body ball (r 100):
// without a bulk the skin must be pushed out to the uterus grown by the wall, the far side of the
// body must stay, and the body keeps its points.
TEST(UterusHosting, EnclosesTheUterusWithTheWallAndLeavesTheFarSideAlone)
{
  const TriangleMesh body = ball(Vec::Zero(), 100);
  const TriangleMesh uterus = ball(Vec(0, -80, 0), 60, 2.0);
  UterusHostingOptions o;
  o.fixedBeyond = 100; // the far side of the body (more than 100 mm from the uterus) stays
  o.spineDepth = 30;
  UterusHostingReport report;
  const double wall = 10;
  const auto moved = hostUterus(body, {}, uterus, nullptr, wall, o, &report);
  ASSERT_EQ(moved.size(), body.points.size());
  EXPECT_TRUE(report.deformed);
  EXPECT_GT(report.wallTargets, 0u);

  TriangleMesh deformed = body;
  deformed.points = moved;
  const TriangleMeshDistance skin(deformed);
  // Every uterus point inside the deformed body, with (nearly) the wall in front of it.
  double shallowest = 1e300;
  for (const auto& p : uterus.points)
  {
    shallowest = std::min(shallowest, -skin.signedDistance(p));
  }
  // The targets are soft (dataWeight against the bending): within 2.5 mm of the wall.
  EXPECT_GT(shallowest, wall - 2.5);
  // Nothing farther than fixedBeyond from the uterus moved (the back of the ball lies up to 120 mm
  // from it).
  EXPECT_GT(farPointsUnmoved(body, moved, uterus, o.fixedBeyond), 100u);
  EXPECT_EQ(report.farPointsMoved, 0u);
  // Still a body: no triangle crosses another (CGAL), the bend at the rim of the pushed skin stays
  // a bend.
  const SelfIntersectionReport crossings = selfIntersections(deformed);
  EXPECT_TRUE(crossings.checked);
  EXPECT_EQ(crossings.pairs, 0u);
  const FoldFigures folds = foldFigures(body, moved);
  EXPECT_LT(folds.sharpestAfter, 120.0);
}

// A unit that already lies deep enough gives no target and no motion.
TEST(UterusHosting, AUterusThatFitsMovesNothing)
{
  const TriangleMesh body = ball(Vec::Zero(), 100);
  const TriangleMesh uterus = ball(Vec(0, -20, 0), 40, 2.0);
  UterusHostingReport report;
  const auto moved = hostUterus(body, {}, uterus, nullptr, 15, {}, &report);
  EXPECT_FALSE(report.deformed);
  EXPECT_EQ(largestMove(body, moved), 0.0);
}

// With a maternal bulk (a ball of r 130 about the same centre, cut by a field of view that holds
// its front half), the body (r 100) must follow the bulk's skin inside the view, both ways: the
// deformed skin lies on the r 130 sphere there, and the bulk's caps on the view's faces are not
// skin.
TEST(UterusHosting, FollowsTheMaternalBulkInsideTheFieldOfView)
{
  const TriangleMesh body = ball(Vec::Zero(), 100);
  const TriangleMesh uterus = ball(Vec(0, -40, 0), 50, 2.0);
  const Box3 view{ Vec(-200, -200, -90), Vec(200, 10, 90) };
  const TriangleMesh bulkMesh = cutBall(Vec::Zero(), 130, view);
  const BulkSkin bulk = extractBulkSkin({ &bulkMesh }, { &uterus });
  ASSERT_GT(bulk.points, 100u);
  // Cut: the back (hi y) and the top and bottom (z); the front and sides only touch the ball.
  EXPECT_TRUE(bulk.cut[4]);
  EXPECT_TRUE(bulk.cut[2]);
  EXPECT_TRUE(bulk.cut[5]);
  EXPECT_FALSE(bulk.cut[1]);
  EXPECT_FALSE(bulk.cut[0]);
  for (const auto& p : bulk.skin.points)
  {
    ASSERT_NEAR(p.norm(), 130, 1.0) << "a skin point off the sphere (a cap taken for skin)";
  }
  UterusHostingOptions o;
  o.spineDepth = 30;
  o.fixedBeyond = 400;
  o.aboveFundus = 200;
  UterusHostingReport report;
  const auto moved = hostUterus(body, {}, uterus, &bulk, 5, o, &report);
  EXPECT_TRUE(report.deformed);
  EXPECT_GT(report.bulkTargets, 100u);
  EXPECT_GT(report.fitPoints, 100u);
  EXPECT_LT(report.fitP95, 3.0) << "mean " << report.fitMean << " max " << report.fitMax;
  // Independent check: body points well inside the view sit on the r 130 sphere.
  std::vector<double> err;
  for (std::size_t i = 0; i < moved.size(); ++i)
  {
    const Vec& p = body.points[i];
    if (p.y() < -60 && std::abs(p.z()) < 40)
    {
      err.push_back(std::abs(moved[i].norm() - 130));
    }
  }
  ASSERT_FALSE(err.empty());
  std::sort(err.begin(), err.end());
  EXPECT_LT(err[err.size() * 95 / 100], 3.0);
  // Points behind the view (the back) moved less than the front (30 mm).
  double back = 0;
  for (std::size_t i = 0; i < moved.size(); ++i)
  {
    if (body.points[i].y() > 80)
    {
      back = std::max(back, (moved[i] - body.points[i]).norm());
    }
  }
  EXPECT_LT(back, 30.0 * 0.6);
  TriangleMesh deformed = body;
  deformed.points = moved;
  EXPECT_EQ(selfIntersections(deformed).pairs, 0u);
}

// Where the bulk fades towards the field of view's border (its top cut at z = 45), the faded
// target (at z = 30 two thirds of the way from the body's r 100 to the bulk's r 130: r 119) lies
// short of the uterus grown by the wall (r 124 + 5 there): the wall wins along the same ray, so
// the uterus keeps its wall up to the border (before, the fundus of a 32-week unit stuck out of
// the skin by 12.5 mm there).
TEST(UterusHosting, TheWallHoldsWhereTheBulkFadesAtTheBorder)
{
  const TriangleMesh body = ball(Vec::Zero(), 100);
  const TriangleMesh uterus = ball(Vec(0, -70, 30), 50, 2.0);
  const Box3 view{ Vec(-200, -200, -200), Vec(200, 10, 45) };
  const TriangleMesh bulkMesh = cutBall(Vec::Zero(), 130, view);
  const BulkSkin bulk = extractBulkSkin({ &bulkMesh }, { &uterus });
  ASSERT_TRUE(bulk.cut[5]); // the top
  UterusHostingOptions o;
  o.spineDepth = 20;
  o.fixedBeyond = 400;
  o.aboveFundus = 200; // only the view's border fades the bulk
  UterusHostingReport report;
  const double wall = 5;
  const auto moved = hostUterus(body, {}, uterus, &bulk, wall, o, &report);
  TriangleMesh deformed = body;
  deformed.points = moved;
  const TriangleMeshDistance skin(deformed);
  double shallowest = 1e300;
  Vec where = Vec::Zero();
  for (const auto& p : uterus.points)
  {
    const double depth = -skin.signedDistance(p);
    if (depth < shallowest)
    {
      shallowest = depth;
      where = p;
    }
  }
  EXPECT_GT(shallowest, wall - 2.5) << "at " << where.transpose() << "; wall targets " << report.wallTargets
                                    << ", bulk targets " << report.bulkTargets << ", rounds " << report.rounds
                                    << ", largest move " << report.maxDisplacement;
  EXPECT_EQ(selfIntersections(deformed).pairs, 0u);
}

// The image's trunk narrower than the body's skeleton (the iliac crest went 4 mm through the flank
// at 33 weeks): the body (r 100) follows a bulk of r 90, but a bone ball (r 10 at 82 mm to the
// front left, reaching r 92) must keep boneCover (5 mm) of skin over it. Without the bone given, the
// skin passes into it (the check can fail); with it, the skin stops where its ray comes within 5
// mm of the bone, and away from the bone it still follows the bulk. Where the rest skin already
// lies within the cover (a second bone 2 mm under it), it stays.
TEST(UterusHosting, TheSkinKeepsItsCoverOverTheBones)
{
  const TriangleMesh body = ball(Vec::Zero(), 100);
  const TriangleMesh uterus = ball(Vec(0, -40, 0), 30, 2.0);
  const TriangleMesh bone = ball(Vec(58, -58, 0), 10, 1.5);
  // A second bone on the other side lies already within the cover at rest (its top 2 mm under the
  // skin): the skin there stays where it is instead of following the bulk inwards.
  const TriangleMesh shallow = ball(Vec(-92, -92, 0) / std::sqrt(2.0), 6, 1.0);
  const Box3 view{ Vec(-200, -200, -60), Vec(200, 30, 60) };
  const TriangleMesh bulkMesh = cutBall(Vec::Zero(), 90, view);
  // The bone is the body's skeleton, not the image's: the bulk's skin runs through it.
  const BulkSkin bulk = extractBulkSkin({ &bulkMesh }, { &uterus });
  ASSERT_GT(bulk.points, 100u);
  UterusHostingOptions o;
  o.fixedBeyond = 400;
  o.aboveFundus = 200;
  o.chestBelowFundus = 0; // no chest in this scene: every target counts, as above the fundus
  auto deepestBoneOut = [&](const std::vector<Vec>& moved, const TriangleMesh& which)
  {
    TriangleMesh deformed = body;
    deformed.points = moved;
    const TriangleMeshDistance skin(deformed);
    double worst = -1e300; // the bone's vertex nearest the skin: signed distance (inside < 0)
    for (const auto& p : which.points)
    {
      worst = std::max(worst, skin.signedDistance(p));
    }
    return worst;
  };
  UterusHostingReport without;
  const auto free = hostUterus(body, {}, uterus, &bulk, 5, o, &without);
  EXPECT_EQ(without.boneStops, 0u);
  EXPECT_GT(deepestBoneOut(free, bone), 1.0) << "the bone should stick out of a skin that follows the bulk";
  EXPECT_GT(deepestBoneOut(free, shallow), 5.0);

  UterusHostingReport report;
  const auto moved = hostUterus(body, {}, uterus, &bulk, 5, o, &report, {}, { &bone, &shallow });
  EXPECT_GT(report.boneStops, 10u);
  EXPECT_DOUBLE_EQ(report.boneCover, o.boneCover);
  // Soft targets under the bending energy: within 1.5 mm of the cover.
  EXPECT_LT(deepestBoneOut(moved, bone), -(o.boneCover - 1.5));
  EXPECT_GT(deepestBoneOut(moved, bone), -(o.boneCover + 1.5)) << "the skin stops at the cover, not short of it";
  // Where the rest skin lies within the cover, it stays (2 mm over the bone, within the fit's give).
  EXPECT_LT(deepestBoneOut(moved, shallow), -0.5);
  EXPECT_GT(deepestBoneOut(moved, shallow), -3.5);
  // Away from the bones (the front) the skin is on the bulk's r 90 sphere.
  std::vector<double> err;
  for (std::size_t i = 0; i < moved.size(); ++i)
  {
    const Vec& p = body.points[i];
    if (p.y() < -20 && std::abs(p.z()) < 30 && std::abs(p.x()) < 20)
    {
      err.push_back(std::abs(moved[i].norm() - 90));
    }
  }
  ASSERT_GT(err.size(), 50u);
  std::sort(err.begin(), err.end());
  EXPECT_LT(err[err.size() * 95 / 100], 2.0);
  TriangleMesh deformed = body;
  deformed.points = moved;
  EXPECT_EQ(selfIntersections(deformed).pairs, 0u);
}

// Head, neck and arms (HostingExcluded) never move, whatever the targets.
TEST(UterusHosting, ExcludedPointsStay)
{
  const TriangleMesh body = ball(Vec::Zero(), 100);
  const TriangleMesh uterus = ball(Vec(0, -80, 0), 60, 2.0);
  std::vector<std::uint8_t> roles(body.points.size(), HostingTarget);
  for (std::size_t i = 0; i < roles.size(); ++i)
  {
    if (body.points[i].z() > 50)
    {
      roles[i] = HostingExcluded;
    }
  }
  UterusHostingOptions o;
  o.spineDepth = 30;
  const auto moved = hostUterus(body, roles, uterus, nullptr, 10, o);
  for (std::size_t i = 0; i < roles.size(); ++i)
  {
    if (roles[i] == HostingExcluded)
    {
      ASSERT_EQ(moved[i], body.points[i]);
    }
  }
}

// A uterus 300 mm wide in a body 200 mm wide: the misfit says by how much, at which level; a
// uterus 100 mm wide fits.
TEST(UterusHosting, LateralMisfitOfAUterusWiderThanTheTrunk)
{
  ImplicitMeshOptions mo;
  mo.spacing = 4;
  // A trunk: an elliptic cylinder 200 mm wide (x), 160 deep, from z -200 to 200 (capped).
  auto trunkF = [](const Vec& p)
  {
    const double e = std::hypot(p.x() / 100, p.y() / 80) - 1;
    return std::max(e * 80, std::abs(p.z()) - 200);
  };
  const TriangleMesh trunk = meshImplicitFunction(trunkF, Box3{ Vec(-110, -90, -210), Vec(110, 90, 210) }, mo);
  const TriangleMesh wide = ball(Vec(0, -20, 0), 150, 4.0);
  const TriangleMesh narrow = ball(Vec(0, -20, 0), 50, 2.0);
  double level = 0, uw = 0, tw = 0;
  const double bad = lateralMisfit(trunk, wide, 5, 1.3, &level, &uw, &tw);
  EXPECT_NEAR(uw, 300, 4);
  EXPECT_NEAR(tw, 200, 8);
  EXPECT_NEAR(bad, 0.5 * (300 + 10 - 1.3 * 200), 6);
  EXPECT_LT(lateralMisfit(trunk, narrow, 5, 1.3), 0);
}

TEST(UterusHosting, RejectsBadOptions)
{
  const TriangleMesh body = ball(Vec::Zero(), 100);
  const TriangleMesh uterus = ball(Vec(0, -80, 0), 60, 2.0);
  UterusHostingOptions o;
  o.fixedBeyond = -1;
  EXPECT_THROW(hostUterus(body, {}, uterus, nullptr, 10, o), std::invalid_argument);
  o = {};
  o.relaxRounds = -1;
  EXPECT_THROW(hostUterus(body, {}, uterus, nullptr, 10, o), std::invalid_argument);
  o = {};
  o.untangleRadius = std::nan("");
  EXPECT_THROW(hostUterus(body, {}, uterus, nullptr, 10, o), std::invalid_argument);
  o = {};
  o.untangleRounds = 13;
  EXPECT_THROW(hostUterus(body, {}, uterus, nullptr, 10, o), std::invalid_argument);
  o = {};
  o.relaxFrom = -1;
  EXPECT_THROW(hostUterus(body, {}, uterus, nullptr, 10, o), std::invalid_argument);
  o = {};
  o.refitStayLength = 0;
  EXPECT_THROW(hostUterus(body, {}, uterus, nullptr, 10, o), std::invalid_argument);
  o = {};
  o.boneCover = -1;
  EXPECT_THROW(hostUterus(body, {}, uterus, nullptr, 10, o), std::invalid_argument);
  o = {};
  o.wallMargin = std::nan("");
  EXPECT_THROW(hostUterus(body, {}, uterus, nullptr, 10, o), std::invalid_argument);
  o = {};
  EXPECT_THROW(hostUterus(body, std::vector<std::uint8_t>(3, 0), uterus, nullptr, 10, o),
    std::invalid_argument);
}

namespace
{
// A trunk (ball r 100) with a breast (ball r 40 at 85 mm in front, 75 mm up) over it: a crease,
// the inframammary fold, whose two sides lie close in space and far along the surface. The uterus
// (r 60, 80 mm in front, just under the breast) pushes the trunk's front out under the breast.
TriangleMesh trunkWithBreast()
{
  ImplicitMeshOptions o;
  o.spacing = 3.0;
  return meshImplicitFunction(
    [](const Vec& p) { return std::min(p.norm() - 100, (p - Vec(0, -85, 75)).norm() - 40); },
    Box3{ Vec(-110, -140, -110), Vec(110, 110, 130) },
    o);
}

/// The uterus under the breast of trunkWithBreast, and the options both fold tests start from.
TriangleMesh uterusUnderTheBreast() { return ball(Vec(0, -80, -10), 60, 2.0); }
UterusHostingOptions foldOptions()
{
  UterusHostingOptions o;
  o.fixedBeyond = 100;
  o.spineDepth = 30;
  o.relaxRounds = 0;
  o.untangleRounds = 0;
  return o;
}

/// The shallowest uterus point under the skin (mm; negative: outside).
double shallowest(const TriangleMesh& body, const std::vector<Vec>& moved, const TriangleMesh& uterus)
{
  TriangleMesh deformed = body;
  deformed.points = moved;
  const TriangleMeshDistance skin(deformed);
  double s = 1e300;
  for (const auto& p : uterus.points)
  {
    s = std::min(s, -skin.signedDistance(p));
  }
  return s;
}

/// Triangles of the moved skin (all corners moved 5 mm or more) that are needles: a height under a
/// tenth of the longest edge, that edge longer than 6 mm (twice the rest mesh's spacing).
std::size_t needles(const TriangleMesh& body, const std::vector<Vec>& moved, std::size_t* of)
{
  std::size_t count = 0, all = 0;
  for (const auto& t : body.triangles)
  {
    bool far = true;
    for (int v : t)
    {
      far = far && (moved[std::size_t(v)] - body.points[std::size_t(v)]).norm() >= 5;
    }
    if (!far)
    {
      continue;
    }
    ++all;
    const Vec& a = moved[std::size_t(t[0])];
    const Vec& b = moved[std::size_t(t[1])];
    const Vec& c = moved[std::size_t(t[2])];
    const double l = std::max({ (a - b).norm(), (b - c).norm(), (c - a).norm() });
    count += (b - a).cross(c - a).norm() / l < 0.1 * l && l > 6;
  }
  *of = all;
  return count;
}
} // namespace

// Without the sheets' rule (3b) and the relaxation, the trunk's front pushed out under the
// breast passes through the breast's underside (CGAL finds the crossings); the untangling smooths
// the displacement in space around them until none is left, keeps the wall, and moves only the
// skin near the fold.
TEST(UterusHosting, SkinThatCrossesItselfIsUntangled)
{
  const TriangleMesh body = trunkWithBreast();
  const TriangleMesh uterus = uterusUnderTheBreast();
  const double wall = 10;
  UterusHostingOptions o = foldOptions();
  o.sheetRadius = 0;
  const auto tangled = hostUterus(body, {}, uterus, nullptr, wall, o);
  TriangleMesh deformed = body;
  deformed.points = tangled;
  const SelfIntersectionReport before = selfIntersections(deformed);
  ASSERT_TRUE(before.checked);
  ASSERT_GT(before.pairs, before.touching) << "the set-up must cross itself without untangling";

  o.untangleRounds = 6;
  UterusHostingReport report;
  const auto moved = hostUterus(body, {}, uterus, nullptr, wall, o, &report);
  deformed.points = moved;
  const SelfIntersectionReport after = selfIntersections(deformed);
  EXPECT_TRUE(after.checked);
  EXPECT_EQ(after.pairs, 0u);
  EXPECT_GT(report.crossingPairsFound, 0u);
  EXPECT_EQ(report.crossingPairsLeft, 0u);
  EXPECT_GE(report.untangleRounds, 1);
  EXPECT_GT(shallowest(body, moved, uterus), wall - 2.5);
  // Only the skin around the fold moved for it: within the last round's radius of a crossing.
  EXPECT_GT(report.pointsUntangled, 0u);
  EXPECT_LT(report.pointsUntangled, body.points.size() / 10);
  std::size_t changed = 0;
  for (std::size_t i = 0; i < moved.size(); ++i)
  {
    changed += (moved[i] - tangled[i]).norm() > 1e-9;
  }
  EXPECT_GT(changed, 0u);
  EXPECT_LE(changed, report.pointsUntangled);
}

// The trunk's front stretched over the uterus keeps the rest mesh's triangles, and a
// marching-cubes mesh's slivers become needles (about a hundred here without the relaxation):
// relaxed along the skin and fitted again, the moved skin has almost none, still holds the wall
// and does not cross itself, and nothing far from the uterus moves.
TEST(UterusHosting, TheStretchedSkinIsRelaxedAndFittedAgain)
{
  const TriangleMesh body = trunkWithBreast();
  const TriangleMesh uterus = uterusUnderTheBreast();
  const double wall = 10;
  UterusHostingOptions o = foldOptions(); // no untangling: what the relaxation and refit do alone
  std::size_t movedTriangles = 0;
  const auto unrelaxed = hostUterus(body, {}, uterus, nullptr, wall, o);
  const std::size_t needlesBefore = needles(body, unrelaxed, &movedTriangles);
  ASSERT_GT(needlesBefore, 50u) << "the set-up must stretch slivers into needles";

  o.relaxRounds = UterusHostingOptions{}.relaxRounds;
  UterusHostingReport report;
  const auto moved = hostUterus(body, {}, uterus, nullptr, wall, o, &report);
  EXPECT_TRUE(report.refitted);
  EXPECT_GT(report.pointsRelaxed, 1000u);
  const std::size_t needlesAfter = needles(body, moved, &movedTriangles);
  EXPECT_LT(needlesAfter, movedTriangles / 1000 + 1);
  EXPECT_GT(shallowest(body, moved, uterus), wall - 2.5);
  TriangleMesh deformed = body;
  deformed.points = moved;
  const SelfIntersectionReport crossings = selfIntersections(deformed);
  EXPECT_TRUE(crossings.checked);
  EXPECT_EQ(crossings.pairs, 0u);
  EXPECT_LT(foldFigures(body, moved).sharpestAfter, 150.0);
  EXPECT_GT(farPointsUnmoved(body, moved, uterus, o.fixedBeyond), 100u);
  EXPECT_EQ(report.farPointsMoved, 0u);
}

// Above the fundus the image's trunk is the lower chest, whose breasts the segmentation rarely
// holds: a bulk (r 90) narrower than the body (r 100) pulls the whole skin inwards, but from
// chestBelowFundus under the uterus's top up no target takes the skin inwards (the breasts of the
// seeds' 32-week model were flattened so), while below it the skin still follows the bulk.
TEST(UterusHosting, TheChestIsNotPulledOntoTheBulk)
{
  const TriangleMesh body = ball(Vec::Zero(), 100);
  const TriangleMesh uterus = ball(Vec(0, -40, -20), 30, 2.0); // its top at z = 10
  const Box3 view{ Vec(-200, -200, -200), Vec(200, 30, 200) };
  const TriangleMesh bulkMesh = cutBall(Vec::Zero(), 90, view);
  const BulkSkin bulk = extractBulkSkin({ &bulkMesh }, { &uterus });
  ASSERT_GT(bulk.points, 100u);
  UterusHostingOptions o;
  o.fixedBeyond = 400;
  o.aboveFundus = 200; // the follow zone over the whole ball: only the chest rule differs
  auto inwards = [&](const std::vector<Vec>& moved, double zlo, double zhi)
  {
    std::vector<double> in;
    for (std::size_t i = 0; i < moved.size(); ++i)
    {
      const Vec& p = body.points[i];
      if (p.y() < -40 && p.z() > zlo && p.z() < zhi)
      {
        in.push_back(p.norm() - moved[i].norm());
      }
    }
    EXPECT_GT(in.size(), 30u);
    std::sort(in.begin(), in.end());
    return in[in.size() / 2]; // the median
  };
  UterusHostingOptions off = o;
  off.chestBelowFundus = 0;
  UterusHostingReport withoutRule, withRule;
  const auto pulled = hostUterus(body, {}, uterus, &bulk, 5, off, &withoutRule);
  const auto kept = hostUterus(body, {}, uterus, &bulk, 5, o, &withRule);
  EXPECT_EQ(withoutRule.chestTargetsDropped, 0u);
  EXPECT_GT(withRule.chestTargetsDropped, 50u);
  // The chest (30 mm and more above the uterus's top, in front): onto the bulk without the rule,
  // hardly moved with it.
  EXPECT_GT(inwards(pulled, 40, 90), 8.0);
  EXPECT_LT(inwards(kept, 40, 90), 0.5 * inwards(pulled, 40, 90));
  // Below the chest's level (more than 40 mm under the top) the skin follows the bulk either way.
  EXPECT_GT(inwards(kept, -90, -45), 8.0);
  TriangleMesh deformed = body;
  deformed.points = kept;
  EXPECT_EQ(selfIntersections(deformed).pairs, 0u);
  o.chestBelowFundus = -1;
  EXPECT_THROW(hostUterus(body, {}, uterus, &bulk, 5, o), std::invalid_argument);
}
