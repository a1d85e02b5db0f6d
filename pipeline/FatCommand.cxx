#include "FatCommand.h"

#include "AtomicFile.h"
#include "DefaultFatMarks.h"
#include "FatStrokesIO.h"
#include "IOError.h"
#include "JsonReport.h"
#include "LatticeBehaviour.h"
#include "LatticeMapping.h"
#include "PointCloudIndex.h"
#include "MeshIO.h"
#include "MeshRender.h"
#include "ModelFolder.h"
#include "VolumeMeshIO.h"
#include "VtkMeshConversion.h"
#include "WomanBody.h"

#include <nlohmann/json.hpp>

#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <ostream>

namespace gravida
{
namespace
{
namespace fs = std::filesystem;

// What the model folder says of itself: its posture (standing after gravida simulate) and its
// body's source (the built-in body and its stature), from the stage that made it.
struct Provenance
{
  Posture posture = Posture::Supine;
  std::optional<double> builtInStature; ///< mm, when the body is the built-in one
  BodyParameters builtInParameters;     ///< its measurements (embed.json's, else the stature's)
  double builtInSpacing = 4;            ///< its surface grid, mm
  nlohmann::json body;                  ///< the "body" block, passed on
};

Provenance provenance(const fs::path& folder)
{
  Provenance p;
  for (const char* name : { "fat.json", "simulate.json" })
  {
    const nlohmann::json doc = readJsonReport(folder / name);
    if (doc.is_object())
    {
      p.posture = doc.value("posture", std::string()) == "standing" ? Posture::Standing
                                                                      : Posture::Supine;
      break;
    }
  }
  p.body = modelBodySource(folder);
  if (p.body.is_object() && p.body.value("source", std::string()) == "built-in woman body" &&
      p.body.contains("stature_mm") && p.body["stature_mm"].is_number())
  {
    p.builtInStature = p.body["stature_mm"].get<double>();
    p.builtInParameters = BodyParameters::forStature(*p.builtInStature);
    if (p.body.contains("parameters_mm") && p.body["parameters_mm"].is_object())
    {
      const auto& m = p.body["parameters_mm"];
      BodyParameters& b = p.builtInParameters;
      for (const auto& [key, member] :
        { std::pair<const char*, double*>{ "bust", &b.bust }, { "under_bust", &b.underBust },
          { "waist", &b.waist }, { "hip", &b.hip }, { "thigh", &b.thigh },
          { "shoulder_breadth", &b.shoulderBreadth }, { "hip_breadth", &b.hipBreadth } })
      {
        if (m.contains(key) && m[key].is_number())
        {
          *member = m[key].get<double>();
        }
      }
    }
    if (p.body.contains("spacing_mm") && p.body["spacing_mm"].is_number())
    {
      p.builtInSpacing = p.body["spacing_mm"].get<double>();
    }
  }
  return p;
}

// Points drawn on the built-in body at rest, carried to the model's skin: each moves as the rest
// skin's vertex nearest to it moved. The model's skin has the rest body's points in their order,
// moved (embed's hosting of a large uterus and the standing posture move them, keep them): an
// undeformed skin leaves the points where they are. False when the skin's points are not the rest
// body's.
bool carryFromRestBody(const WomanModel& model, const Provenance& p, std::vector<Eigen::Vector3d*> points)
{
  const WomanBody woman(p.builtInParameters);
  const TriangleMesh rest = woman.mesh(p.builtInSpacing).mesh;
  if (rest.points.size() != model.body.points.size())
  {
    return false;
  }
  const PointCloudIndex index(rest.points);
  std::vector<std::size_t> nearest;
  std::vector<double> d2;
  for (Eigen::Vector3d* q : points)
  {
    index.nearest(*q, 1, nearest, d2);
    *q += model.body.points[nearest.front()] - rest.points[nearest.front()];
  }
  return true;
}

// The built-in body's default lines on the model's skin: drawn on the body at rest, carried to
// the skin as it is (hosting a large uterus or standing moved it).
NoFatMarks defaultMarksOn(const WomanModel& model,
  const Provenance& p,
  std::vector<std::string>& warnings)
{
  NoFatMarks marks = defaultNoFatMarks(WomanBody(p.builtInParameters));
  std::vector<Eigen::Vector3d*> points;
  for (auto& q : marks.points)
  {
    points.push_back(&q);
  }
  for (auto& line : marks.lines)
  {
    for (auto& q : line)
    {
      points.push_back(&q);
    }
  }
  if (!carryFromRestBody(model, p, points))
  {
    warnings.push_back("the default no-fat lines are placed on the skin as it is (its points are "
                       "not the built-in body's at rest)");
  }
  return marks;
}

nlohmann::json vec(const Eigen::Vector3d& v)
{
  return { v.x(), v.y(), v.z() };
}
} // namespace

void runFatJob(const FatJob& job, std::ostream& log, const ProgressCallback& progress)
{
  requireOutputFolder(job.outputFolder);
  std::error_code ec;
  if (fs::exists(job.outputFolder, ec) && fs::equivalent(job.modelFolder, job.outputFolder, ec))
  {
    throw IOError(job.outputFolder, "is the input model folder: write the fat model elsewhere");
  }
  reportProgress(progress, 0.0, "reading");
  std::vector<FatStroke> strokes = readFatStrokes(job.strokes);
  // A body alone takes a fat layer too (ufu/ is not required).
  ModelFolderReadOptions read;
  read.requireUfu = false;
  const WomanModel model = readModelFolder(job.modelFolder, read);
  if (model.body.empty())
  {
    throw IOError(job.modelFolder, "has no body.vtp");
  }
  const Provenance origin = provenance(job.modelFolder);
  std::vector<std::string> warnings;
  if (job.strokesOnRestBody)
  {
    if (!origin.builtInStature)
    {
      throw IOError(job.modelFolder, "the strokes were drawn on the built-in body at rest, and this "
                                     "model's body is not the built-in one");
    }
    reportProgress(progress, 0.01, "the strokes onto the model's skin");
    std::vector<Eigen::Vector3d*> points;
    for (auto& s : strokes)
    {
      for (auto& q : s.points)
      {
        points.push_back(&q);
      }
    }
    if (!carryFromRestBody(model, origin, points))
    {
      throw IOError(job.modelFolder / "body.vtp",
        "has not the built-in body's points: the strokes drawn on the body at rest cannot be "
        "carried onto it");
    }
  }

  NoFatMarks marks;
  std::string marksSource = job.noFat;
  if (marksSource.empty())
  {
    marksSource = origin.builtInStature ? "default" : "none";
    if (!origin.builtInStature)
    {
      warnings.push_back("no no-fat marks: the body is not the built-in one (give --no-fat FILE)");
    }
  }
  if (marksSource == "default")
  {
    if (!origin.builtInStature)
    {
      throw IOError(job.modelFolder,
        "the default no-fat lines are the built-in body's, and this model's body is not (its "
        "embed.json, simulate.json or fat.json names no built-in body): give --no-fat FILE or "
        "--no-fat none");
    }
    reportProgress(progress, 0.02, "the default no-fat lines");
    marks = defaultMarksOn(model, origin, warnings);
  }
  else if (marksSource != "none")
  {
    marks = readNoFatMarks(marksSource);
  }

  const Posture posture = job.posture.value_or(origin.posture);
  FatLayerOptions options = job.options;
  options.settling.gravity = gravityInPosture(posture);
  // Standing a lying model: the posture simulation (gravida simulate's defaults) stands the body
  // up, and the fat, sculpted on the lying skin, follows its lattice, so that the abdominal wall
  // and the fat move together; then the layer settles under standing gravity.
  std::optional<PostureResult> stood;
  std::unique_ptr<PointCloudIndex> skinIndex;
  std::shared_ptr<const LatticeBehaviour> lattice;
  if (posture == Posture::Standing && origin.posture == Posture::Supine &&
      model.ufuCollision.empty())
  {
    warnings.push_back("no utero-fetal unit (collision/ufu.vtp) to stand up with: standing "
                       "gravity on the body as it is");
  }
  else if (posture == Posture::Standing && origin.posture == Posture::Supine)
  {
    reportProgress(progress, 0.03, "standing the model up");
    try
    {
      stood = simulatePosture(model,
        job.postureOptions,
        [&](double f, const std::string& s)
        { reportProgress(progress, 0.03 + 0.5 * f, "standing up: " + s); });
    }
    catch (const PostureInputError& e)
    {
      throw IOError(job.modelFolder, e.what());
    }
    lattice = std::make_shared<const LatticeBehaviour>(
      std::make_shared<const SparseGrid>(stood->lattice));
    skinIndex = std::make_unique<PointCloudIndex>(model.body.points);
    options.carry = [&](std::vector<Eigen::Vector3d>& points)
    {
      // As the skin was carried (the same mapping, so the inner surface is the standing skin);
      // a fat node too far off the lattice for it moves with the skin vertex nearest to it.
      const std::vector<Eigen::Vector3d> rest = points;
      const LatticeMapping map(lattice, rest);
      map.apply(stood->latticeNodes, points);
      std::vector<std::size_t> nearest;
      std::vector<double> d2;
      for (std::size_t i = 0; i < points.size(); ++i)
      {
        if (!map.mapped(i))
        {
          skinIndex->nearest(rest[i], 1, nearest, d2);
          const std::size_t v = nearest.front();
          points[i] = rest[i] + (stood->model.body.points[v] - model.body.points[v]);
        }
      }
    };
    warnings.insert(warnings.end(), stood->report.warnings.begin(), stood->report.warnings.end());
  }
  else if (posture != origin.posture)
  {
    warnings.push_back(std::string("gravity of the ") + toString(posture) +
                       " posture on a model that is " + toString(origin.posture));
  }

  FatLayerResult r;
  try
  {
    r = buildFatLayer(model.body,
      strokes,
      marks,
      options,
      [&](double f, const std::string& s) { reportProgress(progress, 0.05 + 0.8 * f, s); });
  }
  catch (const FatStrokeError& e)
  {
    std::string what = e.what();
    if (!job.strokesOnRestBody && what.find("from the skin") != std::string::npos)
    {
      // The usual cause: strokes drawn on the built-in body at rest (as examples/fat/ holds them,
      // and as scene files take them by default) given to a deformed or stood-up model.
      what += " (strokes drawn on the built-in body at rest are carried onto a deformed or "
              "stood-up model with --strokes-on-rest-body)";
    }
    throw IOError(job.strokes, what);
  }
  catch (const FatSkinError& e)
  {
    throw IOError(job.modelFolder / "body.vtp", e.what());
  }
  catch (const FatVolumeError& e)
  {
    throw IOError(job.strokes, e.what());
  }
  warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());

