#include "SceneSession.h"

#include "AtomicFile.h"
#include "BuildCommand.h"
#include "ContentHash.h"
#include "EmbeddingPanel.h"
#include "FatPanel.h"
#include "FatStrokesIO.h"
#include "IOError.h"
#include "JsonReport.h"
#include "MainWindow.h"
#include "PosturePanel.h"
#include "ReconstructionPanel.h"
#include "Scene.h"
#include "VoxelPanel.h"

#include <cstdlib>
#include <fstream>
#include <ostream>

namespace gravida
{
namespace fs = std::filesystem;

bool isSceneFile(const fs::path& path)
{
  const std::string name = path.filename().string();
  if (path.extension() != ".json" || (name.size() >= 9 && name.substr(name.size() - 9) == ".mrk.json"))
  {
    return false;
  }
  const nlohmann::json doc = readJsonReport(path);
  return doc.is_object() && doc.contains("gravida_scene");
}

fs::path sceneBuildFolder(const fs::path& scene)
{
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  const fs::path root = xdg && *xdg ? fs::path(xdg)
    : home && *home                 ? fs::path(home) / ".cache"
                                    : fs::temp_directory_path();
  const fs::path absolute = fs::absolute(scene).lexically_normal();
  return root / "gravida" / "builds" /
         (absolute.stem().string() + "-" + ContentHash().add(absolute.string()).hex().substr(0, 8));
}

std::vector<fs::path> buildSceneForViewing(const fs::path& scene,
  std::ostream& log,
  const ProgressCallback& progress,
  const std::function<bool(const std::exception&)>& rethrow)
{
  BuildJob job;
  job.scene = scene;
  job.outputFolder = sceneBuildFolder(scene);
  fs::create_directories(job.outputFolder.parent_path());
  job.rethrow = rethrow;
  if (progress)
  {
    job.progress = [progress](const std::string& stage) -> ProgressCallback
    {
      return [progress, stage](double f, const std::string& text)
      { progress(f, "building: " + stage + (text.empty() ? "" : ": " + text)); };
    };
  }
  const BuildResult r = runBuildJob(job, log);
  const fs::path out = job.outputFolder;
  std::vector<fs::path> open;
  std::error_code ec;
  if (fs::exists(out / "reconstruct", ec))
  {
    // The smooth meshes; they bring the label map they were made from, its image and landmarks.
    open.push_back(out / "reconstruct");
  }
  else if (r.scene.phantom)
  {
    open.push_back(out / "phantom");
  }
  else if (r.scene.segmentation)
  {
    const SceneSegmentation& s = *r.scene.segmentation;
    open.push_back(s.labels);
    open.push_back(s.landmarks);
    if (s.image)
    {
      open.push_back(*s.image);
    }
  }
  // The voxel model brings the model folder it names (OUT's); without one, the model alone.
  open.push_back(fs::exists(out / "voxelize", ec) ? out / "voxelize" : out / r.model);
  return open;
}

void applySceneToTools(MainWindow& w, const SceneDescription& d)
{
  if (d.reconstructionMethod != "truth")
  {
    w.reconstructionPanel()->setOptions(d.reconstruction);
  }
  if (d.body == "builtin")
  {
    w.embeddingPanel()->setBodyChoice(d.bodyParameters.stature, d.similarity);
  }
  w.posturePanel()->setControls(d.posture);
  if (d.voxels)
  {
    w.voxelPanel()->setSpacing(d.voxels->spacing);
    w.voxelPanel()->setSelfIntersectionCheck(d.voxels->checkSelfIntersections);
  }
  w.voxelPanel()->setFrequency(d.frequencies.front());
}

namespace
{
/// The unit from what is open: a phantom folder's parameters, or the shown label map (with the
/// landmark set holding the registration's three, and the image).
nlohmann::json unitFromSession(const Scene& scene)
{
  std::error_code ec;
  const auto labels = scene.firstVisible(ObjectKind::Labels);
  for (const auto& o : scene.objects())
  {
    if (o->kind == ObjectKind::Labels && !o->file.empty() &&
        fs::exists(o->file.parent_path() / "phantom.json", ec))
    {
      const nlohmann::json p = readJsonReport(o->file.parent_path() / "phantom.json");
      if (p.is_object() && p.contains("parameters"))
      {
        const auto& q = p["parameters"];
        return { { "phantom",
          { { "ga_weeks", q.value("gestational_age_weeks", 0.0) },
            { "modality", q.value("modality", "mri") },
            { "presentation", q.value("presentation", "cephalic") },
            { "placenta", q.value("placenta", "anterior") }, { "seed", q.value("seed", 1) } } } };
      }
    }
  }
  if (!labels || labels->file.empty())
  {
    throw std::invalid_argument("save scene: open a phantom folder or a label map (the unit) first");
  }
  nlohmann::json seg = { { "labels", labels->file.string() } };
  for (const auto& o : scene.objects())
  {
    if (o->kind == ObjectKind::Landmarks && !o->file.empty() && !seg.contains("landmarks"))
    {
      seg["landmarks"] = o->file.string();
    }
    if (o->kind == ObjectKind::Image && !o->file.empty() && !seg.contains("image"))
    {
      seg["image"] = o->file.string();
    }
  }
  if (!seg.contains("landmarks"))
  {
    throw std::invalid_argument("save scene: the unit needs its landmarks (femoral heads, L3/L4 "
                                "disc): open or place a landmark set first");
  }
  return { { "segmentation", seg } };
}
} // namespace

nlohmann::json sessionScene(const MainWindow& w,
  const std::optional<SceneDescription>& opened,
  const fs::path& fileIn)
{
  const fs::path file = fs::absolute(fileIn).lexically_normal();
  const fs::path dir = file.parent_path();
  nlohmann::json doc;
  if (opened)
  {
    doc = opened->document;
    rebaseScenePaths(doc, opened->file.parent_path(), dir);
  }
  else
  {
    doc = { { "gravida_scene", SceneFormatVersion }, { "unit", unitFromSession(*w.scene()) } };
    rebaseScenePaths(doc, dir, dir);
    doc["body"] = { { "mesh", "builtin" } };
  }
  doc["name"] = file.stem().string();

  const ReconstructionOptions r = w.reconstructionPanel()->options();
  if (!(opened && opened->reconstructionMethod == "truth"))
  {
    doc["reconstruction"] = { { "method", toString(r.method) },
      { "fit", r.fit == MlsFit::Plane ? "plane" : "sphere" }, { "support_mm", r.support },
      { "resolution_mm", r.resolution }, { "k", r.neighbours },
      { "hole_threshold_mm", r.holeThreshold }, { "adaptive_support", r.adaptiveSupport } };
  }
  if (!doc["body"].is_object() || doc["body"].value("mesh", "builtin") == "builtin")
  {
    doc["body"]["mesh"] = "builtin";
    doc["body"]["stature_mm"] = w.embeddingPanel()->stature();
  }
  doc["embedding"]["similarity"] = w.embeddingPanel()->similarity();
  const PostureOptions p = w.posturePanel()->controls();
  doc["posture"]["name"] = p.posture == Posture::Standing ? "standing" : "supine";
  doc["posture"]["angle_deg"] = p.angleDegrees;
  doc["posture"]["cell_mm"] = p.cellSize;
  doc["materials"]["trunk"] = { { "young_kpa", p.material.youngModulus },
    { "poisson", p.material.poissonRatio } };
  if (!doc.contains("voxels") || !doc["voxels"].is_null()) // null: the scene opened had none
  {
    doc["voxels"]["spacing_mm"] = w.voxelPanel()->spacing();
    doc["voxels"]["self_intersection_check"] = w.voxelPanel()->selfIntersectionCheck();
  }
  // The tool shows one frequency: it replaces the first of the scene's, the others stay.
  if (doc.contains("frequencies_hz") && doc["frequencies_hz"].is_array() && !doc["frequencies_hz"].empty())
  {
    doc["frequencies_hz"][0] = w.voxelPanel()->frequency();
  }
  else
  {
    doc["frequencies_hz"] = { w.voxelPanel()->frequency() };
  }

  // The fat tool's strokes, beside the scene, on the skin they were drawn on.
  const FatPanel* fat = w.fatPanel();
  std::vector<fs::path> written;
  if (!fat->strokes().empty())
  {
    const fs::path strokes = dir / (file.stem().string() + ".strokes.json");
    writeFatStrokes(strokes, fat->strokes());
    written.push_back(strokes);
    // Over the opened scene's layer settings (settling, TetGen's bounds), the tool's strokes.
    nlohmann::json f = doc.contains("fat") && doc["fat"].is_object() ? doc["fat"] : nlohmann::json::object();
    f["strokes"] = strokes.filename().string();
    f["drawn_on"] = "model";
    if (!f.contains("settle"))
    {
      f["settle"] = true;
    }
    const FatPanel::Edits e = fat->edits();
    if ((e.source == "default" || e.source == "none") && e.painted.empty())
    {
      f["no_fat"] = e.source.toStdString();
    }
    else
    {
      const fs::path marks = dir / (file.stem().string() + ".marks.json");
      writeNoFatMarks(marks, fat->marks());
      written.push_back(marks);
      f["no_fat"] = marks.filename().string();
    }
    doc["fat"] = f;
  }
  try
  {
    parseScene(doc, file); // what is written builds
  }
  catch (...)
  {
    for (const auto& f : written)
    {
      std::error_code ec;
      fs::remove(f, ec);
    }
    throw;
  }
  return doc;
}

void saveSessionScene(const MainWindow& w,
  const std::optional<SceneDescription>& opened,
  const fs::path& file)
{
  const nlohmann::json doc = sessionScene(w, opened, file);
  writeJsonReport(file, doc);
}

} // namespace gravida
