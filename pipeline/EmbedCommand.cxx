#include "EmbedCommand.h"

#include "AtomicFile.h"
#include "IOError.h"
#include "JsonReport.h"
#include "LabelTableIO.h"
#include "LandmarkIO.h"
#include "MeshIO.h"
#include "MeshRender.h"
#include "ModelFolder.h"
#include "PelvisSkeleton.h"
#include "UfuEmbedding.h"
#include "VtkMeshConversion.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include <vtkPolyData.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iomanip>
#include <map>
#include <ostream>

namespace gravida
{
namespace
{
// The UFU's meshes: every mesh file of the folder (or of its truth/ when it has none), closed.
// Maternal tissues are read too: embedUfu leaves them out with a note.
std::vector<NamedMesh> readUfuMeshes(const std::filesystem::path& folder,
  std::vector<std::string>& notes,
  std::map<std::string, std::filesystem::path>& fileOf)
{
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec))
  {
    throw IOError(folder, "is not a folder (the UFU folder holds one mesh per tissue)");
  }
  auto files = meshFilesIn(folder);
  if (files.empty() && std::filesystem::is_directory(folder / "truth", ec))
  {
    files = meshFilesIn(folder / "truth");
    notes.push_back("the UFU folder has no meshes: its exact phantom surfaces (truth/) are used");
  }
  if (files.empty())
  {
    throw IOError(
      folder, "holds no mesh (.vtp, .stl, .ply, .obj): run gravida reconstruct into it first");
  }
  std::vector<NamedMesh> out;
  for (const auto& file : files)
  {
    const std::string name = tissueNameForFileStem(file.stem().string());
    out.push_back({ name, readMesh(file) });
    fileOf[name] = file;
  }
  if (std::all_of(
        out.begin(), out.end(), [](const NamedMesh& m) { return isMaternalTissue(m.name); }))
  {
    throw IOError(folder, "holds only maternal tissues, no utero-fetal unit");
  }
  return out;
}

std::filesystem::path findUfuLandmarks(const EmbedJob& job)
{
  if (job.ufuLandmarks)
  {
    return *job.ufuLandmarks;
  }
  for (const auto& candidate :
    { job.ufuFolder / "landmarks.mrk.json", job.ufuFolder.parent_path() / "landmarks.mrk.json" })
  {
    if (std::filesystem::exists(candidate))
    {
      return candidate;
    }
  }
  throw IOError(job.ufuFolder,
    "has no landmarks.mrk.json (nor has its parent folder): give the UFU's femoral heads and L3/L4 "
    "disc with --ufu-landmarks");
}


nlohmann::json representationJson(const RepresentationFigures& f)
{
  return { { "visual_triangles", f.visualTriangles },
    { "collision_triangles", f.collisionTriangles },
    { "collision_extra_volume_fraction", f.collisionExtraVolumeFraction },
    { "behaviour", f.behaviour } };
}

// The picture: body translucent, UFU and skeleton opaque, coronal and sagittal, framed on the
// trunk between the thighs and the breasts.
void renderEmbedding(const WomanModel& model, int size, const std::filesystem::path& png)
{
  std::vector<vtkSmartPointer<vtkPolyData>> keep;
  std::vector<RenderItem> items;
  for (const auto& m : model.ufu)
  {
    keep.push_back(toPolyData(m.mesh));
    items.push_back({ keep.back(), tissueColour(m.name), m.name == "uterine wall" ? 0.45 : 1.0 });
  }
  for (const auto& b : model.skeleton)
  {
    keep.push_back(toPolyData(b.mesh));
    items.push_back({ keep.back(), { 0.93, 0.86, 0.70 }, 1.0 });
  }
  keep.push_back(toPolyData(model.body));
  items.push_back({ keep.back(), { 0.95, 0.76, 0.65 }, 0.22 });
  RenderOptions opt;
  opt.width = opt.height = size;
  opt.views = { "anterior", "left" };
  // embedUfu gives the body's landmarks in the registration's order: the femoral heads first.
  const PelvisSkeleton skeleton(model.landmarks);
  const Eigen::Vector3d c = 0.5 * (model.landmarks[0].position + model.landmarks[1].position);
  const double s = skeleton.placement().linear().col(0).norm();
  opt.focus = std::array<double, 6>{ c.x() - 260 * s,
    c.x() + 260 * s,
    c.y() - 200 * s,
    c.y() + 200 * s,
    c.z() - 260 * s,
    c.z() + 420 * s };
  renderMeshesToPng(items, opt, png);
}
} // namespace

