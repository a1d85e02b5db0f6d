#include "MeshVoxelization.h"

#include "Box3.h"
#include "ImplicitSurfaceMesher.h"

#include <vtkSMPThreadLocal.h>
#include <vtkSMPTools.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace gravida
{

namespace
{

struct Crossing
{
  long long column; ///< i + nx * j
  double depth;     ///< continuous index along the third axis
  int sign;         ///< +1 entering (winding number goes up along the ray), -1 leaving
  bool operator<(const Crossing& o) const
  {
    return column != o.column ? column < o.column : depth < o.depth;
  }
};

/// Sign of the orientation of p against the edge from P to Q, with p moved by (eps, eps^2) when
/// it lies exactly on the line (simulation of simplicity), evaluated with the edge in a fixed
/// order of its vertex indices so that the two triangles of an edge see exactly opposite signs.
int edgeSign(const Eigen::Vector2d& P,
  int ip,
  const Eigen::Vector2d& Q,
  int iq,
  const Eigen::Vector2d& p)
{
  const bool flip = ip > iq;
  const Eigen::Vector2d& A = flip ? Q : P;
  const Eigen::Vector2d& B = flip ? P : Q;
  const double e = (B.x() - A.x()) * (p.y() - A.y()) - (B.y() - A.y()) * (p.x() - A.x());
  int s = e > 0 ? 1 : e < 0 ? -1 : 0;
  if (s == 0)
  {
    const double dy = B.y() - A.y(), dx = B.x() - A.x();
    s = dy != 0 ? (dy < 0 ? 1 : -1) : (dx > 0 ? 1 : dx < 0 ? -1 : 0);
  }
  return flip ? -s : s;
}

/// Felzenszwalb & Huttenlocher's lower envelope of parabolas w^2 (q - p)^2 + f(p) along one line.
void distanceTransform1D(const double* f,
  double* d,
  int n,
  double w2,
  std::vector<int>& v,
  std::vector<double>& z)
{
  v.resize(static_cast<std::size_t>(n));
  z.resize(static_cast<std::size_t>(n) + 1);
  const double inf = std::numeric_limits<double>::infinity();
  int k = -1;
  for (int q = 0; q < n; ++q)
  {
    if (!std::isfinite(f[q]))
    {
      continue;
    }
    double s = -inf;
    while (k >= 0)
    {
      const int p = v[static_cast<std::size_t>(k)];
      s = ((f[q] + w2 * q * q) - (f[p] + w2 * p * p)) / (2.0 * w2 * (q - p));
      if (s > z[static_cast<std::size_t>(k)])
      {
        break;
      }
      --k;
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = k == 0 ? -inf : s;
    z[static_cast<std::size_t>(k) + 1] = inf;
  }
  if (k < 0)
  {
    std::fill(d, d + n, inf);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q)
  {
    while (z[static_cast<std::size_t>(j) + 1] < q)
    {
      ++j;
    }
    const int p = v[static_cast<std::size_t>(j)];
    d[q] = w2 * (q - p) * (q - p) + f[p];
  }
}

} // namespace

void forEachInsideSpan(const TriangleMesh& mesh,
  const ImageGeometry& grid,
  const std::function<void(std::size_t column, int k0, int k1)>& span,
  int axis)
{
  if (grid.voxelCount() == 0)
  {
    throw std::invalid_argument("voxelizeMesh: the grid has no voxels.");
  }
  if (axis < 0 || axis > 2)
  {
    throw std::invalid_argument("forEachInsideSpan: the axis must be 0, 1 or 2.");
  }
  // The index axes in cyclic order with the ray's last (a rotation: orientation kept).
  const int p0 = (axis + 1) % 3, p1 = (axis + 2) % 3;
  const int nx = grid.size[std::size_t(p0)], ny = grid.size[std::size_t(p1)], nz = grid.size[std::size_t(axis)];
  std::vector<Eigen::Vector3d> u(mesh.points.size());
  const Eigen::Matrix3d toIndex = grid.indexToWorldMatrix().inverse();
  for (std::size_t i = 0; i < u.size(); ++i)
  {
    if (!mesh.points[i].allFinite())
    {
      throw std::invalid_argument(
        "voxelizeMesh: vertex " + std::to_string(i) + " has a non-finite coordinate.");
    }
    const Eigen::Vector3d q = toIndex * (mesh.points[i] - grid.origin);
    u[i] = Eigen::Vector3d(q[p0], q[p1], q[axis]);
  }
  // A reflection in the grid's axes turns the orientation seen in index space around; the filling
  // below only needs the winding number to be non-zero, so it does not matter which way.
  vtkSMPThreadLocal<std::vector<Crossing>> local;
  vtkSMPTools::For(0,
    static_cast<vtkIdType>(mesh.triangles.size()),
    [&](vtkIdType b, vtkIdType e)
    {
      std::vector<Crossing>& out = local.Local();
      for (vtkIdType t = b; t < e; ++t)
      {
        const auto& tri = mesh.triangles[static_cast<std::size_t>(t)];
        const Eigen::Vector3d &a3 = u[tri[0]], &b3 = u[tri[1]], &c3 = u[tri[2]];
        const Eigen::Vector2d a = a3.head<2>(), bb = b3.head<2>(), c = c3.head<2>();
        const double area = (bb.x() - a.x()) * (c.y() - a.y()) - (bb.y() - a.y()) * (c.x() - a.x());
        if (area == 0)
        {
          continue;
        }
        const int orientation = area > 0 ? 1 : -1;
        const int i0 = std::max(0, static_cast<int>(std::ceil(std::min({ a.x(), bb.x(), c.x() }))));
        const int i1 =
          std::min(nx - 1, static_cast<int>(std::floor(std::max({ a.x(), bb.x(), c.x() }))));
        const int j0 = std::max(0, static_cast<int>(std::ceil(std::min({ a.y(), bb.y(), c.y() }))));
        const int j1 =
          std::min(ny - 1, static_cast<int>(std::floor(std::max({ a.y(), bb.y(), c.y() }))));
        for (int j = j0; j <= j1; ++j)
        {
          for (int i = i0; i <= i1; ++i)
          {
            const Eigen::Vector2d p(i, j);
            if (edgeSign(a, tri[0], bb, tri[1], p) != orientation ||
                edgeSign(bb, tri[1], c, tri[2], p) != orientation ||
                edgeSign(c, tri[2], a, tri[0], p) != orientation)
            {
              continue;
            }
            // Barycentric depth, written from the first corner so that a triangle of constant
            // depth gives exactly that depth (a face through voxel centres stays on them).
            const double wb =
              ((c.x() - p.x()) * (a.y() - p.y()) - (c.y() - p.y()) * (a.x() - p.x())) / area;
            const double wc =
              ((a.x() - p.x()) * (bb.y() - p.y()) - (a.y() - p.y()) * (bb.x() - p.x())) / area;
            const double depth = a3.z() + wb * (b3.z() - a3.z()) + wc * (c3.z() - a3.z());
            out.push_back({ i + static_cast<long long>(nx) * j, depth, -orientation });
          }
        }
      }
    });
  std::vector<Crossing> crossings;
  for (auto& v : local)
  {
    crossings.insert(crossings.end(), v.begin(), v.end());
  }
  std::sort(crossings.begin(), crossings.end());
  std::vector<std::size_t> starts;
  for (std::size_t c = 0; c < crossings.size(); ++c)
  {
    if (c == 0 || crossings[c].column != crossings[c - 1].column)
    {
      starts.push_back(c);
    }
  }
  starts.push_back(crossings.size());
  vtkSMPTools::For(0,
    static_cast<vtkIdType>(starts.size() - 1),
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType g = b; g < e; ++g)
      {
        const std::size_t first = starts[static_cast<std::size_t>(g)];
        const std::size_t last = starts[static_cast<std::size_t>(g) + 1];
        const std::size_t column = static_cast<std::size_t>(crossings[first].column);
        int winding = 0;
        for (std::size_t c = first; c + 1 < last; ++c)
        {
          winding += crossings[c].sign;
          if (winding == 0)
          {
            continue;
          }
          // Centres in [depth_c, depth_c+1).
          const int k0 = std::max(0, static_cast<int>(std::ceil(crossings[c].depth)));
          const double top = crossings[c + 1].depth;
          int k1 = std::min(nz - 1, static_cast<int>(std::floor(top)));
          if (k1 >= 0 && k1 == top)
          {
            --k1;
          }
          if (k0 <= k1)
          {
            span(column, k0, k1);
          }
        }
      }
    });
}

