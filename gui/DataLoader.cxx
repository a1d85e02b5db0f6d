#include "DataLoader.h"

#include "ModelVoxelization.h"
#include "SceneModel.h"

#include "CsvLine.h"
#include "FileFormat.h"
#include "IOError.h"
#include "ImageIO.h"
#include "LabelHistogram.h"
#include "LabelTableIO.h"
#include "LandmarkIO.h"
#include "MeshIO.h"
#include "ModelFolder.h"
#include "VtkMeshConversion.h"

#include <nlohmann/json.hpp>

#include <vtkPolyData.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

namespace gravida
{
namespace fs = std::filesystem;

namespace
{
std::string lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string groupName(const fs::path& p)
{
  const fs::path clean = p.lexically_normal();
  std::string name = (clean.has_filename() ? clean : clean.parent_path()).filename().string();
  return name.empty() ? p.string() : name;
}

// The work of a load: reading tasks that run in parallel, each filling its own object.
class LoadPlan
{
public:
  void add(std::function<SceneObjectPtr()> task) { Tasks.push_back(std::move(task)); }
  std::vector<std::string> Notes;

  std::vector<SceneObjectPtr> run(const ProgressCallback& progress)
  {
    std::vector<SceneObjectPtr> out(Tasks.size());
    std::atomic<std::size_t> next{ 0 }, done{ 0 };
    std::exception_ptr error;
    std::mutex m;
    auto worker = [&]
    {
      for (std::size_t i = next++; i < Tasks.size(); i = next++)
      {
        {
          std::lock_guard<std::mutex> lock(m);
          if (error)
          {
            return;
          }
        }
        try
        {
          const auto t0 = std::chrono::steady_clock::now();
          out[i] = Tasks[i]();
          if (std::getenv("GRAVIDA_PROFILE") && out[i])
          {
            const std::string drawn =
              out[i]->display
                ? ", " + std::to_string(out[i]->display->GetNumberOfPolys()) + " triangles in 3-D"
                : std::string();
            std::fprintf(stderr,
              "read %s in %.3f s%s\n",
              out[i]->file.filename().string().c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              drawn.c_str());
          }
        }
        catch (...)
        {
          std::lock_guard<std::mutex> lock(m);
          if (!error)
          {
            error = std::current_exception();
          }
        }
        const std::size_t d = ++done;
        if (progress)
        {
          std::lock_guard<std::mutex> lock(m);
          progress(double(d) / double(Tasks.size()), "reading");
        }
      }
    };
    const unsigned threads =
      std::max(1u, std::min<unsigned>(std::thread::hardware_concurrency(), 4u));
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads && t < Tasks.size(); ++t)
    {
      pool.emplace_back(worker);
    }
    worker();
    for (auto& t : pool)
    {
      t.join();
    }
    if (error)
    {
      std::rethrow_exception(error);
    }
    out.erase(std::remove(out.begin(), out.end(), nullptr), out.end());
    return out;
  }

private:
  std::vector<std::function<SceneObjectPtr()>> Tasks;
};

SceneObjectPtr meshObject(const fs::path& file,
  MeshRole role,
  const std::string& group,
  std::shared_ptr<const LabelTable> table,
  std::string name = {})
{
  auto o = std::make_shared<SceneObject>();
  o->kind = ObjectKind::Mesh;
  o->name = name.empty() ? tissueNameForFileStem(file.stem().string()) : std::move(name);
  o->group = group;
  o->file = file;
  o->role = role == MeshRole::Tissue ? meshRoleForName(o->name) : role;
  o->polyData = readPolyData(file);
  o->mesh = std::make_shared<TriangleMesh>(toTriangleMesh(o->polyData));
  applyMeshDefaults(*o, table.get());
  buildDisplayMesh(*o);
  // The slab indices of the three slice views, here on the loader's threads rather than on the
  // GUI thread at the first drawing.
  for (int axis = 0; axis < 3; ++axis)
  {
    o->slabIndex(axis);
  }
  return o;
}

// A NIfTI file whose two transforms disagree lies where it was read, which other tools may not
// put it: said, since its slices then miss the others'.
void noteTransforms(SceneObject& o)
{
  if (std::string w = niftiTransformDisagreement(o.file); !w.empty())
  {
    o.notes.push_back(std::move(w));
  }
}

SceneObjectPtr imageObject(const fs::path& file, const std::string& group, std::string name)
{
  auto o = std::make_shared<SceneObject>();
  o->kind = ObjectKind::Image;
  o->name = std::move(name);
  o->group = group;
  o->file = file;
  o->image = std::make_shared<IntensityImage>(readIntensityImage(file));
  computeAutoWindow(*o);
  noteTransforms(*o);
  return o;
}

SceneObjectPtr labelObject(const fs::path& file,
  const std::string& group,
  std::string name,
  const std::optional<fs::path>& table = std::nullopt)
{
  auto o = std::make_shared<SceneObject>();
  o->kind = ObjectKind::Labels;
  o->name = std::move(name);
  o->group = group;
  o->file = file;
  LabelTable embedded;
  auto labels = std::make_shared<LabelMap>(readLabelMap(file, &embedded));
  noteTransforms(*o);
  std::string missing;
  o->table = labelTableFor(file, embedded, *labels, &missing, table);
  if (!missing.empty())
  {
    o->notes.push_back(missing);
  }
  o->labels = labels;
  o->opacity = 0.4;
  return o;
}

SceneObjectPtr landmarkObject(const fs::path& file, const std::string& group, std::string name)
{
  auto o = std::make_shared<SceneObject>();
  o->kind = ObjectKind::Landmarks;
  o->name = std::move(name);
  o->group = group;
  o->file = file;
  o->landmarks = readLandmarks(file);
  o->color = { 1.0, 0.85, 0.0 };
  return o;
}

// Label map or intensity image? See the header. The voxels are read once either way.
SceneObjectPtr imageOrLabelObject(const fs::path& file,
  const std::string& group,
  const std::string& name)
{
  const std::string base = lower(file.filename().string());
  bool labels = compoundExtension(file) == ".seg.nrrd";
  for (const char* hint : { "label", "seg", "mask" })
  {
    labels = labels || base.find(hint) != std::string::npos;
  }
  if (labels)
  {
    return labelObject(file, group, name);
  }
  const ImageInfo info = readImageInfo(file);
  if (info.components != 1)
  {
    return imageObject(file, group, name);
  }
  auto image = std::make_shared<IntensityImage>(readIntensityImage(file));
  // Whole numbers 0..65535, of any voxel type (a segmentation written as float): a label map
  // unless its values change between most neighbours, as an image's do (the 249 grey values of
  // ch2's T1; an atlas of 116 or 384 labels is a map).
  std::shared_ptr<LabelMap> map;
  if (auto m = asLabelMap(*image, file.string()))
  {
    map = std::make_shared<LabelMap>(std::move(*m));
  }
  const bool whole = map != nullptr;
  auto o = std::make_shared<SceneObject>();
  o->name = name;
  o->group = group;
  o->file = file;
  o->notes = info.warnings; // readImageInfo's: the transforms' disagreement
  if (!whole)
  {
    o->kind = ObjectKind::Image;
    o->image = image;
    computeAutoWindow(*o);
    return o;
  }
  o->kind = ObjectKind::Labels;
  std::string missing;
  o->table = labelTableFor(file, LabelTable{}, *map, &missing);
  if (!missing.empty())
  {
    o->notes.push_back(missing);
  }
  o->labels = map;
  o->opacity = 0.4;
  return o;
}

void planImageFile(LoadPlan& plan, const fs::path& file, const std::string& group)
{
  plan.add(
    [file, group]() -> SceneObjectPtr
    {
      const std::string f = file.filename().string();
      const std::string name = f.substr(0, f.size() - compoundExtension(file).size());
      return imageOrLabelObject(file, group, name);
    });
}

void planMeshes(LoadPlan& plan,
  const std::vector<fs::path>& files,
  MeshRole role,
  const std::string& group,
  std::shared_ptr<const LabelTable> table)
{
  for (const auto& f : files)
  {
    plan.add([f, role, group, table] { return meshObject(f, role, group, table); });
  }
}

void planPhantomFolder(LoadPlan& plan, const fs::path& dir)
{
  const std::string group = groupName(dir);
  std::shared_ptr<const LabelTable> table;
  std::error_code ec;
  if (fs::exists(dir / "labels.txt", ec))
  {
    table = std::make_shared<LabelTable>(readLabelTable(dir / "labels.txt"));
  }
  if (fs::exists(dir / "labels.nii.gz", ec))
  {
    plan.add([dir, group] { return labelObject(dir / "labels.nii.gz", group, "labels"); });
  }
  if (fs::exists(dir / "image.nii.gz", ec))
  {
    plan.add([dir, group] { return imageObject(dir / "image.nii.gz", group, "image"); });
  }
  if (fs::exists(dir / "landmarks.mrk.json", ec))
  {
    plan.add(
      [dir, group] { return landmarkObject(dir / "landmarks.mrk.json", group, "landmarks"); });
  }
  planMeshes(plan, meshFilesIn(dir / "truth"), MeshRole::Tissue, group + "/truth", table);
}

void planReconstructFolder(LoadPlan& plan, const fs::path& dir)
{
  const std::string group = groupName(dir);
  std::shared_ptr<const LabelTable> table;
  std::error_code ec;
  fs::path input;
  if (fs::exists(dir / "report.json", ec))
  {
    try
    {
      std::ifstream in(dir / "report.json");
      const auto doc = nlohmann::json::parse(in);
      if (doc.contains("input") && doc["input"].is_string())
      {
        input = doc["input"].get<std::string>();
      }
    }
    catch (const std::exception& e)
    {
      throw IOError(dir / "report.json", std::string("is not valid JSON: ") + e.what());
    }
  }
  // The names reconstruct gave the meshes (labels.txt: the table it was given or found); a
  // folder without one was named by Gravida's table, or comes from before it kept its table.
  std::optional<fs::path> kept;
  if (fs::exists(dir / "labels.txt", ec))
  {
    kept = dir / "labels.txt";
    table = std::make_shared<LabelTable>(readLabelTable(*kept));
  }
  if (!input.empty() && fs::exists(input, ec))
  {
    plan.add([input, group, kept] { return labelObject(input, group, "labels", kept); });
    if (const auto beside = labelTableBeside(input); beside && !kept)
    {
      table = std::make_shared<LabelTable>(readLabelTable(*beside));
    }
    const fs::path image = input.parent_path() / "image.nii.gz";
    if (fs::exists(image, ec) && image != input)
    {
      plan.add([image, group] { return imageObject(image, group, "image"); });
    }
    const fs::path landmarks = input.parent_path() / "landmarks.mrk.json";
    if (fs::exists(landmarks, ec))
    {
      plan.add([landmarks, group] { return landmarkObject(landmarks, group, "landmarks"); });
    }
  }
  else if (!input.empty())
  {
    plan.Notes.push_back(dir.string() + ": the label map it was made from (" + input.string() +
                         ") is gone; only its meshes are shown");
  }
  planMeshes(plan, meshFilesIn(dir), MeshRole::Tissue, group, table);
}

std::vector<SceneObjectPtr> modelFolderObjects(const fs::path& dir)
{
  const std::string group = groupName(dir);
  ModelFolderReadOptions options;
  options.requireUfu = false;
  const WomanModel model = readModelFolder(dir, options);
  std::vector<SceneObjectPtr> out;
  out.push_back(makeMeshObject("body", MeshRole::Body, model.body, group));
  out.back()->file = dir / "body.vtp";
  out.back()->regions = model.bodyRegions;
  for (const auto& m : model.ufu)
  {
    out.push_back(makeMeshObject(m.name, MeshRole::Tissue, m.mesh, group + "/ufu"));
    out.back()->file = dir / "ufu" / (fileStemForTissue(m.name) + ".vtp");
  }
  for (const auto& m : model.skeleton)
  {
    out.push_back(makeMeshObject(m.name, MeshRole::Skeleton, m.mesh, group + "/skeleton"));
    out.back()->file = dir / "skeleton" / (fileStemForTissue(m.name) + ".vtp");
  }
  for (const auto& [mesh, name] :
    { std::pair<const TriangleMesh*, const char*>{ &model.ufuCollision, "ufu" },
      { &model.bodyCollision, "body" },
      { &model.skeletonCollision, "skeleton" } })
  {
    if (!mesh->empty())
    {
      out.push_back(makeMeshObject(
        std::string(name) + " (collision)", MeshRole::Collision, *mesh, group + "/collision"));
      out.back()->file = dir / "collision" / (std::string(name) + ".vtp");
    }
  }
  if (!model.fatTetrahedra.empty() || !model.fatOuter.empty())
  {
    // The fat layer as the voxel model takes it (SceneModel.h).
    out.push_back(
      makeMeshObject(FatLayerObjectName, MeshRole::Tissue, fatLayerSurface(model), group + "/fat"));
    out.back()->file = dir / (model.fatTetrahedra.empty() ? "fat/outer.vtp" : "fat/fat.vtu");
  }
  if (!model.landmarks.empty())
  {
    auto l = std::make_shared<SceneObject>();
    l->kind = ObjectKind::Landmarks;
    l->name = "landmarks";
    l->group = group;
    l->file = dir / "landmarks.mrk.json";
    l->landmarks = model.landmarks;
    l->color = { 1.0, 0.85, 0.0 };
    out.push_back(l);
  }
  return out;
}

/// A `gravida voxelize` output folder: its report says so.
/// The tissue properties of a voxel model's tissues.csv, as the status bar shows them per label.
std::map<LabelValue, std::string> voxelTissueDetails(const fs::path& csv, double frequency)
{
  std::ifstream in(csv);
  std::string line;
  if (!std::getline(in, line))
  {
    throw IOError(csv, "is empty");
  }
  const std::vector<std::string> header = splitCsvLine(line);
  auto column = [&](const char* name)
  {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end())
    {
      throw IOError(csv, std::string("has no column ") + name);
    }
    return std::size_t(it - header.begin());
  };
  const std::size_t id = column("id"), gabriel = column("gabriel_tissue"),
                    sigma = column("conductivity_s_per_m"), eps = column("relative_permittivity"),
                    rho = column("density_kg_per_m3");
  std::map<LabelValue, std::string> out;
  int row = 1;
  while (std::getline(in, line))
  {
    ++row;
    if (line.empty())
    {
      continue;
    }
    const std::vector<std::string> v = splitCsvLine(line);
    try
    {
      if (v.size() < header.size())
      {
        throw std::invalid_argument("too few fields");
      }
      out[LabelValue(std::stoi(v[id]))] = tissuePropertyDetail(
        v[gabriel], std::stod(v[sigma]), std::stod(v[eps]), frequency, std::stod(v[rho]));
    }
    catch (const std::exception& e)
    {
      throw IOError(csv, "line " + std::to_string(row) + " cannot be read (" + e.what() + ")");
    }
  }
  return out;
}