  // Write: the model with the outer skin as its body, the layer, the picture, the report.
  reportProgress(progress, 0.9, "writing");
  const fs::path& dir = job.outputFolder;
  WomanModel out = stood ? stood->model : model;
  out.body = r.outer;
  out.bodyScalars.erase(std::remove_if(out.bodyScalars.begin(),
                          out.bodyScalars.end(),
                          [](const auto& s) { return s.first == "fat_thickness_mm"; }),
    out.bodyScalars.end());
  out.bodyScalars.emplace_back("fat_thickness_mm", r.thickness);
  out.fatInner = r.inner;
  out.fatOuter = r.outer;
  out.fatPoints.clear();
  out.fatTetrahedra.clear();
  // A folder written before keeps nothing of an older layer: the tetrahedra and the picture go
  // (they are written again when there are any).
  std::filesystem::create_directories(dir);
  for (const auto& stale : { dir / "fat" / "fat.vtu", dir / "fat.png" })
  {
    std::error_code ignore;
    std::filesystem::remove(stale, ignore);
  }
  // The picture first: a failed render leaves no half-written model.
  bool rendered = false;
  if (job.render)
  {
    if (!std::getenv("DISPLAY"))
    {
      warnings.push_back("no X display: fat.png not rendered (run under xvfb-run)");
    }
    else
    {
      // The outer skin coloured by the layer's thickness: skin colour at 0, the tissue table's
      // fat colour darkened at the thickest (tMax, in the report).
      std::vector<vtkSmartPointer<vtkPolyData>> keep;
      std::vector<RenderItem> items;
      keep.push_back(toPolyData(r.outer));
      vtkNew<vtkDoubleArray> thicknessArray;
      thicknessArray->SetName("fat_thickness_mm");
      thicknessArray->SetNumberOfValues(vtkIdType(r.thickness.size()));
      for (std::size_t v = 0; v < r.thickness.size(); ++v)
      {
        thicknessArray->SetValue(vtkIdType(v), r.thickness[v]);
      }
      keep.back()->GetPointData()->AddArray(thicknessArray);
      RenderItem skin{ keep.back(), { 0.95, 0.76, 0.65 }, 1.0 };
      const double thickest = *std::max_element(r.thickness.begin(), r.thickness.end());
      if (thickest > 0)
      {
        skin.scalars = "fat_thickness_mm";
        skin.scalarRange = { 0.0, thickest };
        skin.scalarColor = { 0.85, 0.65, 0.05 };
      }
      items.push_back(skin);
      RenderOptions ro;
      ro.width = ro.height = job.renderSize;
      ro.views = { "anterior", "oblique" };
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (const auto& l : model.landmarks)
      {
        c += l.position / double(model.landmarks.size());
      }
      if (!model.landmarks.empty())
      {
        ro.focus = std::array<double, 6>{
          c.x() - 180, c.x() + 180, c.y() - 200, c.y() + 150, c.z() - 120, c.z() + 330
        };
      }
      renderMeshesToPng(items, ro, dir / "fat.png");
      rendered = true;
    }
  }