BinaryVolume voxelizeMesh(const TriangleMesh& mesh, const ImageGeometry& grid)
{
  if (grid.voxelCount() == 0)
  {
    throw std::invalid_argument("voxelizeMesh: the grid has no voxels.");
  }
  BinaryVolume mask(grid, 0);
  const std::size_t slice =
    static_cast<std::size_t>(grid.size[0]) * static_cast<std::size_t>(grid.size[1]);
  forEachInsideSpan(mesh,
    grid,
    [&](std::size_t column, int k0, int k1)
    {
      for (int k = k0; k <= k1; ++k)
      {
        mask.data[column + slice * static_cast<std::size_t>(k)] = 1;
      }
    });
  return mask;
}

ImageVolume<float> squaredDistanceTransform(const BinaryVolume& mask)
{
  const ImageGeometry& g = mask.geometry;
  const int n[3] = { g.size[0], g.size[1], g.size[2] };
  const std::size_t stride[3] = { 1,
    static_cast<std::size_t>(n[0]),
    static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(n[1]) };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> work(mask.data.size());
  for (std::size_t i = 0; i < work.size(); ++i)
  {
    work[i] = mask.data[i] ? 0.0 : inf;
  }
  for (int axis = 0; axis < 3; ++axis)
  {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const double w2 = g.spacing[axis] * g.spacing[axis];
    const long long lines = static_cast<long long>(n[a1]) * n[a2];
    vtkSMPTools::For(0,
      static_cast<vtkIdType>(lines),
      [&](vtkIdType b, vtkIdType e)
      {
        std::vector<double> f(static_cast<std::size_t>(n[axis])), d(f.size()), z;
        std::vector<int> v;
        for (vtkIdType l = b; l < e; ++l)
        {
          const std::size_t base = static_cast<std::size_t>(l % n[a1]) * stride[a1] +
                                   static_cast<std::size_t>(l / n[a1]) * stride[a2];
          for (int q = 0; q < n[axis]; ++q)
          {
            f[static_cast<std::size_t>(q)] =
              work[base + static_cast<std::size_t>(q) * stride[axis]];
          }
          distanceTransform1D(f.data(), d.data(), n[axis], w2, v, z);
          for (int q = 0; q < n[axis]; ++q)
          {
            work[base + static_cast<std::size_t>(q) * stride[axis]] =
              d[static_cast<std::size_t>(q)];
          }
        }
      });
  }
  ImageVolume<float> out(g);
  for (std::size_t i = 0; i < work.size(); ++i)
  {
    out.data[i] = static_cast<float>(work[i]);
  }
  return out;
}