/// A voxel model folder: the grid with its table and tissue properties, and the model folder it
/// was made from when it is still there (its meshes' outlines over the voxels).
void planVoxelFolder(LoadPlan& plan, const fs::path& dir, std::vector<fs::path>& modelFolders)
{
  const std::string group = groupName(dir);
  std::ifstream in(dir / "report.json");
  const auto doc = nlohmann::json::parse(in);
  double frequency = 64e6;
  if (doc.contains("frequencies_hz") && doc["frequencies_hz"].is_array() && !doc["frequencies_hz"].empty())
  {
    frequency = doc["frequencies_hz"][0].get<double>();
  }
  std::error_code ec;
  fs::path grid = dir / "labels.nii.gz";
  if (!fs::exists(grid, ec))
  {
    grid = dir / "labels.mha";
  }
  if (!fs::exists(grid, ec))
  {
    throw IOError(dir, "is a voxel model folder without labels.nii.gz or labels.mha");
  }
  fs::path csv = dir / "tissues.csv";
  if (!fs::exists(csv, ec))
  {
    std::ostringstream name;
    name << "tissues_" << std::setprecision(12) << frequency << "Hz.csv";
    csv = dir / name.str();
  }
  const std::map<LabelValue, std::string> details =
    fs::exists(csv, ec) ? voxelTissueDetails(csv, frequency) : std::map<LabelValue, std::string>{};
  plan.add(
    [grid, group, details]
    {
      auto o = labelObject(grid, group, "voxel model");
      o->labelDetails = details;
      return o;
    });
  fs::path model = doc.value("model", "");
  if (!model.empty() && model.is_relative() && !fs::exists(model / "body.vtp", ec))
  {
    model = dir.parent_path() / model; // written from the folder above, as the demo does
  }
  if (!model.empty() && fs::exists(model / "body.vtp", ec))
  {
    modelFolders.push_back(model);
  }
  else if (!model.empty())
  {
    plan.Notes.push_back(dir.string() + ": the model folder it was made from (" + model.string() +
                         ") is gone; only the voxels are shown");
  }
}

} // namespace

