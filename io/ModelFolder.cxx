#include "ModelFolder.h"

#include "IOError.h"
#include "LandmarkIO.h"
#include "MeshIO.h"
#include "TransformIO.h"
#include "VolumeMeshIO.h"
#include "VtkMeshConversion.h"

#include <nlohmann/json.hpp>

#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>

namespace gravida
{
namespace fs = std::filesystem;

namespace
{
bool isMeshFile(const fs::path& p)
{
  std::string ext = p.extension().string();
  std::transform(
    ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".vtp" || ext == ".stl" || ext == ".ply" || ext == ".obj";
}

std::vector<NamedMesh> readNamedMeshes(const fs::path& dir, bool requireClosed)
{
  std::vector<NamedMesh> out;
  for (const auto& file : meshFilesIn(dir))
  {
    TriangleMesh mesh = readMesh(file);
    if (requireClosed)
    {
      const MeshProperties p = computeMeshProperties(mesh);
      if (!p.closed)
      {
        throw IOError(file,
          "is not closed (" + std::to_string(p.boundaryEdges) +
            " boundary edges): the model's tissue meshes must be closed surfaces");
      }
      if (!p.consistentlyOriented)
      {
        throw IOError(file, "is not consistently oriented");
      }
      if (p.signedVolume < 0)
      {
        flipOrientation(mesh);
      }
    }
    out.push_back({ tissueNameForFileStem(file.stem().string()), std::move(mesh) });
  }
  return out;
}

TriangleMesh readOptionalMesh(const fs::path& file)
{
  std::error_code ec;
  return fs::exists(file, ec) ? readMesh(file) : TriangleMesh{};
}
} // namespace

std::vector<fs::path> meshFilesIn(const fs::path& dir)
{
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
  {
    return files;
  }
  for (const auto& entry : fs::directory_iterator(dir))
  {
    if (entry.is_regular_file() && isMeshFile(entry.path()))
    {
      files.push_back(entry.path());
    }
  }
  // Natural order: runs of digits compare by their number, so label_2 comes before label_10
  // (an atlas's meshes, gravida reconstruct's "label N"); names without digits in name order.
  auto naturalLess = [](const fs::path& pa, const fs::path& pb)
  {
    const std::string a = pa.filename().string(), b = pb.filename().string();
    std::size_t i = 0, j = 0;
    while (i < a.size() && j < b.size())
    {
      const bool da = std::isdigit(static_cast<unsigned char>(a[i])) != 0;
      const bool db = std::isdigit(static_cast<unsigned char>(b[j])) != 0;
      if (da && db)
      {
        std::size_t ei = i, ej = j;
        while (ei < a.size() && std::isdigit(static_cast<unsigned char>(a[ei])))
          ++ei;
        while (ej < b.size() && std::isdigit(static_cast<unsigned char>(b[ej])))
          ++ej;
        // Without leading zeros, the shorter run is the smaller number.
        std::size_t zi = i, zj = j;
        while (zi + 1 < ei && a[zi] == '0')
          ++zi;
        while (zj + 1 < ej && b[zj] == '0')
          ++zj;
        if (ei - zi != ej - zj)
          return ei - zi < ej - zj;
        if (const int c = a.compare(zi, ei - zi, b, zj, ej - zj); c != 0)
          return c < 0;
        i = ei;
        j = ej;
        continue;
      }
      if (a[i] != b[j])
        return a[i] < b[j];
      ++i;
      ++j;
    }
    if (a.size() - i != b.size() - j)
      return a.size() - i < b.size() - j;
    return pa < pb; // equal but for leading zeros: any fixed order
  };
  std::sort(files.begin(), files.end(), naturalLess);
  return files;
}

std::string tissueNameForFileStem(const std::string& stem)
{
  std::string name = stem;
  std::replace(name.begin(), name.end(), '_', ' ');
  return name;
}

std::string fileStemForTissue(const std::string& name)
{
  std::string s = name;
  for (char& c : s)
  {
    if (c == ' ' || c == '/')
    {
      c = '_';
    }
  }
  return s;
}

bool isModelFolder(const fs::path& folder)
{
  std::error_code ec;
  // A body alone is a model too (gravida body, or a fat layer on it): with its skeleton, its fat
  // or its landmarks beside it.
  return fs::is_regular_file(folder / "body.vtp", ec) &&
    (fs::is_directory(folder / "ufu", ec) || fs::is_directory(folder / "skeleton", ec) ||
      fs::is_directory(folder / "fat", ec) || fs::is_regular_file(folder / "landmarks.mrk.json", ec));
}

GravidaFolder gravidaFolderKind(const fs::path& dir)
{
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
  {
    return GravidaFolder::None;
  }
  if (fs::exists(dir / "build.json", ec))
  {
    return GravidaFolder::Build;
  }
  if (isModelFolder(dir))
  {
    return GravidaFolder::Model;
  }
  const bool report = fs::is_regular_file(dir / "report.json", ec);
  if (report)
  {
    try
    {
      std::ifstream in(dir / "report.json");
      if (nlohmann::json::parse(in).value("generator", "") == "gravida voxelize")
      {
        return GravidaFolder::VoxelModel;
      }
    }
    catch (const std::exception&)
    {
      // Not JSON: not a voxel model's report (the reader of the kind says what is wrong).
    }
  }
  if (fs::exists(dir / "labels.nii.gz", ec) || fs::exists(dir / "phantom.json", ec))
  {
    return GravidaFolder::Phantom;
  }
  if (report || !meshFilesIn(dir).empty())
  {
    return GravidaFolder::Reconstruction;
  }
  return GravidaFolder::None;
}

WomanModel readModelFolder(const fs::path& folder, const ModelFolderReadOptions& options)
{
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
  {
    throw IOError(folder, "is not a folder (a model folder holds body.vtp, ufu/, skeleton/, ...)");
  }
  WomanModel model;
  const fs::path bodyFile = folder / "body.vtp";
  if (!fs::exists(bodyFile, ec))
  {
    throw IOError(folder, "has no body.vtp: not a model folder (gravida embed writes one)");
  }
  vtkSmartPointer<vtkPolyData> body = readPolyData(bodyFile);
  model.body = toTriangleMesh(body);
  {
    const MeshProperties p = computeMeshProperties(model.body);
    if (!p.closed)
    {
      throw IOError(bodyFile,
        "is not closed (" + std::to_string(p.boundaryEdges) +
          " boundary edges): the body must be a closed surface");
    }
  }
  vtkPointData* pd = body->GetPointData();
  for (int a = 0; a < pd->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* array = pd->GetArray(a);
    if (!array || !array->GetName() || array->GetNumberOfComponents() != 1 ||
        array->GetNumberOfTuples() != vtkIdType(model.body.points.size()))
    {
      continue;
    }
    const std::string name = array->GetName();
    if (name == "region")
    {
      model.bodyRegions.resize(model.body.points.size());
      for (vtkIdType i = 0; i < array->GetNumberOfTuples(); ++i)
      {
        model.bodyRegions[std::size_t(i)] = static_cast<std::uint8_t>(array->GetTuple1(i));
      }
    }
    else
    {
      std::vector<double> values(model.body.points.size());
      for (vtkIdType i = 0; i < array->GetNumberOfTuples(); ++i)
      {
        values[std::size_t(i)] = array->GetTuple1(i);
      }
      model.bodyScalars.emplace_back(name, std::move(values));
    }
  }

  model.ufu = readNamedMeshes(folder / "ufu", true);
  if (options.requireUfu && model.ufu.empty())
  {
    throw IOError(folder, "has no ufu/ meshes: not a model folder (gravida embed writes one)");
  }
  model.skeleton = readNamedMeshes(folder / "skeleton", false);
  if (options.requireSkeleton && model.skeleton.empty())
  {
    throw IOError(folder, "has no skeleton/ meshes");
  }
  if (options.readCollision)
  {
    model.ufuCollision = readOptionalMesh(folder / "collision" / "ufu.vtp");
    model.bodyCollision = readOptionalMesh(folder / "collision" / "body.vtp");
    model.skeletonCollision = readOptionalMesh(folder / "collision" / "skeleton.vtp");
  }
  model.fatOuter = readOptionalMesh(folder / "fat" / "outer.vtp");
  model.fatInner = readOptionalMesh(folder / "fat" / "inner.vtp");
  if (fs::exists(folder / "fat" / "fat.vtu", ec))
  {
    const VolumeMesh fat = readVolumeMesh(folder / "fat" / "fat.vtu");
    if (fat.type != VolumeMesh::CellType::Tetrahedron)
    {
      throw IOError(folder / "fat" / "fat.vtu", "holds hexahedra: the fat layer is tetrahedra");
    }
    model.fatPoints = fat.points;
    for (const auto& c : fat.cells)
    {
      model.fatTetrahedra.push_back({ c[0], c[1], c[2], c[3] });
    }
  }
  if (fs::exists(folder / "landmarks.mrk.json", ec))
  {
    model.landmarks = readLandmarks(folder / "landmarks.mrk.json");
  }
  if (fs::exists(folder / "transform.tfm", ec))
  {
    model.transform = readItkTransform(folder / "transform.tfm");
  }
  return model;
}

void writeModelFolder(const fs::path& folder, const WomanModel& model)
{
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec)
  {
    throw IOError(folder, "cannot be created: " + ec.message());
  }
  vtkSmartPointer<vtkPolyData> body = toPolyData(model.body);
  if (!model.bodyRegions.empty())
  {
    if (model.bodyRegions.size() != model.body.points.size())
    {
      throw IOError(folder / "body.vtp", "has a region array of the wrong length");
    }
    vtkNew<vtkUnsignedCharArray> region;
    region->SetName("region");
    region->SetNumberOfValues(vtkIdType(model.bodyRegions.size()));
    for (std::size_t i = 0; i < model.bodyRegions.size(); ++i)
    {
      region->SetValue(vtkIdType(i), model.bodyRegions[i]);
    }
    body->GetPointData()->AddArray(region);
  }
  for (const auto& [name, values] : model.bodyScalars)
  {
    if (values.size() != model.body.points.size())
    {
      throw IOError(folder / "body.vtp", "has a point array '" + name + "' of the wrong length");
    }
    vtkNew<vtkDoubleArray> array;
    array->SetName(name.c_str());
    array->SetNumberOfValues(vtkIdType(values.size()));
    for (std::size_t i = 0; i < values.size(); ++i)
    {
      array->SetValue(vtkIdType(i), values[i]);
    }
    body->GetPointData()->AddArray(array);
  }
  writePolyData(folder / "body.vtp", body);
  auto writeParts = [&](const char* sub, const std::vector<NamedMesh>& parts)
  {
    if (parts.empty())
    {
      return;
    }
    fs::create_directories(folder / sub);
    for (const auto& m : parts)
    {
      writeMesh(folder / sub / (fileStemForTissue(m.name) + ".vtp"), m.mesh);
    }
  };
  writeParts("ufu", model.ufu);
  writeParts("skeleton", model.skeleton);
  if (!model.ufuCollision.empty() || !model.bodyCollision.empty() ||
      !model.skeletonCollision.empty())
  {
    fs::create_directories(folder / "collision");
    for (const auto& [mesh, file] :
      { std::pair<const TriangleMesh*, const char*>{ &model.ufuCollision, "ufu.vtp" },
        { &model.bodyCollision, "body.vtp" },
        { &model.skeletonCollision, "skeleton.vtp" } })
    {
      if (!mesh->empty())
      {
        writeMesh(folder / "collision" / file, *mesh);
      }
    }
  }
  if (!model.fatOuter.empty() || !model.fatInner.empty() || !model.fatTetrahedra.empty())
  {
    fs::create_directories(folder / "fat");
    if (!model.fatTetrahedra.empty())
    {
      VolumeMesh fat;
      fat.type = VolumeMesh::CellType::Tetrahedron;
      fat.points = model.fatPoints;
      for (const auto& t : model.fatTetrahedra)
      {
        fat.cells.push_back({ t[0], t[1], t[2], t[3] });
      }
      writeVolumeMesh(folder / "fat" / "fat.vtu", fat);
    }
    if (!model.fatOuter.empty())
    {
      writeMesh(folder / "fat" / "outer.vtp", model.fatOuter);
    }
    if (!model.fatInner.empty())
    {
      writeMesh(folder / "fat" / "inner.vtp", model.fatInner);
    }
  }
  if (!model.landmarks.empty())
  {
    writeLandmarks(folder / "landmarks.mrk.json", model.landmarks);
  }
  if (model.transform)
  {
    writeItkTransform(folder / "transform.tfm", *model.transform);
  }
}

} // namespace gravida
