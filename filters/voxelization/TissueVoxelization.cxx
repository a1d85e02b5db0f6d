#include "TissueVoxelization.h"

#include "MeshVoxelization.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace gravida
{

ImageGeometry voxelGridFor(const std::vector<const TriangleMesh*>& meshes,
  double spacing,
  double margin)
{
  if (!(spacing > 0) || !std::isfinite(spacing))
  {
    throw std::invalid_argument(
      "the voxel spacing must be positive and finite (got " + std::to_string(spacing) + " mm)");
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto* m : meshes)
  {
    for (const auto& p : m->points)
    {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  if (!(lo.array() <= hi.array()).all())
  {
    throw std::invalid_argument("nothing to voxelise: no mesh has points");
  }
  ImageGeometry g;
  g.spacing = Eigen::Vector3d::Constant(spacing);
  for (int a = 0; a < 3; ++a)
  {
    const double first = std::floor((lo[a] - margin) / spacing) * spacing;
    const double last = std::ceil((hi[a] + margin) / spacing) * spacing;
    g.origin[a] = first;
    g.size[std::size_t(a)] = int(std::llround((last - first) / spacing)) + 1;
  }
  return g;
}

VoxelLabels voxelizeTissues(const std::vector<VoxelTissue>& tissues,
  const ImageGeometry& geometry,
  std::vector<VoxelTissueFigures>* figures,
  const ProgressCallback& progress)
{
  VoxelLabels labels(geometry, 0);
  std::vector<VoxelTissueFigures> f(tissues.size());
  for (std::size_t t = 0; t < tissues.size(); ++t)
  {
    f[t].label = tissues[t].label;
    f[t].name = tissues[t].name;
    // Volume and area only (computeMeshProperties's edge sort would cost more memory than a
    // coarse grid).
    for (const auto& m : tissues[t].meshes)
    {
      f[t].meshVolume += signedVolume(m);
      for (const auto& tri : m.triangles)
      {
        f[t].meshArea += 0.5 * (m.points[std::size_t(tri[1])] - m.points[std::size_t(tri[0])])
                                 .cross(m.points[std::size_t(tri[2])] - m.points[std::size_t(tri[0])])
                                 .norm();
      }
    }
  }
  // Painting order: lowest priority first; among equal ones the larger volume, then the lower
  // label.
  std::vector<std::size_t> order(tissues.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(),
    order.end(),
    [&](std::size_t a, std::size_t b)
    {
      if (tissues[a].priority != tissues[b].priority)
      {
        return tissues[a].priority < tissues[b].priority;
      }
      if (f[a].meshVolume != f[b].meshVolume)
      {
        return f[a].meshVolume > f[b].meshVolume;
      }
      return tissues[a].label < tissues[b].label;
    });
  const Eigen::Matrix3d toIndex = geometry.indexToWorldMatrix().inverse();
  const std::size_t nx = std::size_t(geometry.size[0]), ny = std::size_t(geometry.size[1]);
  for (std::size_t n = 0; n < order.size(); ++n)
  {
    const std::size_t t = order[n];
    reportProgress(progress, double(n) / double(order.size()), "voxelising " + tissues[t].name);
    for (const auto& mesh : tissues[t].meshes)
    {
      if (mesh.points.empty())
      {
        continue;
      }
      // The sub-grid of the mesh's bounds, on the same lattice.
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
      for (const auto& p : mesh.points)
      {
        if (!p.allFinite())
        {
          throw std::invalid_argument(
            "the mesh of " + tissues[t].name + " has a non-finite vertex");
        }
        const Eigen::Vector3d q = toIndex * (p - geometry.origin);
        lo = lo.cwiseMin(q);
        hi = hi.cwiseMax(q);
      }
      int i0[3], i1[3];
      bool empty = false;
      for (int a = 0; a < 3; ++a)
      {
        i0[a] = std::max(0, int(std::ceil(lo[a])));
        i1[a] = std::min(geometry.size[std::size_t(a)] - 1, int(std::floor(hi[a])));
        empty = empty || i0[a] > i1[a];
      }
      if (empty)
      {
        continue;
      }
      ImageGeometry sub = geometry;
      sub.size = { i1[0] - i0[0] + 1, i1[1] - i0[1] + 1, i1[2] - i0[2] + 1 };
      sub.origin = geometry.indexToWorld(Eigen::Vector3d(i0[0], i0[1], i0[2]));
      const std::size_t subNy = std::size_t(sub.size[1]);
      std::atomic<std::size_t> inside{ 0 }, fresh{ 0 };
      const std::uint8_t value = tissues[t].label;
      // Rays along x: each span is a run of consecutive bytes of the grid.
      forEachInsideSpan(mesh,
        sub,
        [&](std::size_t column, int k0, int k1)
        {
          const std::size_t j = std::size_t(i0[1]) + column % subNy;
          const std::size_t k = std::size_t(i0[2]) + column / subNy;
          std::uint8_t* row = labels.data.data() + nx * (j + ny * k) + std::size_t(i0[0]);
          // A voxel holding this tissue's label already lies in one of its earlier meshes (each
          // tissue has its own label and is painted at once).
          std::size_t already = 0;
          for (int x = k0; x <= k1; ++x)
          {
            already += row[x] == value;
            row[x] = value;
          }
          inside += std::size_t(k1 - k0 + 1);
          fresh += std::size_t(k1 - k0 + 1) - already;
        },
        0);
      f[t].insideVoxels += inside;
      f[t].unionVoxels += fresh;
    }
  }
  // What each tissue holds in the end.
  std::vector<std::size_t> count(256, 0);
  for (std::uint8_t v : labels.data)
  {
    ++count[v];
  }
  const double voxel = geometry.voxelVolume();
  const double h = std::cbrt(voxel);
  for (auto& x : f)
  {
    x.voxels = count[x.label];
    x.volumeAgrees =
      std::abs(double(x.insideVoxels) * voxel - x.meshVolume) <= 0.1 * x.meshArea * h;
  }
  reportProgress(progress, 1.0, "voxelised");
  if (figures)
  {
    *figures = std::move(f);
  }
  return labels;
}

} // namespace gravida