std::string tissuePropertyDetail(const std::string& gabriel,
  double conductivity,
  double permittivity,
  double frequency,
  double density)
{
  std::ostringstream s;
  s << std::setprecision(3) << "(" << gabriel << ": σ " << conductivity << " S/m, εr "
    << permittivity << " at " << std::setprecision(4) << frequency / 1e6 << " MHz, "
    << std::lround(density) << " kg/m³)";
  return s.str();
}

LabelTable labelTableFor(const fs::path& labelFile,
  const LabelTable& embedded,
  const LabelMap& labels,
  std::string* missing,
  const std::optional<fs::path>& given)
{
  const auto histogram = labelHistogram(labels);
  LabelMapTable names = labelTableForMap(labelFile, embedded, histogram, given);
  if (missing)
  {
    *missing = names.missing;
  }
  LabelTable table = std::move(names.table);
  // Values the table does not name: a name and a colour of their own (golden-angle hues).
  for (const auto& [value, count] : histogram)
  {
    (void)count;
    if (value != 0 && !table.find(value))
    {
      LabelEntry e;
      e.value = value;
      e.name = table.nameOf(value);  // "label N"
      e.rgb = table.colourOf(value); // distinctColour(N)
      table.set(e);
    }
  }
  return table;
}

SceneObjectPtr makeMeshObject(const std::string& name,
  MeshRole role,
  TriangleMesh mesh,
  const std::string& group,
  const LabelTable* table)
{
  auto o = std::make_shared<SceneObject>();
  o->kind = ObjectKind::Mesh;
  o->name = name;
  o->group = group;
  o->role = role;
  o->polyData = toPolyData(mesh);
  o->mesh = std::make_shared<TriangleMesh>(std::move(mesh));
  applyMeshDefaults(*o, table);
  buildDisplayMesh(*o);
  return o;
}