TriangleMesh closeGaps(const TriangleMesh& mesh, const GapClosingOptions& o)
{
  const double r = o.radius;
  const double h = o.spacing > 0 ? o.spacing : r / 3;
  if (!(std::isfinite(r) && r > 0) || !(std::isfinite(h) && h > 0) ||
      !(std::isfinite(o.offset) && o.offset >= 0))
  {
    throw std::invalid_argument("closeGaps: the radius and the grid spacing must be positive and "
                                "finite and the offset not negative (radius " +
                                std::to_string(r) + " mm, spacing " + std::to_string(h) +
                                " mm, offset " + std::to_string(o.offset) + " mm).");
  }
  Box3 bounds;
  for (const auto& p : mesh.points)
  {
    bounds.extend(p);
  }
  if (!bounds.valid())
  {
    throw std::invalid_argument("closeGaps: the mesh has no points.");
  }
  // Room for the dilation, and two grid steps beyond it for the contouring.
  const Box3 box = bounds.padded(r + o.offset + 4 * h);
  ImageGeometry grid;
  double voxels = 1;
  for (int d = 0; d < 3; ++d)
  {
    grid.size[d] = static_cast<int>(std::ceil((box.hi[d] - box.lo[d]) / h)) + 1;
    voxels *= grid.size[d];
  }
  if (voxels > 2e8)
  {
    throw std::invalid_argument("closeGaps: a grid of " + std::to_string(h) + " mm over the mesh " +
                                "would take " + std::to_string(voxels) + " voxels (at most 2e8); " +
                                "use a coarser spacing.");
  }
  grid.spacing = Eigen::Vector3d::Constant(h);
  grid.origin = box.lo;
  reportProgress(o.progress, 0.0, "voxelising");
  const BinaryVolume solid = voxelizeMesh(mesh, grid);
  reportProgress(o.progress, 0.2, "dilating");
  const ImageVolume<float> toSolid = squaredDistanceTransform(solid);
  BinaryVolume outside(grid, 0);
  // Dilated by the radius and the offset, eroded by the radius only: what stays outside is a union
  // of balls of the radius, so every gap left is at least twice the radius wide.
  const double dilation = r + o.offset;
  const float d2 = static_cast<float>(dilation * dilation);
  for (std::size_t i = 0; i < outside.data.size(); ++i)
  {
    outside.data[i] = toSolid.data[i] > d2 ? 1 : 0;
  }
  reportProgress(o.progress, 0.45, "eroding");
  const ImageVolume<float> toOutside = squaredDistanceTransform(outside);
  // Negative inside the closing: farther than r from everything the dilation leaves out.
  ImageVolume<float> field(grid);
  for (std::size_t i = 0; i < field.data.size(); ++i)
  {
    field.data[i] = static_cast<float>(r - std::sqrt(static_cast<double>(toOutside.data[i])));
  }
  auto value = [&](const Eigen::Vector3d& x)
  {
    const Eigen::Vector3d u = (x - grid.origin) / h;
    int i0[3];
    double w[3];
    for (int d = 0; d < 3; ++d)
    {
      const double c = std::clamp(u[d], 0.0, grid.size[d] - 1.0);
      i0[d] = std::min(grid.size[d] - 2, static_cast<int>(std::floor(c)));
      w[d] = c - i0[d];
    }
    double s = 0;
    for (int c = 0; c < 8; ++c)
    {
      const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
      s += (di ? w[0] : 1 - w[0]) * (dj ? w[1] : 1 - w[1]) * (dk ? w[2] : 1 - w[2]) *
           field.at(i0[0] + di, i0[1] + dj, i0[2] + dk);
    }
    return s;
  };
  reportProgress(o.progress, 0.7, "contouring");
  ImplicitMeshOptions mo;
  mo.spacing = h;
  mo.projectionSteps = 0;
  // The mesher pads its box by two steps: this box puts its grid on the voxel centres.
  Box3 inner;
  inner.extend(grid.origin + Eigen::Vector3d::Constant(2 * h));
  inner.extend(
    grid.origin + h * Eigen::Vector3d(grid.size[0] - 3, grid.size[1] - 3, grid.size[2] - 3));
  TriangleMesh closed = meshImplicitFunction(value, inner, mo);
  reportProgress(o.progress, 1.0, "done");
  return closed;
}

} // namespace gravida
