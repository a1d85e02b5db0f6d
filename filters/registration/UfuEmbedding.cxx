#include "UfuEmbedding.h"

#include "CollisionModel.h"
#include "MeshGeometry.h"
#include "PelvisSkeleton.h"
#include "RigidBehaviour.h"
#include "SceneComponent.h"
#include "TriangleMeshDistance.h"
#include "WomanBody.h"

#include <vtkSMPTools.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <stdexcept>

namespace gravida
{
namespace
{
using Vec = Eigen::Vector3d;

// The three landmarks in the registration's order; a missing one is an error about its set.
LandmarkSet requireThree(const LandmarkSet& set, LandmarkSetRole role)
{
  LandmarkSet out;
  for (const char* name :
    { landmark_names::RightFemoralHead, landmark_names::LeftFemoralHead, landmark_names::L3L4Disc })
  {
    const auto it =
      std::find_if(set.begin(), set.end(), [&](const Landmark& l) { return l.label == name; });
    if (it == set.end())
    {
      throw LandmarkRegistrationError(role, std::string("has no landmark labelled '") + name + "'");
    }
    out.push_back(*it);
  }
  return out;
}

/// One mesh of the parts' meshes (NamedMesh, SkeletonPart), with where each part's points start.
template<typename Part>
TriangleMesh concatenate(const std::vector<Part>& parts, std::vector<std::size_t>& pointOffsets)
{
  TriangleMesh all;
  for (const auto& m : parts)
  {
    pointOffsets.push_back(all.points.size());
    appendMesh(all, m.mesh);
  }
  pointOffsets.push_back(all.points.size());
  return all;
}

struct DistanceSummary
{
  std::size_t inside = 0; ///< points with negative signed distance
  double minDistance = 1e300, maxDistance = -1e300;
};

DistanceSummary signedDistances(const TriangleMeshDistance& surface, const std::vector<Vec>& points)
{
  std::vector<double> d(points.size());
  vtkSMPTools::For(0,
    vtkIdType(points.size()),
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType i = b; i < e; ++i)
      {
        d[std::size_t(i)] = surface.signedDistance(points[std::size_t(i)]);
      }
    });
  DistanceSummary s;
  for (double v : d)
  {
    s.inside += v < 0;
    s.minDistance = std::min(s.minDistance, v);
    s.maxDistance = std::max(s.maxDistance, v);
  }
  return s;
}

/// Degrees of the principal axis of the points from the vertical (z), fundus forward (-y in LPS)
/// positive, in the sagittal plane.
double uterusInclination(const TriangleMesh& m)
{
  Vec c = Vec::Zero();
  for (const auto& p : m.points)
  {
    c += p;
  }
  c /= double(std::max<std::size_t>(1, m.points.size()));
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : m.points)
  {
    cov += (p - c) * (p - c).transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  Vec a = es.eigenvectors().col(2);
  if (a.z() < 0)
  {
    a = -a;
  }
  return std::atan2(-a.y(), a.z()) * 180 / M_PI;
}

