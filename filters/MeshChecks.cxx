#include "MeshChecks.h"

#include "MeshVoxelization.h"
#include "TriangleMeshDistance.h"

#include <vtkSMPThreadLocal.h>
#include <vtkSMPTools.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace gravida
{

MeshCheckFigures checkMesh(const TriangleMesh& mesh)
{
  MeshCheckFigures f;
  f.properties = computeMeshProperties(mesh);
  // A mesh that is not manifold (a layer of tetrahedra pinched to an edge at its rim) is checked
  // as a soup: its points duplicated where it is not, the triangles that met there touching.
  f.self = selfIntersections(mesh, !f.properties.manifold);
  return f;
}

WrongSide pointsOnWrongSide(const std::vector<Eigen::Vector3d>& points, const TriangleMeshDistance& surface,
  const MeshProperties& bounds, bool mustBeInside, double tolerance)
{
  vtkSMPThreadLocal<WrongSide> local;
  vtkSMPTools::For(0, static_cast<vtkIdType>(points.size()),
    [&](vtkIdType b, vtkIdType e)
    {
      WrongSide& w = local.Local();
      for (vtkIdType i = b; i < e; ++i)
      {
        const Eigen::Vector3d& p = points[std::size_t(i)];
        const bool inBox = (p.array() >= bounds.boundsMin.array() - tolerance).all() &&
          (p.array() <= bounds.boundsMax.array() + tolerance).all();
        if (!inBox && !mustBeInside)
        {
          continue; // outside the box: outside the surface, as it should be
        }
        const double d = inBox ? surface.signedDistance(p) : surface.closest(p).distance;
        const double wrong = mustBeInside ? d : -d;
        if (wrong > tolerance)
        {
          ++w.vertices;
          if (wrong > w.deepest)
          {
            w.deepest = wrong;
            w.where = p;
          }
        }
      }
    });
  WrongSide all;
  for (const WrongSide& w : local)
  {
    all.vertices += w.vertices;
    if (w.deepest > all.deepest)
    {
      all.deepest = w.deepest;
      all.where = w.where;
    }
  }
  return all;
}

MeshSideTest::MeshSideTest(const TriangleMesh& mesh, double tolerance, std::size_t voxels)
  : Properties(computeMeshProperties(mesh))
  , Distance(std::make_unique<TriangleMeshDistance>(mesh))
  , Tolerance(tolerance)
{
  if (mesh.triangles.empty())
  {
    return;
  }
  const Eigen::Vector3d extent = (Properties.boundsMax - Properties.boundsMin).cwiseMax(1e-3);
  Spacing = std::max(0.25, std::cbrt(extent.prod() / double(std::max<std::size_t>(voxels, 1))));
  ImageGeometry g;
  for (int a = 0; a < 3; ++a)
  {
    Size[std::size_t(a)] = int(std::ceil(extent[a] / Spacing)) + 3;
    g.size[std::size_t(a)] = Size[std::size_t(a)];
  }
  Origin = Properties.boundsMin - Eigen::Vector3d::Constant(Spacing);
  g.origin = Origin;
  g.spacing = Eigen::Vector3d::Constant(Spacing);
  Inside = voxelizeMesh(mesh, g).data;
  Marked.assign(Inside.size(), 0);
  // Every voxel (the cube of its centre +- half a spacing) that a triangle's box meets.
  for (const auto& t : mesh.triangles)
  {
    const Eigen::Vector3d& a = mesh.points[std::size_t(t[0])];
    const Eigen::Vector3d& b = mesh.points[std::size_t(t[1])];
    const Eigen::Vector3d& c = mesh.points[std::size_t(t[2])];
    const Eigen::Vector3d lo = a.cwiseMin(b).cwiseMin(c).array() - tolerance;
    const Eigen::Vector3d hi = a.cwiseMax(b).cwiseMax(c).array() + tolerance;
    int i0[3], i1[3];
    for (int k = 0; k < 3; ++k)
    {
      i0[k] = std::clamp(int(std::floor((lo[k] - Origin[k]) / Spacing + 0.5)), 0, Size[std::size_t(k)] - 1);
      i1[k] = std::clamp(int(std::floor((hi[k] - Origin[k]) / Spacing + 0.5)), 0, Size[std::size_t(k)] - 1);
    }
    for (int z = i0[2]; z <= i1[2]; ++z)
      for (int y = i0[1]; y <= i1[1]; ++y)
        for (int x = i0[0]; x <= i1[0]; ++x)
          Marked[std::size_t(x) + std::size_t(Size[0]) * (std::size_t(y) + std::size_t(Size[1]) * std::size_t(z))] = 1;
  }
}

MeshSideTest::~MeshSideTest() = default;

WrongSide MeshSideTest::wrongSide(const std::vector<Eigen::Vector3d>& points, bool mustBeInside) const
{
  struct Local
  {
    WrongSide w;
    std::size_t queries = 0;
  };
  vtkSMPThreadLocal<Local> local;
  vtkSMPTools::For(0, static_cast<vtkIdType>(points.size()),
    [&](vtkIdType b, vtkIdType e)
    {
      Local& l = local.Local();
      for (vtkIdType i = b; i < e; ++i)
      {
        const Eigen::Vector3d& p = points[std::size_t(i)];
        int v[3];
        bool inGrid = !Inside.empty();
        for (int k = 0; k < 3 && inGrid; ++k)
        {
          const double f = std::floor((p[k] - Origin[k]) / Spacing + 0.5);
          inGrid = f >= 0 && f < Size[std::size_t(k)];
          v[k] = inGrid ? int(f) : 0;
        }
        bool known = false, inside = false;
        if (!inGrid)
        {
          // Beyond the box by more than a voxel and a half, which is more than the tolerance.
          known = 1.5 * Spacing > Tolerance;
          inside = false;
        }
        else
        {
          const std::size_t at = std::size_t(v[0]) + std::size_t(Size[0]) * (std::size_t(v[1]) + std::size_t(Size[1]) * std::size_t(v[2]));
          if (!Marked[at])
          {
            known = true;
            inside = Inside[at] != 0;
          }
        }
        if (known && inside == mustBeInside)
        {
          continue; // on the right side by more than the tolerance
        }
        ++l.queries;
        // Known to be on the wrong side (an unmarked voxel, by the winding number): its depth is its
        // distance; near the surface the sign of the distance decides.
        const double d = known ? (inside ? -1 : 1) * Distance->closest(p).distance : Distance->signedDistance(p);
        const double wrong = mustBeInside ? d : -d;
        if (wrong > Tolerance)
        {
          ++l.w.vertices;
          if (wrong > l.w.deepest)
          {
            l.w.deepest = wrong;
            l.w.where = p;
          }
        }
      }
    });
  WrongSide all;
  for (const Local& l : local)
  {
    Queries += l.queries;
    all.vertices += l.w.vertices;
    if (l.w.deepest > all.deepest)
    {
      all.deepest = l.w.deepest;
      all.where = l.w.where;
    }
  }
  return all;
}

std::vector<std::array<double, 3>> sortedVertexKeys(const TriangleMesh& mesh)
{
  std::vector<std::array<double, 3>> sorted;
  sorted.reserve(mesh.points.size());
  for (const auto& p : mesh.points)
  {
    sorted.push_back({ p.x(), p.y(), p.z() });
  }
  std::sort(sorted.begin(), sorted.end());
  return sorted;
}

std::vector<Eigen::Vector3d> pointsToQuery(const std::vector<Eigen::Vector3d>& points, const MeshProperties& bounds,
  double margin, const std::vector<std::array<double, 3>>& sortedVertices)
{
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : points)
  {
    if ((p.array() >= bounds.boundsMin.array() - margin).all() && (p.array() <= bounds.boundsMax.array() + margin).all() &&
      !std::binary_search(sortedVertices.begin(), sortedVertices.end(), std::array<double, 3>{ p.x(), p.y(), p.z() }))
    {
      out.push_back(p);
    }
  }
  return out;
}

} // namespace gravida