  writeModelFolder(dir, out);
  if (!r.volume.empty())
  {
    VolumeMesh fat;
    fat.type = VolumeMesh::CellType::Tetrahedron;
    fat.points = r.points;
    std::vector<Eigen::Vector3d> displacement(r.points.size());
    std::vector<double> surface(r.points.size());
    for (std::size_t i = 0; i < r.points.size(); ++i)
    {
      displacement[i] = r.points[i] - r.volume.points[i];
      surface[i] = r.volume.surface[i];
    }
    for (const auto& t : r.volume.tetrahedra)
    {
      fat.cells.push_back({ t[0], t[1], t[2], t[3] });
    }
    fat.pointVectors.emplace_back("displacement", std::move(displacement));
    fat.pointScalars.emplace_back("surface", std::move(surface));
    writeVolumeMesh(dir / "fat" / "fat.vtu", fat);
  }

  double tMin = std::numeric_limits<double>::infinity(), tMax = 0, tSum = 0;
  std::size_t tCount = 0;
  for (std::size_t v = 0; v < r.thickness.size(); ++v)
  {
    if (r.volume.outerNode.empty() || r.volume.outerNode[v] < 0 ||
        r.volume.outerNode[v] == r.volume.innerNode[v])
    {
      continue; // not in the layer
    }
    tMin = std::min(tMin, r.thickness[v]);
    tMax = std::max(tMax, r.thickness[v]);
    tSum += r.thickness[v];
    ++tCount;
  }
  nlohmann::json doc;
  doc["generator"] = "gravida fat";
  doc["model"] = job.modelFolder.string();
  doc["strokes"] = { { "file", job.strokes.string() },
    { "strokes", strokes.size() },
    { "applications", r.applications } };
  doc["no_fat"] = { { "source", marksSource },
    { "points", marks.points.size() },
    { "lines", marks.lines.size() },
    { "marked_vertices", r.markedVertices } };
  doc["posture"] = toString(posture);
  doc["model_posture"] = toString(origin.posture);
  doc["body"] = origin.body; // passed on for the later stages
  if (stood)
  {
    const PostureReport& pr = stood->report;
    doc["stood_up"] = { { "ufu_rotation_deg", pr.ufuRotationDegrees },
      { "converged", pr.converged },
      { "steps", pr.steps },
      { "max_penetration_mm", pr.maxPenetration },
      { "max_displacement_mm", pr.maxDisplacement },
      { "seconds", pr.seconds },
      { "what", "the lying model stood up by the posture simulation (gravida simulate's "
                "defaults), the fat carried by its lattice" } };
  }
  doc["gravity_mm_s2"] = vec(options.settling.gravity);
  doc["fat_volume_ml"] = r.betweenVolume / 1000;
  doc["fat_volume_definition"] =
    "volume between the original and the sculpted skin (divergence theorem on the skins)";
  doc["tetrahedra_volume_ml"] = r.volume.tetrahedraVolume / 1000;
  doc["tetrahedra"] = r.volume.tetrahedra.size();
  doc["nodes"] = r.volume.points.size();
  doc["steiner_points"] = r.volume.steinerPoints;
  doc["bridged_points"] = r.volume.bridgedPoints;
  doc["min_dihedral_deg"] = r.volume.empty() ? 0.0 : r.volume.minDihedralDegrees;
  doc["max_radius_edge_ratio"] = r.volume.maxRadiusEdgeRatio;
  doc["tetgen"] = { { "radius_edge_bound", options.volume.radiusEdgeRatio },
    { "min_dihedral_bound_deg", options.volume.minDihedralDegrees },
    { "max_volume_mm3", options.volume.maxVolume },
    { "min_thickness_mm", options.volume.minThickness },
    { "boundary", "kept as given (-Y): no Steiner points on the skins" } };
  doc["thickness_mm"] = { { "min", tCount ? tMin : 0.0 },
    { "mean", tCount ? tSum / double(tCount) : 0.0 },
    { "max", tMax },
    { "vertices", tCount } };
  doc["settled"] = r.settled.has_value();
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  if (r.settled)
  {
    const FatSettleResult& s = *r.settled;
    shift = s.centroidShift;
    doc["settle"] = { { "converged", s.settle.converged },
      { "steps", s.settle.steps },
      { "cg_iterations", s.settle.cgIterations },
      { "force_residual", s.settle.forceResidual },
      { "fixed_nodes", s.fixedNodes },
      { "inverted_tetrahedra", s.invertedTetrahedra },
      { "max_displacement_mm", s.maxDisplacement },
      { "seconds", s.seconds } };
  }
  doc["layer_centroid_shift_mm"] = vec(shift);
  doc["material"] = { { "young_kpa", options.settling.material.youngModulus },
    { "poisson", options.settling.material.poissonRatio },
    { "density_kg_m3", options.settling.density * 1e9 } };
  doc["picture"] = rendered ? "fat.png" : "";
  doc["warnings"] = warnings;
  writeJsonReport(dir / "report.json", doc);
  writeJsonReport(dir / "fat.json", doc);
  reportProgress(progress, 1.0, "done");