/// The deformation step of embedUfu: decides whether the body must host the uterus, refuses a
/// unit no body could host, deforms model.body (points moved, none added) and fills
/// report.hosting. Returns the maternal bulk's skin (empty without maternal tissue).
BulkSkin hostUterusInBody(WomanModel& model,
  const UfuEmbeddingOptions& options,
  const LandmarkSet& bodyLandmarks,
  const TriangleMesh& uterus,
  const std::vector<NamedMesh>& maternal,
  std::optional<double> highestUterus,
  const std::vector<const TriangleMesh*>& bones,
  EmbeddingReport& report,
  const ProgressCallback& progress)
{
  HostingFigures& hf = report.hosting;
  hf.mode = "none";
  BulkSkin skin;
  std::vector<const TriangleMesh*> bulkMeshes, others;
  for (const auto& m : maternal)
  {
    (isMaternalBulkTissue(m.name) ? bulkMeshes : others).push_back(&m.mesh);
  }
  for (const auto& m : model.ufu)
  {
    others.push_back(&m.mesh);
  }
  if (!bulkMeshes.empty())
  {
    skin = extractBulkSkin(bulkMeshes, others);
  }
  if (options.hosting == HostingMode::Never)
  {
    hf.reason = "not asked (rigid placement only)";
    return skin;
  }
  double depth = 1e300;
  {
    const TriangleMeshDistance bodyDistance(model.body);
    depth = -signedDistances(bodyDistance, uterus.points).maxDistance;
  }
  hf.misfit = lateralMisfit(model.body,
    uterus,
    options.minimumWall,
    options.widening,
    &hf.misfitLevel,
    &hf.uterusWidth,
    &hf.trunkWidth);
  auto mm = [](double v) { return std::to_string(int(std::lround(v))); };
  hf.uterusTop = meshBounds(uterus).hi.z();
  if (highestUterus)
  {
    hf.highestUterus = *highestUterus;
    hf.heightMisfit = hf.uterusTop - *highestUterus;
    if (hf.heightMisfit > 0)
    {
      throw EmbeddingInputError(EmbeddingInputError::Part::Ufu,
        "",
        "is larger than the body can host: its uterus reaches " + mm(hf.uterusTop) + " mm high, " +
          mm(hf.heightMisfit) + " mm above the body's bust level (" + mm(*highestUterus) +
          " mm), above which lie the rib cage, the lungs and the heart: it does not fit by " +
          mm(hf.heightMisfit) + " mm in height (a taller body, --stature, or --similarity)");
    }
  }
  if (hf.misfit > 0)
  {
    throw EmbeddingInputError(EmbeddingInputError::Part::Ufu,
      "",
      "is larger than the body can host: at height " + mm(hf.misfitLevel) + " mm its uterus is " +
        mm(hf.uterusWidth) + " mm wide, and with " + mm(options.minimumWall) +
        " mm of wall each side it needs " + mm(2 * hf.misfit) + " mm more than the " +
        mm(hf.trunkWidth) + " mm trunk there can widen to (x" +
        std::to_string(options.widening).substr(0, 4) + "): it does not fit by " + mm(hf.misfit) +
        " mm each side (a larger body, --stature, or --similarity)");
  }
  if (options.hosting == HostingMode::Auto && depth >= options.minimumWall)
  {
    hf.reason = "the uterus fits: at least " + mm(depth) + " mm under the skin everywhere";
    return skin;
  }
  const bool bulk = skin.points > 0;
  hf.mode = bulk ? "maternal bulk" : "uterus with the default wall";
  hf.reason = depth < options.minimumWall
                ? "the uterus reaches " + mm(-depth) + " mm beyond the skin (less than " +
                    mm(options.minimumWall) + " mm of wall in front of it)"
                : "asked (--deform always)";
  if (bulk)
  {
    report.notes.push_back("the body follows the maternal bulk's skin (" +
                           std::to_string(skin.points) + " points in the field of view)");
  }
  else
  {
    report.notes.push_back(
      "the segmentation has no maternal tissue: the body is deformed just enough to enclose the "
      "uterus with " +
      mm(options.defaultWall) + " mm of wall");
  }
  // The uterus grown by the wall: where the skin must at least reach.
  const double wall = bulk ? options.minimumWall : options.defaultWall;
  // Roles: head, neck and arms stay; the thighs move with the skin around them, without targets of
  // their own (a body without regions: below the femoral heads).
  std::vector<std::uint8_t> roles(model.body.points.size(), HostingTarget);
  std::vector<std::uint8_t> navel;
  if (model.bodyRegions.size() == model.body.points.size())
  {
    navel.resize(model.body.points.size());
    for (std::size_t i = 0; i < roles.size(); ++i)
    {
      const auto r = BodyRegion(model.bodyRegions[i]);
      roles[i] = r == BodyRegion::Head || r == BodyRegion::Neck || r == BodyRegion::Arms
                   ? HostingExcluded
                 : r == BodyRegion::Legs ? HostingFollow
                                         : HostingTarget;
      navel[i] = r == BodyRegion::AbdominalWall;
    }
  }
  else
  {
    const double zf = 0.5 * (bodyLandmarks[0].position.z() + bodyLandmarks[1].position.z());
    for (std::size_t i = 0; i < roles.size(); ++i)
    {
      roles[i] = model.body.points[i].z() < zf ? HostingFollow : HostingTarget;
    }
  }
  const TriangleMesh before = model.body;
  model.body.points = hostUterus(before,
    roles,
    uterus,
    bulk ? &skin : nullptr,
    wall,
    options.deformation,
    &hf.field,
    [&](double f, const std::string& step) { reportProgress(progress, 0.36 + 0.09 * f, step); },
    bones);
  hf.body = foldFigures(before, model.body.points);
  if (!navel.empty())
  {
    hf.abdominalWall = foldFigures(before, model.body.points, &navel);
  }
  hf.selfIntersections = countSelfIntersections(model.body);
  if (hf.selfIntersections > 0)
  {
    report.warnings.push_back("the deformed body crosses itself (" +
                              std::to_string(hf.selfIntersections) + " pairs of triangles)");
  }
  if (bulk && hf.field.fitP95 > 3)
  {
    report.warnings.push_back("the body follows the maternal bulk's skin to " +
                              std::to_string(hf.field.fitP95) + " mm (p95), more than 3 mm");
  }
  return skin;
}

