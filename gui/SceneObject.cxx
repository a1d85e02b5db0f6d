#include "SceneObject.h"

#include "LabelTableIO.h"
#include "VertexClustering.h"
#include "VtkMeshConversion.h"

#include <Eigen/Geometry>

#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>

#include <algorithm>
#include <cmath>

namespace gravida
{

std::string toString(ObjectKind kind)
{
  switch (kind)
  {
  case ObjectKind::Image:
    return "image";
  case ObjectKind::Labels:
    return "label map";
  case ObjectKind::Mesh:
    return "mesh";
  case ObjectKind::Landmarks:
    return "landmarks";
  }
  return "object";
}

std::string toString(MeshRole role)
{
  switch (role)
  {
  case MeshRole::Tissue:
    return "tissue";
  case MeshRole::Body:
    return "body";
  case MeshRole::Skeleton:
    return "bone";
  case MeshRole::Collision:
    return "collision";
  case MeshRole::Other:
    return "mesh";
  }
  return "mesh";
}

const MeshSlabIndex& SceneObject::slabIndex(int axis) const
{
  std::lock_guard<std::mutex> lock(*SlabMutex);
  auto& slot = Slabs[std::size_t(axis)];
  if (!slot)
  {
    slot = std::make_shared<MeshSlabIndex>(*mesh, Eigen::Vector3d::Unit(axis));
  }
  return *slot;
}

void SceneObject::resetSlabIndices()
{
  std::lock_guard<std::mutex> lock(*SlabMutex);
  Slabs = {};
}

void buildDisplayMesh(SceneObject& m, std::size_t maxTriangles)
{
  if (!m.polyData || !m.mesh)
  {
    return;
  }
  vtkSmartPointer<vtkPolyData> source = m.polyData;
  if (m.mesh->triangles.size() > maxTriangles)
  {
    double area = 0;
    for (const auto& t : m.mesh->triangles)
    {
      const auto& a = m.mesh->points[std::size_t(t[0])];
      area +=
        0.5 *
        (m.mesh->points[std::size_t(t[1])] - a).cross(m.mesh->points[std::size_t(t[2])] - a).norm();
    }
    source = toPolyData(clusterVertices(*m.mesh, clusterCellForTriangles(area, maxTriangles)));
  }
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputData(source);
  normals->SplittingOff();
  normals->ConsistencyOff(); // the clustering keeps each triangle's orientation
  normals->ComputeCellNormalsOff();
  normals->Update();
  m.display = normals->GetOutput();
}

void applyMeshDefaults(SceneObject& m, const LabelTable* table)
{
  // The label table's colour, so that an outline has its label's colour on the slices.
  // A "label N" mesh (a map without a table, gravida reconstruct's label_N.vtp) takes the
  // distinct colour its label has on the slices.
  std::optional<std::array<int, 3>> rgb = table ? table->colourForName(m.name) : std::nullopt;
  if (!rgb)
  {
    rgb = defaultLabelTable().colourForName(m.name);
  }
  if (rgb)
  {
    m.color = { (*rgb)[0] / 255.0, (*rgb)[1] / 255.0, (*rgb)[2] / 255.0 };
  }
  switch (m.role)
  {
  case MeshRole::Body:
    if (!rgb)
    {
      m.color = { 0.95, 0.76, 0.65 };
    }
    m.opacity = 0.15;
    break;
  case MeshRole::Skeleton:
    m.color = { 0.93, 0.86, 0.70 };
    break;
  case MeshRole::Collision:
    m.color = { 0.6, 0.6, 0.6 };
    m.opacity = 0.3;
    m.visible = false;
    m.outline = false;
    break;
  default:
    break;
  }
  // The shells around the fetus: see through them.
  if (m.name == "uterine wall")
  {
    m.opacity = 0.35;
  }
  else if (m.name == "amniotic fluid" || m.name == "endometrium")
  {
    m.opacity = 0.25;
  }
}

MeshRole meshRoleForName(const std::string& name)
{
  return name == "body" || name == "maternal body" || name == "maternal tissue" || name == "skin"
           ? MeshRole::Body
           : MeshRole::Tissue;
}

void computeAutoWindow(SceneObject& o)
{
  if (!o.image || o.image->data.empty())
  {
    return;
  }
  // A strided sample is enough for percentiles and keeps opening fast.
  const auto& data = o.image->data;
  const std::size_t stride = std::max<std::size_t>(1, data.size() / 2000000);
  std::vector<float> sorted;
  sorted.reserve(data.size() / stride + 1);
  for (std::size_t i = 0; i < data.size(); i += stride)
  {
    if (std::isfinite(data[i]))
    {
      sorted.push_back(data[i]);
    }
  }
  if (sorted.empty())
  {
    return;
  }
  const std::size_t n = sorted.size();
  auto at = [&](std::size_t k)
  {
    std::nth_element(sorted.begin(), sorted.begin() + long(k), sorted.end());
    return double(sorted[k]);
  };
  const double lo = at(n / 100), hi = std::max(lo + 1e-3, at(std::min(n - 1, n * 995 / 1000)));
  o.minimum = *std::min_element(sorted.begin(), sorted.end());
  o.maximum = *std::max_element(sorted.begin(), sorted.end());
  o.autoWindow = o.window = hi - lo;
  o.autoLevel = o.level = 0.5 * (hi + lo);
}

} // namespace gravida
