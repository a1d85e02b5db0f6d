#include "InfoCommand.h"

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

#include <vtkCellData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <iomanip>
#include <ostream>

namespace gravida
{
namespace
{
std::string vec(const Eigen::Vector3d& v, int precision = 4)
{
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v[0] << " " << v[1] << " " << v[2];
  return s.str();
}

void row(std::ostream& out, const std::string& key, const std::string& value)
{
  out << std::left << std::setw(16) << key << value << "\n";
}

void printImage(const std::filesystem::path& file, std::ostream& out,
  const std::optional<std::filesystem::path>& tablePath)
{
  const ImageInfo info = readImageInfo(file);
  const auto& g = info.geometry;
  row(out, "file", file.string());
  row(out, "kind", "image, " + info.format);
  row(out, "dimensions", std::to_string(g.size[0]) + " x " + std::to_string(g.size[1]) + " x " +
      std::to_string(g.size[2]) + " voxels");
  row(out, "spacing", vec(g.spacing, 6) + " mm");
  row(out, "origin", vec(g.origin, 6) + " mm (LPS)");
  for (int r = 0; r < 3; ++r)
  {
    row(out, r == 0 ? "direction" : "", vec(g.direction.row(r).transpose(), 6));
  }
  if (info.dicomFiles)
  {
    row(out, "DICOM files", std::to_string(info.dicomFiles));
  }
  row(out, "voxel type", info.componentType + (info.components > 1 ? " x " + std::to_string(info.components) : std::string()));
  const Eigen::Vector3d c0 = g.indexToWorld(Eigen::Vector3d(0, 0, 0));
  const Eigen::Vector3d c1 = g.indexToWorld(Eigen::Vector3d(g.size[0] - 1, g.size[1] - 1, g.size[2] - 1));
  row(out, "extent", vec(c0.cwiseMin(c1), 2) + "  to  " + vec(c0.cwiseMax(c1), 2) + " mm (voxel centres)");
  for (const auto& w : info.warnings)
  {
    row(out, "warning", w);
  }

  const bool seg = compoundExtension(file) == ".seg.nrrd";
  LabelTable embedded;
  LabelMap labels;
  if (seg)
  {
    labels = readLabelMap(file, &embedded);
  }
  else
  {
    // An image unless it holds whole numbers 0..65535 that mostly agree with their neighbours
    // (asLabelMap), whatever its voxel type: a float image of fractions, a CT in signed
    // Hounsfield units, a T1 of 0-255, as the workstation reads them and gravida reconstruct
    // refuses them; a segmentation written as float is a label map.
    const IntensityImage img = readIntensityImage(file);
    std::string why;
    auto map = asLabelMap(img, file.filename().string(), &why);
    if (map)
    {
      labels = std::move(*map);
    }
    else
    {
      const auto [mn, mx] = std::minmax_element(img.data.begin(), img.data.end());
      double sum = 0;
      for (float v : img.data)
      {
        sum += v;
      }
      std::ostringstream s;
      s << *mn << " .. " << *mx << ", mean " << sum / img.data.size();
      row(out, "intensities", s.str());
      if (!why.empty())
      {
        row(out, "note", why.substr(why.find(": ") + 2));
      }
      return;
    }
  }
  // The names gravida reconstruct, snapshot and the workstation give its labels.
  const auto hist = labelHistogram(labels);
  const LabelMapTable names = labelTableForMap(file, embedded, hist, tablePath);
  const LabelTable& table = names.table;
  const std::string tableSource = names.table.empty()    ? "none ('label N')"
                                  : names.source.empty() ? "Gravida's tissue table"
                                  : names.source == file ? "segments in the file"
                                                         : names.source.string();
  if (!names.missing.empty())
  {
    row(out, "warning", names.missing);
  }
  const std::size_t present = std::count_if(hist.begin(), hist.end(), [](const auto& p) { return p.first != 0; });
  row(out, "labels", std::to_string(present) + " present, names from " + tableSource);
  out << "  " << std::right << std::setw(6) << "value" << std::setw(12) << "voxels" << std::setw(16) << "volume (mL)"
      << "  name\n";
  for (const auto& [value, count] : hist)
  {
    if (value == 0)
    {
      continue;
    }
    const LabelEntry* e = table.find(value);
    out << "  " << std::setw(6) << value << std::setw(12) << count << std::setw(16) << std::fixed
        << std::setprecision(3) << count * g.voxelVolume() / 1000.0 << "  "
        << (e ? e->name : std::string("(not in the table)")) << "\n";
  }
}

void printMesh(const std::filesystem::path& file, std::ostream& out)
{
  auto pd = readPolyData(file);
  const TriangleMesh mesh = toTriangleMesh(pd);
  const MeshProperties p = computeMeshProperties(mesh);
  row(out, "file", file.string());
  row(out, "kind", "surface mesh");
  row(out, "points", std::to_string(p.points));
  row(out, "triangles", std::to_string(p.triangles));
  row(out, "components", std::to_string(p.components));
  row(out, "closed", p.closed ? "yes" : "no (" + std::to_string(p.boundaryEdges) + " boundary edges)");
  row(out, "manifold", p.manifold ? "yes" : "no (" + std::to_string(p.nonManifoldEdges) + " non-manifold edges, " +
      std::to_string(p.nonManifoldVertices) + " non-manifold vertices)");
  row(out, "oriented", p.consistentlyOriented ? (p.closed ? (p.signedVolume >= 0 ? "consistently, outward" : "consistently, inward") : "consistently")
                                             : "no (" + std::to_string(p.inconsistentEdges) + " edges disagree)");
  if (p.degenerateTriangles)
  {
    row(out, "degenerate", std::to_string(p.degenerateTriangles) + " triangles");
  }
  row(out, "Euler char.", std::to_string(p.eulerCharacteristic));
  std::ostringstream a, v;
  a << std::fixed << std::setprecision(3) << p.area << " mm^2";
  row(out, "area", a.str());
  if (p.closed)
  {
    v << std::fixed << std::setprecision(3) << std::abs(p.signedVolume) << " mm^3 (" << std::abs(p.signedVolume) / 1000.0 << " mL)";
    row(out, "volume", v.str());
  }
  else
  {
    row(out, "volume", "undefined (not closed)");
  }
  row(out, "bounds", vec(p.boundsMin, 3) + "  to  " + vec(p.boundsMax, 3) + " mm");
  for (int i = 0; i < pd->GetPointData()->GetNumberOfArrays(); ++i)
  {
    if (const char* name = pd->GetPointData()->GetArrayName(i))
    {
      row(out, i == 0 ? "point arrays" : "", name);
    }
  }
}

void printLandmarks(const std::filesystem::path& file, std::ostream& out)
{
  const LandmarkSet set = readLandmarks(file);
  row(out, "file", file.string());
  row(out, "kind", "landmarks, " + std::to_string(set.size()) + " points");
  out << "  " << std::left << std::setw(22) << "label" << std::setw(34) << "LPS (mm)" << "RAS (mm)\n";
  for (const auto& l : set)
  {
    const Eigen::Vector3d ras(-l.position[0], -l.position[1], l.position[2]);
    out << "  " << std::left << std::setw(22) << l.label << std::setw(34) << vec(l.position, 3) << vec(ras, 3) << "\n";
  }
}

void printLabelTable(const std::filesystem::path& file, std::ostream& out)
{
  const LabelTable table = readLabelTable(file);
  row(out, "file", file.string());
  row(out, "kind", "label table, " + std::to_string(table.entries().size()) + " labels");
  for (const auto& e : table.entries())
  {
    out << "  " << std::right << std::setw(6) << e.value << "  rgb " << std::setw(3) << e.rgb[0] << " " << std::setw(3)
        << e.rgb[1] << " " << std::setw(3) << e.rgb[2] << "  " << e.name << "\n";
  }
}
// A folder that is no DICOM series: one of Gravida's (gravidaFolderKind), or a folder of images
// or meshes without a .dcm file.
bool isGravidaFolder(const std::filesystem::path& dir)
{
  if (gravidaFolderKind(dir) != GravidaFolder::None)
  {
    return true;
  }
  std::error_code ec;
  bool known = false;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
  {
    const std::string ext = compoundExtension(e.path());
    if (ext == ".dcm" || ext == ".ima")
    {
      return false;
    }
    const FileKind k = fileKindOf(e.path());
    known = known || (e.is_regular_file() && (k == FileKind::Image || k == FileKind::Mesh));
  }
  return known;
}

// What Gravida made the folder (by the file each stage leaves), the files it holds by kind, and
// for gravida reconstruct's folder its tissues from report.json.
void printFolder(const std::filesystem::path& dir, std::ostream& out)
{
  std::error_code ec;
  auto has = [&](const char* f) { return std::filesystem::exists(dir / f, ec); };
  nlohmann::json report;
  if (has("report.json"))
  {
    try
    {
      report = nlohmann::json::parse(std::ifstream(dir / "report.json"));
    }
    catch (const nlohmann::json::exception&)
    {
      report = nlohmann::json();
    }
  }
  const GravidaFolder folder = gravidaFolderKind(dir);
  const bool reconstruction = folder == GravidaFolder::Reconstruction && report.is_object() &&
    report.contains("tissues") && report.contains("method");
  std::string kind = "folder";
  switch (folder)
  {
    case GravidaFolder::Build:
      kind = "folder: gravida build output (build.json; the model in model/)";
      break;
    case GravidaFolder::Model:
      kind = std::string("folder: a model (body.vtp") +
        (has("fat.json") ? ", fat.json: gravida fat" : has("simulate.json") ? ", simulate.json: gravida simulate"
          : has("embed.json") ? ", embed.json: gravida embed" : "") + ")";
      break;
    case GravidaFolder::VoxelModel:
      kind = "folder: a voxel model (gravida voxelize)";
      break;
    case GravidaFolder::Phantom:
      kind = "folder: gravida phantom";
      break;
    case GravidaFolder::Reconstruction:
      kind = reconstruction ? "folder: gravida reconstruct output (report.json)" : "folder of meshes";
      break;
    default:
      break;
  }
  row(out, "file", dir.string());
  row(out, "kind", kind);
  std::map<std::string, std::vector<std::string>> byKind;
  std::vector<std::string> folders;
  std::vector<std::filesystem::directory_entry> entries;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
  {
    entries.push_back(e);
  }
  std::sort(entries.begin(), entries.end());
  for (const auto& e : entries)
  {
    const std::string name = e.path().filename().string();
    if (name.empty() || name[0] == '.')
    {
      continue; // a stage's cache or staging
    }
    if (e.is_directory(ec))
    {
      folders.push_back(name + "/");
      continue;
    }
    switch (fileKindOf(e.path()))
    {
      case FileKind::Image: byKind["images"].push_back(name); break;
      case FileKind::Mesh: byKind["meshes"].push_back(name); break;
      case FileKind::Landmarks: byKind["landmarks"].push_back(name); break;
      case FileKind::LabelTable:
        // Any .txt reads as a table; only labels.txt and MRIcron's FILE.nii.txt are kept as one.
        byKind[name == "labels.txt" || (name.size() > 8 && name.compare(name.size() - 8, 8, ".nii.txt") == 0)
            ? "label tables" : "other files"].push_back(name);
        break;
      default: byKind["other files"].push_back(name); break;
    }
  }
  auto list = [](const std::vector<std::string>& names)
  {
    std::string s = std::to_string(names.size()) + ":";
    for (std::size_t i = 0; i < std::min<std::size_t>(names.size(), 6); ++i)
    {
      s += " " + names[i];
    }
    return names.size() > 6 ? s + " ..." : s;
  };
  for (const char* k : { "images", "meshes", "landmarks", "label tables", "other files" })
  {
    if (!byKind[k].empty())
    {
      row(out, k, list(byKind[k]));
    }
  }
  if (!folders.empty())
  {
    row(out, "folders", list(folders));
  }
  if (reconstruction)
  {
    row(out, "input", report.value("input", std::string()));
    row(out, "method", report.value("method", std::string()));
    out << "  " << std::right << std::setw(6) << "label" << std::setw(11) << "triangles" << std::setw(12) << "mesh mL"
        << std::setw(12) << "labels mL" << "  name\n";
    for (const auto& t : report["tissues"])
    {
      out << "  " << std::right << std::setw(6) << t.value("label", 0) << std::setw(11) << t.value("triangles", 0)
          << std::setw(12) << std::fixed << std::setprecision(2) << t.value("mesh_volume_mm3", 0.0) / 1000.0
          << std::setw(12) << t.value("label_volume_mm3", 0.0) / 1000.0 << "  " << t.value("name", std::string())
          << (t.value("closed", true) ? "" : "  (not closed)") << "\n";
      out.unsetf(std::ios::floatfield);
    }
  }
  const bool meshes = folder == GravidaFolder::Reconstruction || folder == GravidaFolder::Model;
  row(out, "note", std::string("a folder, not a file: gravida info describes one of its files, gravida-workstation ") +
      "opens the folder" + (meshes ? ", gravida check DIR -o OUT checks its meshes" : ""));
}
} // namespace

void printFileInfo(const std::filesystem::path& file, std::ostream& out,
  const std::optional<std::filesystem::path>& labelTable)
{
  requireReadableFile(file, true);
  switch (fileKindOf(file))
  {
    case FileKind::DicomSeries:
      if (isGravidaFolder(file))
      {
        printFolder(file, out);
        return;
      }
      printImage(file, out, labelTable);
      return;
    case FileKind::Image:
      printImage(file, out, labelTable);
      return;
    case FileKind::Mesh:
      printMesh(file, out);
      return;
    case FileKind::Landmarks:
      printLandmarks(file, out);
      return;
    case FileKind::LabelTable:
      printLabelTable(file, out);
      return;
    default:
      throw IOError(file, "is of a kind Gravida does not know (images: .nii .nii.gz .nrrd .nhdr .seg.nrrd "
                          ".mha .mhd or a DICOM folder; meshes: .vtp .stl .ply .obj; landmarks: .mrk.json "
                          ".fcsv; label tables: .txt .ctbl)");
  }
}

} // namespace gravida