RepresentationFigures figures(const SceneComponent& c,
  const CollisionModelReport& r,
  std::string behaviour)
{
  RepresentationFigures f;
  f.visualTriangles = c.visual.triangles.size();
  f.collisionTriangles = c.collision.triangles.size();
  f.collisionExtraVolumeFraction = r.extraVolumeFraction();
  f.collisionGapsClosed = r.gapClosingRadius;
  f.behaviour = std::move(behaviour);
  return f;
}
} // namespace

EmbeddingInputError::EmbeddingInputError(Part part, std::string tissue, const std::string& problem)
  : std::invalid_argument((part == Part::Body   ? std::string("the body")
                            : part == Part::Ufu ? std::string("the UFU")
                                                : "the UFU tissue '" + tissue + "'") +
                          " " + problem)
  , Which(part)
  , Tissue(std::move(tissue))
  , Problem(problem)
{
}

const char* toString(HostingMode m)
{
  switch (m)
  {
  case HostingMode::Always:
    return "always";
  case HostingMode::Never:
    return "never";
  default:
    return "auto";
  }
}

bool isMaternalBulkTissue(const std::string& name)
{
  return name == "maternal tissue" || name == "maternal body" || name == "subcutaneous fat";
}

bool isMaternalTissue(const std::string& name)
{
  static const std::set<std::string> names{
    "maternal tissue", "maternal body", "subcutaneous fat", "maternal bone"
  };
  return names.count(name) > 0;
}

void setBuiltInBody(UfuEmbeddingInput& input,
  const WomanBody& body,
  double spacing,
  const ProgressCallback& progress)
{
  BodySurface surface = body.mesh(spacing, progress);
  input.body = std::move(surface.mesh);
  input.bodyRegions.assign(surface.regions.size(), 0);
  std::transform(surface.regions.begin(),
    surface.regions.end(),
    input.bodyRegions.begin(),
    [](BodyRegion r) { return static_cast<std::uint8_t>(r); });
  input.bodyLandmarks = body.landmarks();
  input.detectBodyFrame = false;
  input.highestUterus = body.levels().bust;
}