  log << "fat: " << r.applications << " brush applications, " << r.markedVertices
      << " no-fat vertices (" << marksSource << ")\n"
      << "  layer " << std::setprecision(4) << r.betweenVolume / 1000 << " ml between the skins, "
      << r.volume.tetrahedra.size() << " tetrahedra holding " << r.volume.tetrahedraVolume / 1000
      << " ml; min dihedral " << std::setprecision(3) << r.volume.minDihedralDegrees
      << " deg, max radius-edge " << r.volume.maxRadiusEdgeRatio << "\n"
      << "  thickness max " << tMax << " mm\n";
  if (stood)
  {
    log << "  stood up: the UFU turned " << stood->report.ufuRotationDegrees
        << " degrees, the fat carried with the abdominal wall\n";
  }
  if (r.settled)
  {
    log << "  settled (" << toString(posture) << "): "
        << (r.settled->settle.converged ? "converged" : "NOT converged") << " in "
        << r.settled->settle.steps << " steps, " << r.settled->seconds
        << " s; centroid moved (" << shift.x() << ", " << shift.y() << ", " << shift.z()
        << ") mm\n";
  }
  for (const auto& w : warnings)
  {
    log << "  warning: " << w << "\n";
  }
  log << "  wrote " << dir.string() << "\n";
}

} // namespace gravida