LoadedData loadPaths(const std::vector<fs::path>& paths, const ProgressCallback& progress)
{
  LoadPlan plan;
  std::vector<fs::path> modelFolders;
  for (const auto& given : paths)
  {
    fs::path path = given;
    std::error_code ec;
    if (!fs::exists(path, ec))
    {
      throw IOError(path, "no such file or folder");
    }
    // A gravida build output (docs/scene.md): the model it built, as its voxel model
    // (voxelize/, which brings the model it was made from, both in the woman's space) or else its
    // model/; each stage's folder beside them opens on its own.
    if (gravidaFolderKind(path) == GravidaFolder::Build)
    {
      const bool voxels = gravidaFolderKind(path / "voxelize") == GravidaFolder::VoxelModel;
      const fs::path inner = voxels ? path / "voxelize" : path / "model";
      if (!voxels && !isModelFolder(inner))
      {
        throw IOError(path, "is a gravida build output without a voxelize/ or model/ folder (did the build finish?)");
      }
      plan.Notes.push_back(path.filename().string() + " is a gravida build output: its " +
        (voxels ? "voxel model (voxelize/) and the model it was made from are"
                : "model (model/) is") +
        " opened; its stages' folders (phantom/, reconstruct/, embed/, ...) open on their own");
      path = inner;
    }
    if (fs::is_directory(path, ec))
    {
      switch (gravidaFolderKind(path))
      {
      case GravidaFolder::Model:
        modelFolders.push_back(path);
        break;
      case GravidaFolder::VoxelModel:
        planVoxelFolder(plan, path, modelFolders);
        break;
      case GravidaFolder::Phantom:
        planPhantomFolder(plan, path);
        break;
      case GravidaFolder::Reconstruction:
        planReconstructFolder(plan, path);
        break;
      default: // None: a DICOM series (a build output was replaced by its model above)
        plan.add([path] { return imageObject(path, groupName(path), "DICOM series"); });
        break;
      }
      continue;
    }
    switch (fileKindOf(path))
    {
    case FileKind::Image:
      planImageFile(plan, path, groupName(path.parent_path()));
      break;
    case FileKind::Mesh:
      plan.add([path]
        { return meshObject(path, MeshRole::Tissue, groupName(path.parent_path()), nullptr); });
      break;
    case FileKind::Landmarks:
      plan.add(
        [path]
        {
          const std::string f = path.filename().string();
          return landmarkObject(path,
            groupName(path.parent_path()),
            f.substr(0, f.size() - compoundExtension(path).size()));
        });
      break;
    default:
      throw IOError(path,
        "is not a file the workstation opens (images and label maps: .nii, .nii.gz, .nrrd, "
        ".seg.nrrd, .mha, .mhd, DICOM folders; meshes: .vtp, .stl, .ply, .obj; landmarks: "
        ".mrk.json, .fcsv; or a phantom, model or reconstruct folder)");
    }
  }
  // Model folders read through io/ModelFolder (one reader of that layout), alongside the rest.
  std::vector<std::vector<SceneObjectPtr>> models(modelFolders.size());
  for (std::size_t i = 0; i < modelFolders.size(); ++i)
  {
    plan.add(
      [&models, &modelFolders, i]() -> SceneObjectPtr
      {
        models[i] = modelFolderObjects(modelFolders[i]);
        return nullptr;
      });
  }
  LoadedData data;
  data.objects = plan.run(progress);
  for (auto& m : models)
  {
    data.objects.insert(data.objects.end(), m.begin(), m.end());
  }
  // What reading each file found worth saying first, then the load's own notes.
  for (const auto& o : data.objects)
  {
    if (o)
    {
      data.notes.insert(data.notes.end(), o->notes.begin(), o->notes.end());
    }
  }
  data.notes.insert(data.notes.end(), plan.Notes.begin(), plan.Notes.end());
  return data;
}

} // namespace gravida