WomanModel embedUfu(const UfuEmbeddingInput& input,
  const UfuEmbeddingOptions& options,
  EmbeddingReport* reportOut,
  const ProgressCallback& progress)
{
  EmbeddingReport report;
  std::vector<std::string>& notes = report.notes;
  std::vector<std::string>& warnings = report.warnings;
  WomanModel model;

  // 1. The UFU (closed, outward) and both landmark sets.
  reportProgress(progress, 0.0, "checking the input");
  std::vector<NamedMesh>& ufu = model.ufu;
  std::vector<NamedMesh> maternal; // the bulk (and maternal bone), for the deformation
  for (const auto& m : input.ufu)
  {
    if (isMaternalTissue(m.name))
    {
      const MeshProperties p = computeMeshProperties(m.mesh);
      if (p.closed && p.consistentlyOriented && options.hosting != HostingMode::Never)
      {
        maternal.push_back(m);
        if (p.signedVolume < 0)
        {
          flipOrientation(maternal.back().mesh);
        }
        notes.push_back(
          "left out " + m.name + " from the UFU: a maternal tissue" +
          (isMaternalBulkTissue(m.name) ? " (the maternal bulk the body follows)" : ""));
      }
      else
      {
        notes.push_back("left out " + m.name + ": a maternal tissue, not part of the UFU" +
                        (p.closed ? "" : " (not closed: not used as the maternal bulk)"));
      }
      continue;
    }
    const MeshProperties p = computeMeshProperties(m.mesh);
    if (!p.closed || !p.consistentlyOriented)
    {
      throw EmbeddingInputError(EmbeddingInputError::Part::UfuTissue,
        m.name,
        p.closed ? std::string("is not consistently oriented")
                 : "is not closed (" + std::to_string(p.boundaryEdges) +
                     " boundary edges): the UFU needs closed surfaces");
    }
    ufu.push_back(m);
    if (p.signedVolume < 0)
    {
      flipOrientation(ufu.back().mesh);
    }
  }
  if (ufu.empty())
  {
    throw EmbeddingInputError(EmbeddingInputError::Part::Ufu,
      "",
      input.ufu.empty() ? "has no tissue mesh"
                        : "holds only maternal tissues, no utero-fetal unit");
  }
  const LandmarkSet ufuLandmarks = requireThree(input.ufuLandmarks, LandmarkSetRole::Moving);
  LandmarkSet bodyLandmarks = requireThree(input.bodyLandmarks, LandmarkSetRole::Fixed);

  // 2. The body in LPS mm, its skeleton.
  model.body = input.body;
  model.bodyRegions = input.bodyRegions;
  if (!model.bodyRegions.empty() && model.bodyRegions.size() != model.body.points.size())
  {
    throw EmbeddingInputError(EmbeddingInputError::Part::Body, "", "has not one region per point");
  }
  {
    const MeshProperties p = computeMeshProperties(model.body);
    if (!p.closed)
    {
      throw EmbeddingInputError(EmbeddingInputError::Part::Body,
        "",
        "is not closed (" + std::to_string(p.boundaryEdges) +
          " boundary edges): a body envelope must be a closed surface (fill its holes first)");
    }
  }
  if (input.detectBodyFrame)
  {
    BodyFrame frame;
    try
    {
      frame = detectBodyFrame(model.body);
    }
    catch (const std::invalid_argument& e)
    {
      throw EmbeddingInputError(EmbeddingInputError::Part::Body, "", e.what());
    }
    transformMesh(model.body, frame.toLps);
    for (auto& l : bodyLandmarks)
    {
      l.position = frame.toLps * l.position;
    }
    for (const auto& m : frame.messages)
    {
      notes.push_back(input.bodyName.empty() ? m : input.bodyName + ": " + m);
    }
    report.bodyFrame = std::move(frame);
  }
  if (computeMeshProperties(model.body).signedVolume < 0)
  {
    flipOrientation(model.body);
  }
  const TriangleMesh& bodyMesh = model.body;
  reportProgress(progress, 0.05, "skeleton");
  PelvisSkeleton skeleton(bodyLandmarks);
  const auto bones = skeleton.meshes(options.skeletonSpacing,
    [&](double f, const std::string& step) { reportProgress(progress, 0.05 + 0.25 * f, step); });

  // 3. Registration: UFU landmarks (moving) onto the body's (fixed).
  reportProgress(progress, 0.3, "registration");
  LandmarkRegistrationOptions ro;
  ro.mode = options.similarity ? RegistrationMode::Similarity : RegistrationMode::Rigid;
  const LandmarkRegistrationResult reg = registerLandmarks(bodyLandmarks, ufuLandmarks, ro);
  report.registration = reg;

  // 4. The three representations. The UFU is rigid: its behaviour's rest pose is the imaging frame;
  // the registration becomes its pose and the mappings carry it to the visual and collision meshes.
  reportProgress(progress, 0.35, "collision models");
  for (auto& m : ufu)
  {
    for (auto& p : m.mesh.points)
    {
      p *= reg.scale; // the similarity's scale, about the imaging origin (1 when rigid)
    }
  }
  // The uterus: the tissue whose largest piece encloses the most (a shell such as the uterine wall
  // has little volume of its own but encloses everything; after 30 weeks the fetus has more than
  // the wall). The collision model, the inclination, the deformation and the checks all see it.
  std::string uterusTissue;
  TriangleMesh uterusEnvelope = outerUterineSurface(ufu, &uterusTissue);
  std::vector<std::size_t> offsets;
  SceneComponent ufuComponent;
  ufuComponent.name = "utero-fetal unit";
  ufuComponent.visual = concatenate(ufu, offsets);
  CollisionModelReport ufuCollisionReport, bodyCollisionReport;
  // The collision model encloses the uterus's outer surface (its largest piece: a shell also has an
  // inner surface, and reconstructions may hold specks).
  try
  {
    ufuComponent.collision = makeCollisionModel(uterusEnvelope, {}, &ufuCollisionReport);
  }
  catch (const std::exception& e)
  {
    warnings.push_back(std::string("no collision model for the UFU: ") + e.what());
  }
  auto rigid = attachRigidBehaviour(ufuComponent);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = reg.rotation;
  pose.translation() = reg.translation;
  // The inclination: the uterus's long axis in the sagittal plane, from the body's vertical.
  {
    TriangleMesh placedOuter = uterusEnvelope;
    transformMesh(placedOuter, Eigen::Affine3d(pose.matrix()));
    report.inclinationFromLandmarks = uterusInclination(placedOuter);
    report.inclinationDegrees = report.inclinationFromLandmarks;
    if (options.inclinationDegrees)
    {
      const double delta = *options.inclinationDegrees - report.inclinationFromLandmarks;
      const Vec right = bodyLandmarks[0].position, left = bodyLandmarks[1].position;
      const Vec mid = 0.5 * (right + left);
      Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
      turn.linear() = Eigen::AngleAxisd(delta * M_PI / 180, (left - right).normalized()).matrix();
      turn.translation() = mid - turn.linear() * mid;
      pose = turn * pose;
      report.inclinationDegrees = *options.inclinationDegrees;
      notes.push_back("the unit turned by " + std::to_string(delta) +
                      " degrees about the femoral-head axis to an inclination of " +
                      std::to_string(*options.inclinationDegrees) + " degrees (" +
                      std::to_string(report.inclinationFromLandmarks) + " from the landmarks)");
    }
  }
  rigid->setPose(pose);
  for (auto& m : maternal)
  {
    for (auto& p : m.mesh.points)
    {
      p = pose * (reg.scale * p);
    }
  }
  ufuComponent.update();
  for (std::size_t i = 0; i < ufu.size(); ++i)
  {
    std::copy(ufuComponent.visual.points.begin() + long(offsets[i]),
      ufuComponent.visual.points.begin() + long(offsets[i + 1]),
      ufu[i].mesh.points.begin());
  }
  // The body deformed to host the uterus (when it does not fit, or when asked).
  transformMesh(uterusEnvelope, Eigen::Affine3d(pose.matrix()));
  std::vector<const TriangleMesh*> boneSurfaces;
  for (const auto& bone : bones)
  {
    boneSurfaces.push_back(&bone.mesh);
  }
  const BulkSkin bulkSkin = hostUterusInBody(model,
    options,
    bodyLandmarks,
    uterusEnvelope,
    maternal,
    input.highestUterus,
    boneSurfaces,
    report,
    progress);
  reportProgress(progress, 0.45, "collision model of the body");
  // The body: rigid for now, in the slot of the FFD lattice. Its collision model usually needs the
  // gap between the thighs closed (makeCollisionModel does that when the hull crosses itself).
  SceneComponent bodyComponent = makeVisualComponent("body", bodyMesh);
  try
  {
    bodyComponent.collision = makeCollisionModel(bodyMesh, {}, &bodyCollisionReport);
  }
  catch (const std::exception& e)
  {
    // The first trimester needs no contact: a body whose collision model cannot be built is still
    // placed into, with the reason in the report.
    warnings.push_back(std::string("no collision model for the body: ") + e.what());
  }
  attachRigidBehaviour(bodyComponent);

  // The skeleton: its own collision model per bone (they touch and interlock), rigid with the body.
  reportProgress(progress, 0.65, "collision model of the skeleton");
  std::vector<std::size_t> boneOffsets;
  SceneComponent skeletonComponent =
    makeVisualComponent("skeleton", concatenate(bones, boneOffsets));
  CollisionModelReport skeletonCollisionReport;
  try
  {
    std::vector<TriangleMesh> boneMeshes;
    for (const auto& bone : bones)
    {
      boneMeshes.push_back(bone.mesh);
    }
    CollisionModelOptions so;
    so.maxTriangles = 4500; // about 700 for each hip bone: thin plates need them (docs)
    skeletonComponent.collision =
      makePartwiseCollisionModel(boneMeshes, so, &skeletonCollisionReport);
  }
  catch (const std::exception& e)
  {
    warnings.push_back(std::string("no collision model for the skeleton: ") + e.what());
  }
  attachRigidBehaviour(skeletonComponent);

  // 5. Checks.
  reportProgress(progress, 0.75, "checks");
  const TriangleMeshDistance bodyDistance(bodyMesh);
  const DistanceSummary inBody = signedDistances(bodyDistance, ufuComponent.visual.points);
  EmbeddingChecks& checks = report.checks;
  checks.insideBody = inBody.inside == ufuComponent.visual.points.size();
  checks.ufuPointsOutsideBody = ufuComponent.visual.points.size() - inBody.inside;
  checks.skinClearance = -inBody.maxDistance;
  // Pelvic region, in the skeleton's canonical frame: between the hip bones' outer borders, from
  // below the ischial tuberosities to the L3/L4 disc, in front of the sacrum and spine.
  const Eigen::Affine3d toCanonical = skeleton.placement().inverse();
  std::size_t inPelvis = 0;
  for (const auto& p : uterusEnvelope.points)
  {
    const Vec q = toCanonical * p;
    inPelvis += std::abs(q.x()) <= 135 && q.z() >= -80 && q.z() <= 150 && q.y() <= 110;
  }
  checks.pelvicRegionFraction = double(inPelvis) / double(uterusEnvelope.points.size());
  std::size_t boneHits = 0, ufuHitsBone = 0;
  double boneClearance = 1e300;
  const TriangleMeshDistance ufuOuterDistance(uterusEnvelope);
  for (const auto& bone : bones)
  {
    // The bones' own implicit functions (exact zero sets, about a distance near them) say whether
    // a UFU point is inside a bone.
    const std::size_t part = std::size_t(&bone - bones.data());
    DistanceSummary ufuToBone;
    for (const auto& p : uterusEnvelope.points)
    {
      const double d = skeleton.partFunction(part, p);
      ufuToBone.inside += d < 0;
      ufuToBone.minDistance = std::min(ufuToBone.minDistance, d);
    }
    const DistanceSummary boneToUfu = signedDistances(ufuOuterDistance, bone.mesh.points);
    boneHits += boneToUfu.inside;
    ufuHitsBone += ufuToBone.inside;
    const double clearance = std::min(ufuToBone.minDistance, boneToUfu.minDistance);
    boneClearance = std::min(boneClearance, clearance);
    checks.bones.push_back({ bone.name, clearance, ufuToBone.inside, boneToUfu.inside });
  }
  checks.clearOfSkeleton = boneHits == 0 && ufuHitsBone == 0;
  // The abdominal wall in front of the uterus, on the skin and in the image.
  {
    const TriangleMeshDistance normals(uterusEnvelope);
    std::vector<double> skinD, imageD;
    std::unique_ptr<TriangleMeshDistance> imageSkin;
    if (bulkSkin.points > 0)
    {
      imageSkin = std::make_unique<TriangleMeshDistance>(bulkSkin.skin);
    }
    for (std::size_t i = 0; i < uterusEnvelope.points.size(); ++i)
    {
      if (normals.vertexNormals()[i].y() < -0.5) // facing forward (LPS: anterior is -y)
      {
        skinD.push_back(-bodyDistance.signedDistance(uterusEnvelope.points[i]));
        if (imageSkin)
        {
          imageD.push_back(imageSkin->closest(uterusEnvelope.points[i]).distance);
        }
      }
    }
    auto minMedian = [](std::vector<double> v, double& mn, double& med)
    {
      if (v.empty())
      {
        return;
      }
      std::sort(v.begin(), v.end());
      mn = v.front();
      med = v[v.size() / 2];
    };
    WallFigures& wf = report.wall;
    wf.points = skinD.size();
    minMedian(skinD, wf.skinMin, wf.skinMedian);
    minMedian(imageD, wf.imageMin, wf.imageMedian);
    if (wf.points > 0 && wf.skinMin < options.minimumWall)
    {
      warnings.push_back("only " + std::to_string(wf.skinMin) +
                         " mm of abdominal wall in front of the uterus (at least " +
                         std::to_string(options.minimumWall) + " mm asked)");
    }
  }
  checks.skeletonClearance = boneClearance;
  if (!checks.insideBody)
  {
    warnings.push_back(std::to_string(checks.ufuPointsOutsideBody) +
                       " UFU points lie outside the body (up to " +
                       std::to_string(inBody.maxDistance) + " mm)");
  }
  if (checks.pelvicRegionFraction < 0.99)
  {
    warnings.push_back(std::to_string(int(std::lround(100 * (1 - checks.pelvicRegionFraction)))) +
                       " % of the UFU lies outside the pelvic region (expected from about 14 WA, "
                       "when the uterus rises into the abdomen)");
  }
  if (!checks.clearOfSkeleton)
  {
    warnings.push_back(
      "the UFU intersects the skeleton (" + std::to_string(ufuHitsBone + boneHits) + " points)");
  }
  if (reg.rms > options.poorFitRms)
  {
    warnings.push_back(
      "the landmarks fit poorly (RMS " + std::to_string(reg.rms) +
      " mm): the UFU's pelvis differs from the body's; --similarity scales the UFU");
  }
  if (options.strict && !warnings.empty())
  {
    throw std::runtime_error("placement check failed: " + warnings.front());
  }

  // The model: the placed meshes and the representations.
  for (const auto& bone : bones)
  {
    model.skeleton.push_back({ bone.name, bone.mesh });
  }
  model.ufuCollision = ufuComponent.collision;
  model.bodyCollision = bodyComponent.collision;
  model.skeletonCollision = skeletonComponent.collision;
  model.landmarks = bodyLandmarks;
  // ITK's convention: the transform maps body (fixed) points to UFU (moving) points; 3D Slicer
  // moves the UFU meshes placed under it onto the body.
  model.transform =
    (Eigen::Affine3d(pose.matrix()) * Eigen::Affine3d(Eigen::Scaling(reg.scale))).inverse();
  report.ufu = figures(ufuComponent, ufuCollisionReport, "rigid (6 degrees of freedom)");
  report.ufu.collisionTissue = uterusTissue;
  report.body = figures(bodyComponent,
    bodyCollisionReport,
    report.hosting.field.deformed
      ? "deformed to host the uterus (its skin's displacement field), then rigid"
      : "rigid (the FFD lattice of the deformation stage goes here)");
  report.skeleton = figures(
    skeletonComponent, skeletonCollisionReport, "rigid, with the body (a landmark, not simulated)");
  report.skeleton.collisionParts = bones.size();
  reportProgress(progress, 1.0, "placed");
  if (reportOut)
  {
    *reportOut = std::move(report);
  }
  return model;
}

} // namespace gravida
