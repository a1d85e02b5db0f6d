#include "ModelVoxelization.h"

#include "CollisionModel.h" // countSelfIntersections

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

namespace gravida
{
namespace
{
std::string gigabytes(std::size_t bytes)
{
  std::ostringstream s;
  s.precision(3);
  s << double(bytes) / (1024.0 * 1024.0 * 1024.0) << " GB";
  return s.str();
}

std::string numberText(double x)
{
  std::ostringstream s;
  s << x;
  return s.str();
}

const TissueProperty& require(
  const TissuePropertyTable& table, const std::string& name, const std::string& part)
{
  const TissueProperty* p = table.findByName(name);
  if (!p)
  {
    std::string known;
    for (const auto& t : table.tissues())
    {
      known += (known.empty() ? "" : ", ") + t.name;
    }
    throw VoxelizationInputError(part, "'" + name + "' is not a tissue of the table (known: " + known + ")");
  }
  if (p->label > 255)
  {
    throw VoxelizationInputError(part, "label " + std::to_string(p->label) + " does not fit a byte");
  }
  return *p;
}

VoxelTissue voxelTissue(const TissueProperty& p)
{
  VoxelTissue t;
  t.label = std::uint8_t(p.label);
  t.name = p.name;
  t.priority = p.priority;
  return t;
}
} // namespace

std::size_t physicalMemoryBytes()
{
  const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
  std::size_t bytes = pages > 0 && size > 0 ? std::size_t(pages) * std::size_t(size) : 0;
  // A container's limit, when lower (cgroup v2, then v1; "max" or a huge number means none).
  for (const char* file : { "/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes" })
  {
    std::ifstream in(file);
    unsigned long long limit = 0;
    if (in >> limit && limit > 0 && (bytes == 0 || limit < bytes))
    {
      bytes = std::size_t(limit);
    }
  }
  return bytes;
}

std::vector<VoxelTissue> modelTissues(const WomanModel& model, const TissuePropertyTable& table)
{
  std::vector<VoxelTissue> out;
  auto add = [&](const std::string& tissue, const std::string& part, const TriangleMesh& mesh)
  {
    const TissueProperty& p = require(table, tissue, part);
    for (auto& t : out)
    {
      if (t.label == p.label)
      {
        t.meshes.push_back(mesh);
        return;
      }
    }
    VoxelTissue t = voxelTissue(p);
    t.meshes.push_back(mesh);
    out.push_back(std::move(t));
  };
  add("maternal body", "body.vtp", model.body);
  for (const auto& m : model.ufu)
  {
    add(m.name, "ufu/" + m.name, m.mesh);
  }
  for (const auto& b : model.skeleton)
  {
    add("maternal bone", "skeleton/" + b.name, b.mesh);
  }
  if (!model.fatTetrahedra.empty() || !model.fatOuter.empty())
  {
    add("subcutaneous fat", model.fatTetrahedra.empty() ? "fat/outer.vtp" : "fat/fat.vtu",
      fatLayerSurface(model));
  }
  return out;
}

TriangleMesh fatLayerSurface(const WomanModel& model)
{
  if (!model.fatTetrahedra.empty())
  {
    return tetrahedralBoundary(model.fatPoints, model.fatTetrahedra);
  }
  TriangleMesh shell = model.fatOuter;
  if (!model.fatInner.empty())
  {
    TriangleMesh inner = model.fatInner;
    flipOrientation(inner);
    appendMesh(shell, inner);
  }
  return shell;
}

std::size_t voxelModelBytes(const WomanModel& model, double spacing, double margin)
{
  std::vector<const TriangleMesh*> meshes{ &model.body };
  for (const auto& m : model.ufu)
  {
    meshes.push_back(&m.mesh);
  }
  const ImageGeometry g = voxelGridFor(meshes, spacing, margin < 0 ? spacing : margin);
  return 2 * voxelGridBytes(g);
}

VoxelModel voxelizeModel(const WomanModel& model, const TissuePropertyTable& table,
  const ModelVoxelizationOptions& o, const ProgressCallback& progress)
{
  const auto t0 = std::chrono::steady_clock::now();
  if (!(o.spacing > 0) || !std::isfinite(o.spacing))
  {
    throw std::invalid_argument(
      "the voxel spacing must be positive and finite (got " + numberText(o.spacing) + " mm)");
  }
  std::vector<VoxelTissue> tissues = modelTissues(model, table);
  std::vector<const TriangleMesh*> meshes;
  for (const auto& t : tissues)
  {
    for (const auto& m : t.meshes)
    {
      meshes.push_back(&m);
    }
  }
  const ImageGeometry grid = voxelGridFor(meshes, o.spacing, o.margin < 0 ? o.spacing : o.margin);
  const std::size_t need = 2 * voxelGridBytes(grid);
  const std::size_t limit = o.memoryLimit > 0 ? o.memoryLimit : physicalMemoryBytes();
  if (limit > 0 && need > limit)
  {
    throw VoxelizationInputError("", "at " + numberText(o.spacing) + " mm the grid of " + std::to_string(grid.size[0]) + " x " + std::to_string(grid.size[1]) + " x " +
        std::to_string(grid.size[2]) + " voxels needs " + gigabytes(need) + " (the grid twice, while "
        "it is written); the machine has " + gigabytes(limit));
  }
  // The meshes must be closed and not cross themselves (a crossing surface has no inside).
  reportProgress(progress, 0.0, "checking the meshes");
  auto check = [&](const TriangleMesh& mesh, const std::string& part)
  {
    const MeshProperties p = computeMeshProperties(mesh);
    if (!p.closed && !isWatertight(mesh))
    {
      throw VoxelizationInputError(part, "is not closed (" + std::to_string(p.boundaryEdges) +
        " boundary edges): only a closed surface has an inside");
    }
    if (o.checkSelfIntersections)
    {
      // A crossing surface has no inside of its own: the winding number would still give one
      // (where it winds at least half a turn), which is what --no-self-intersection-check takes.
      const std::size_t crossings = countSelfIntersections(mesh);
      if (crossings > 0)
      {
        throw VoxelizationInputError(part, "crosses itself (" + std::to_string(crossings) +
          (crossings == 1 ? " pair" : " pairs") + " of triangles): its inside is not defined "
          "(--no-self-intersection-check voxelises it by its winding number all the same)");
      }
    }
  };
  check(model.body, "body.vtp");
  for (const auto& m : model.ufu)
  {
    check(m.mesh, "ufu/" + m.name);
  }
  for (const auto& b : model.skeleton)
  {
    check(b.mesh, "skeleton/" + b.name);
  }
  if (!model.fatTetrahedra.empty())
  {
    check(tetrahedralBoundary(model.fatPoints, model.fatTetrahedra), "fat/fat.vtu");
  }
  else
  {
    if (!model.fatOuter.empty())
    {
      check(model.fatOuter, "fat/outer.vtp");
    }
    if (!model.fatInner.empty())
    {
      check(model.fatInner, "fat/inner.vtp");
    }
  }
  VoxelModel out;
  out.labels = voxelizeTissues(tissues, grid, &out.figures,
    [&](double f, const std::string& s) { reportProgress(progress, 0.05 + 0.95 * f, s); });
  for (const auto& t : tissues)
  {
    out.tissues.push_back(table.findByName(t.name));
  }
  for (const auto& f : out.figures)
  {
    if (!f.volumeAgrees)
    {
      out.notes.push_back(f.name + ": its voxels hold " +
        std::to_string(double(f.insideVoxels) * grid.voxelVolume() / 1000) + " mL against the mesh's " +
        std::to_string(f.meshVolume / 1000) + " mL, more than a tenth of a voxel layer over its surface");
    }
    if (f.voxels == 0)
    {
      out.notes.push_back(f.name + ": no voxel left (thinner than the grid, or inside tissues of higher priority)");
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

} // namespace gravida
