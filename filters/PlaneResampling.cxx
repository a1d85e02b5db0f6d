#include "PlaneResampling.h"

#include <algorithm>
#include <cmath>

namespace gravida
{
namespace
{
// Walks the pixel centres in continuous index space: ijk = start + i a + j b.
template<typename Sample>
void walk(const ImageGeometry& g, const PlaneGrid& grid, Sample&& sample)
{
  const Eigen::Matrix3d toIndex = g.indexToWorldMatrix().inverse();
  const Eigen::Vector3d start = toIndex * (grid.origin - g.origin);
  const Eigen::Vector3d a = toIndex * (grid.du * grid.u), b = toIndex * (grid.dv * grid.v);
  for (int j = 0; j < grid.nv; ++j)
  {
    const Eigen::Vector3d row = start + double(j) * b;
    for (int i = 0; i < grid.nu; ++i)
    {
      sample(std::size_t(i) + std::size_t(grid.nu) * std::size_t(j), row + double(i) * a);
    }
  }
}

// Nearest voxel of a continuous index, or false outside the grid.
inline bool nearestVoxel(const ImageGeometry& g, const Eigen::Vector3d& x, std::size_t& index)
{
  int q[3];
  for (int k = 0; k < 3; ++k)
  {
    const double r = std::floor(x[k] + 0.5);
    if (!(r >= 0 && r < g.size[std::size_t(k)]))
    {
      return false;
    }
    q[k] = int(r);
  }
  index = g.linearIndex(q[0], q[1], q[2]);
  return true;
}

template<typename T>
void resampleNearest(const ImageVolume<T>& image, const PlaneGrid& grid, std::vector<T>& out)
{
  const ImageGeometry& g = image.geometry;
  walk(g,
    grid,
    [&](std::size_t pixel, const Eigen::Vector3d& x)
    {
      std::size_t v;
      if (nearestVoxel(g, x, v))
      {
        out[pixel] = image.data[v];
      }
    });
}
} // namespace

void resamplePlane(const LabelMap& image,
  const PlaneGrid& grid,
  std::vector<LabelValue>& out,
  LabelValue outside)
{
  out.assign(grid.pixelCount(), outside);
  resampleNearest(image, grid, out);
}

void resamplePlane(const IntensityImage& image,
  const PlaneGrid& grid,
  Interpolation interpolation,
  std::vector<float>& out,
  float outside)
{
  out.assign(grid.pixelCount(), outside);
  const ImageGeometry& g = image.geometry;
  if (interpolation == Interpolation::Nearest)
  {
    resampleNearest(image, grid, out);
    return;
  }
  walk(g,
    grid,
    [&](std::size_t pixel, const Eigen::Vector3d& x)
    {
      // Inside the nearest-voxel footprint; the corners are clamped to the grid there.
      int lo[3];
      double f[3];
      for (int k = 0; k < 3; ++k)
      {
        const int n = g.size[std::size_t(k)];
        if (!(x[k] >= -0.5 && x[k] < n - 0.5))
        {
          return;
        }
        const double c = std::clamp(x[k], 0.0, double(n - 1));
        lo[k] = std::min(int(std::floor(c)), std::max(0, n - 2));
        f[k] = n > 1 ? c - lo[k] : 0.0;
      }
      const int nx = g.size[0], ny = g.size[1];
      const int hx = std::min(lo[0] + 1, nx - 1), hy = std::min(lo[1] + 1, ny - 1),
                hz = std::min(lo[2] + 1, g.size[2] - 1);
      auto at = [&](int i, int j, int k) { return double(image.data[g.linearIndex(i, j, k)]); };
      const double c00 = at(lo[0], lo[1], lo[2]) * (1 - f[0]) + at(hx, lo[1], lo[2]) * f[0];
      const double c10 = at(lo[0], hy, lo[2]) * (1 - f[0]) + at(hx, hy, lo[2]) * f[0];
      const double c01 = at(lo[0], lo[1], hz) * (1 - f[0]) + at(hx, lo[1], hz) * f[0];
      const double c11 = at(lo[0], hy, hz) * (1 - f[0]) + at(hx, hy, hz) * f[0];
      const double c0 = c00 * (1 - f[1]) + c10 * f[1], c1 = c01 * (1 - f[1]) + c11 * f[1];
      out[pixel] = float(c0 * (1 - f[2]) + c1 * f[2]);
    });
}

LabelMap resampleOnto(const LabelMap& labels, const ImageGeometry& onto)
{
  LabelMap out(onto, 0);
  PlaneGrid plane;
  plane.u = onto.direction.col(0);
  plane.v = onto.direction.col(1);
  plane.du = onto.spacing[0];
  plane.dv = onto.spacing[1];
  plane.nu = onto.size[0];
  plane.nv = onto.size[1];
  std::vector<LabelValue> slice;
  for (int k = 0; k < onto.size[2]; ++k)
  {
    plane.origin = onto.indexToWorld(Eigen::Vector3d(0, 0, k));
    resamplePlane(labels, plane, slice);
    std::copy(slice.begin(), slice.end(), out.data.begin() + static_cast<std::ptrdiff_t>(k) * static_cast<std::ptrdiff_t>(slice.size()));
  }
  return out;
}

} // namespace gravida