void runEmbedJob(const EmbedJob& job, std::ostream& log, const ProgressCallback& progress)
{
  const auto t0 = std::chrono::steady_clock::now();
  requireOutputFolder(job.outputFolder);
  std::vector<std::string> readNotes;

  // 1. The UFU and its landmarks.
  reportProgress(progress, 0.0, "reading the UFU");
  UfuEmbeddingInput input;
  std::map<std::string, std::filesystem::path> ufuFiles;
  input.ufu = readUfuMeshes(job.ufuFolder, readNotes, ufuFiles);
  const auto ufuLandmarkFile = findUfuLandmarks(job);
  input.ufuLandmarks = readLandmarks(ufuLandmarkFile);

  // 2. The body and its landmarks.
  reportProgress(progress, 0.05, "body");
  nlohmann::json bodyJson;
  const std::filesystem::path bodyFile = job.body;
  if (job.body == "default")
  {
    WomanBody body(job.bodyParameters);
    setBuiltInBody(input,
      body,
      job.bodySpacing,
      [&](double f, const std::string&)
      { reportProgress(progress, 0.05 + 0.15 * f, "body: meshing"); });
    // Everything a later stage needs to make the same body at rest (the fat stage carries lines
    // drawn on it to the model's skin, vertex by vertex).
    const BodyParameters& bp = body.parameters();
    bodyJson = { { "source", "built-in woman body" }, { "stature_mm", bp.stature },
      { "parameters_mm",
        { { "bust", bp.bust }, { "under_bust", bp.underBust }, { "waist", bp.waist },
          { "hip", bp.hip }, { "thigh", bp.thigh }, { "shoulder_breadth", bp.shoulderBreadth },
          { "hip_breadth", bp.hipBreadth } } },
      { "spacing_mm", job.bodySpacing } };
  }
  else
  {
    if (!job.bodyLandmarks)
    {
      throw IOError(bodyFile,
        "needs its landmarks: give the femoral heads and L3/L4 disc with --body-landmarks");
    }
    input.body = readMesh(bodyFile);
    input.bodyLandmarks = readLandmarks(*job.bodyLandmarks);
    input.detectBodyFrame = true;
    input.bodyName = bodyFile.filename().string();
  }
  const std::filesystem::path bodyLandmarkFile = job.bodyLandmarks ? *job.bodyLandmarks : bodyFile;

  // 3. The placement, its representations and checks.
  UfuEmbeddingOptions options;
  options.similarity = job.similarity;
  options.strict = job.strict;
  options.inclinationDegrees = job.inclination;
  options.hosting = job.deform;
  options.defaultWall = job.defaultWall;
  EmbeddingReport report;
  WomanModel model;
  try
  {
    model = embedUfu(input,
      options,
      &report,
      [&](double f, const std::string& step) { reportProgress(progress, 0.2 + 0.65 * f, step); });
  }
  catch (const LandmarkRegistrationError& e)
  {
    throw IOError(
      e.role() == LandmarkSetRole::Moving ? ufuLandmarkFile : bodyLandmarkFile, e.what());
  }
  catch (const EmbeddingInputError& e)
  {
    if (e.part() == EmbeddingInputError::Part::Body)
    {
      throw IOError(bodyFile, e.problem());
    }
    if (e.part() == EmbeddingInputError::Part::UfuTissue && ufuFiles.count(e.tissue()))
    {
      throw IOError(ufuFiles.at(e.tissue()), e.problem());
    }
    throw IOError(job.ufuFolder, e.problem());
  }
  std::vector<std::string> notes = readNotes, warnings = report.warnings;
  notes.insert(notes.end(), report.notes.begin(), report.notes.end());
  if (report.bodyFrame)
  {
    const BodyFrame& frame = *report.bodyFrame;
    bodyJson = { { "source", bodyFile.string() },
      { "unit", frame.unit },
      { "up_axis", frame.upAxis },
      { "front_axis", frame.frontAxis },
      { "stature_mm", frame.statureMm } };
  }

  // 4. Write.
  reportProgress(progress, 0.85, "writing");
  const auto& dir = job.outputFolder;
  writeModelFolder(dir, model);

  const LandmarkRegistrationResult& reg = report.registration;
  const EmbeddingChecks& checks = report.checks;
  nlohmann::json residuals = nlohmann::json::array();
  for (const auto& r : reg.residuals)
  {
    residuals.push_back({ { "landmark", r.label }, { "residual_mm", r.distance } });
  }
  nlohmann::json tissues = nlohmann::json::array();
  for (const auto& m : model.ufu)
  {
    const MeshProperties p = computeMeshProperties(m.mesh);
    tissues.push_back({ { "name", m.name },
      { "triangles", p.triangles },
      { "volume_ml", p.signedVolume / 1000.0 } });
  }
  nlohmann::json boneJson = nlohmann::json::array();
  for (const auto& b : checks.bones)
  {
    boneJson.push_back({ { "bone", b.bone },
      { "clearance_mm", b.clearance },
      { "ufu_points_inside_bone", b.ufuPointsInsideBone },
      { "bone_points_inside_ufu", b.bonePointsInsideUfu } });
  }
  nlohmann::json doc;
  doc["generator"] = "gravida embed";
  doc["ufu"] = { { "folder", job.ufuFolder.string() },
    { "landmarks", ufuLandmarkFile.string() },
    { "tissues", tissues } };
  doc["body"] = bodyJson;
  doc["registration"] = { { "mode", toString(reg.mode) },
    { "rms_mm", reg.rms },
    { "scale", reg.scale },
    { "residuals", residuals },
    { "transform_file", "transform.tfm (fixed = body, moving = UFU, ITK convention)" } };
  doc["checks"] = { { "inside_body", checks.insideBody },
    { "ufu_points_outside_body", checks.ufuPointsOutsideBody },
    { "skin_clearance_mm", checks.skinClearance },
    { "pelvic_region_fraction", checks.pelvicRegionFraction },
    { "clear_of_skeleton", checks.clearOfSkeleton },
    { "skeleton_clearance_mm", checks.skeletonClearance },
    { "bones", boneJson } };
  nlohmann::json ufuJson = representationJson(report.ufu),
                 bodyRep = representationJson(report.body),
                 skeletonJson = representationJson(report.skeleton);
  bodyRep["collision_gaps_closed_mm"] = report.body.collisionGapsClosed;
  skeletonJson["collision_parts"] = report.skeleton.collisionParts;
  ufuJson["collision_tissue"] = report.ufu.collisionTissue;
  doc["representations"] = {
    { "ufu", ufuJson }, { "body", bodyRep }, { "skeleton", skeletonJson }
  };
  const HostingFigures& hf = report.hosting;
  const UterusHostingReport& hl = hf.field;
  auto foldJson = [](const FoldFigures& f)
  {
    return nlohmann::json{ { "largest_dihedral_change_degrees", f.largestDihedralChange },
      { "sharpest_fold_before_degrees", f.sharpestBefore },
      { "sharpest_fold_after_degrees", f.sharpestAfter },
      { "largest_edge_stretch", f.largestStretch },
      { "largest_edge_compression", f.largestCompression } };
  };
  nlohmann::json deformation = { { "mode", hf.mode },
    { "reason", hf.reason },
    { "asked", toString(job.deform) },
    { "lateral_misfit_mm", hf.misfit },
    { "lateral_misfit_level_mm", hf.misfitLevel },
    { "uterus_width_mm", hf.uterusWidth },
    { "trunk_width_mm", hf.trunkWidth },
    { "uterus_top_mm", hf.uterusTop } };
  if (!std::isnan(hf.highestUterus))
  {
    deformation["highest_uterus_mm"] = hf.highestUterus;
    deformation["height_misfit_mm"] = hf.heightMisfit;
  }
  if (hl.deformed || hf.mode != "none")
  {
    deformation["smoother"] = { { "method",
                                  "bending energy of the skin's displacement, targets along rays "
                                  "from the uterus (docs/embedding.md)" },
      { "free_points", hl.freePoints },
      { "fixed_points", hl.fixedPoints } };
    deformation["iterations"] = hl.rounds;
    deformation["converged"] = hl.converged;
    deformation["last_round_change_mm"] = hl.lastRoundChange;
    deformation["largest_displacement_mm"] = hl.maxDisplacement;
    deformation["points_moved"] = hl.pointsMoved;
    deformation["far_points_moved"] = hl.farPointsMoved;
    deformation["bulk_skin_points"] = hl.bulkTargets;
    deformation["wall_targets"] = hl.wallTargets;
    deformation["bone_cover"] = { { "mm", hl.boneCover },
      { "bulk_targets_stopped", hl.boneStops } };
    deformation["chest"] = { { "below_fundus_mm", options.deformation.chestBelowFundus },
      { "inward_targets_dropped", hl.chestTargetsDropped } };
    if (hl.bulkTargets > 0)
    {
      deformation["bulk_skin_to_body_mm"] = { { "mean", hl.fitMean },
        { "p95", hl.fitP95 },
        { "max", hl.fitMax },
        { "points", hl.fitPoints },
        { "body_to_bulk_skin_p95", hl.bodyToBulkP95 } };
    }
    deformation["body"] = foldJson(hf.body);
    deformation["abdominal_wall"] = foldJson(hf.abdominalWall);
    if (hl.refitted)
    {
      deformation["relaxation"] = { { "points_slid", hl.pointsRelaxed },
        { "largest_slide_mm", hl.largestSlide },
        { "first_fit_iterations", hl.firstRounds },
        { "first_fit_converged", hl.firstConverged },
        { "second_fit_wall_targets", hl.secondWallTargets },
        { "second_fit_largest_move_mm", hl.refitLargestMove } };
    }
    deformation["untangling"] = { { "crossing_pairs_found", hl.crossingPairsFound },
      { "crossing_pairs_left", hl.crossingPairsLeft },
      { "rounds", hl.untangleRounds },
      { "last_radius_mm", hl.untangleRadiusUsed },
      { "points_moved", hl.pointsUntangled } };
    deformation["self_intersecting_triangle_pairs"] = hf.selfIntersections;
    deformation["seconds"] = hl.seconds;
  }
  doc["deformation"] = deformation;
  doc["inclination"] = { { "degrees", report.inclinationDegrees },
    { "from_landmarks_degrees", report.inclinationFromLandmarks },
    { "asked", job.inclination ? nlohmann::json(*job.inclination) : nlohmann::json("landmarks") } };
  doc["checks"]["abdominal_wall_mm"] = { { "skin_to_uterus_min", report.wall.skinMin },
    { "skin_to_uterus_median", report.wall.skinMedian },
    { "image_wall_min", report.wall.imageMin },
    { "image_wall_median", report.wall.imageMedian },
    { "anterior_uterus_points", report.wall.points } };
  doc["notes"] = notes;

  bool rendered = false;
  if (job.render)
  {
    if (!std::getenv("DISPLAY"))
    {
      warnings.push_back("no X display: embed.png not rendered (run under xvfb-run)");
    }
    else
    {
      renderEmbedding(model, job.renderSize, dir / "embed.png");
      rendered = true;
    }
  }
  doc["picture"] = rendered ? "embed.png" : "";
  doc["warnings"] = warnings;
  writeJsonReport(dir / "embed.json", doc);
  reportProgress(progress, 1.0, "done");

  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  log << "embed: " << model.ufu.size() << " UFU tissues into "
      << (job.body == "default" ? "the built-in body" : job.body) << "\n  registration "
      << toString(reg.mode) << ", RMS " << std::setprecision(3) << reg.rms << " mm";
  for (const auto& r : reg.residuals)
  {
    log << "; " << r.label << " " << std::setprecision(3) << r.distance;
  }
  log << "\n  inside the body: " << (checks.insideBody ? "yes" : "NO") << " (skin clearance "
      << std::setprecision(3) << checks.skinClearance << " mm), pelvic region "
      << std::lround(100 * checks.pelvicRegionFraction)
      << " %, skeleton: " << (checks.clearOfSkeleton ? "clear" : "INTERSECTED") << " (clearance "
      << std::setprecision(3) << checks.skeletonClearance << " mm)\n";
  if (hf.mode != "none")
  {
    log << "  deformed (" << hf.mode << "): largest displacement " << std::setprecision(3)
        << hl.maxDisplacement << " mm, " << hl.rounds << " rounds";
    if (hl.bulkTargets > 0)
    {
      log << ", bulk skin to body p95 " << std::setprecision(3) << hl.fitP95 << " mm";
    }
    log << "\n";
  }
  log << "  abdominal wall in front of the uterus: " << std::setprecision(3)
      << report.wall.skinMin << " mm (median " << report.wall.skinMedian << ")";
  if (report.wall.imageMin >= 0)
  {
    log << "; the image's " << std::setprecision(3) << report.wall.imageMin << " (median "
        << report.wall.imageMedian << ")";
  }
  log << "\n";
  for (const auto& n : notes)
  {
    log << "  note: " << n << "\n";
  }
  for (const auto& w : warnings)
  {
    log << "  warning: " << w << "\n";
  }
  log << "  wrote " << dir.string() << " in " << std::setprecision(3) << seconds << " s\n";
}

} // namespace gravida
