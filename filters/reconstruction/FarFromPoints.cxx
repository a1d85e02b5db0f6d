#include "FarFromPoints.h"

#include "Box3.h"

#include <algorithm>
#include <cmath>

namespace gravida
{

FarFromPoints::FarFromPoints(const std::vector<Eigen::Vector3d>& points, double radius)
  : Radius(radius)
{
  Box3 box;
  for (const auto& p : points)
  {
    box.extend(p);
  }
  if (points.empty() || !(radius > 0))
  {
    return;
  }
  // A quarter of the radius, or coarser so that the grid stays within about 16 million cells
  // (a fine ultrasound grid: h ~ 1 mm over 20 cm), which only makes the test less selective.
  const Eigen::Vector3d extent = box.size().array() + 4.0 * radius;
  Cell = std::max(radius / 4.0, std::cbrt(extent.prod() / 16e6));
  Reach = static_cast<int>(std::ceil(radius / Cell)) + 1;
  Lo = box.lo.array() - (Reach + 1) * Cell;
  for (int d = 0; d < 3; ++d)
  {
    N[d] = static_cast<int>(std::floor((box.hi[d] - Lo[d]) / Cell)) + Reach + 2;
  }
  std::vector<char> occupied(static_cast<std::size_t>(N[0]) * N[1] * N[2], 0);
  for (const auto& p : points)
  {
    int c[3];
    for (int d = 0; d < 3; ++d)
    {
      c[d] = std::clamp(static_cast<int>(std::floor((p[d] - Lo[d]) / Cell)), 0, N[d] - 1);
    }
    occupied[linear(c[0], c[1], c[2])] = 1;
  }
  // Chebyshev dilation by Reach cells, one axis at a time (running counts along each line).
  std::vector<int> run;
  for (int axis = 0; axis < 3; ++axis)
  {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const int len = N[axis];
    run.assign(len + 1, 0);
    for (int u = 0; u < N[a1]; ++u)
      for (int v = 0; v < N[a2]; ++v)
      {
        int c[3];
        c[a1] = u;
        c[a2] = v;
        for (int i = 0; i < len; ++i)
        {
          c[axis] = i;
          run[i + 1] = run[i] + occupied[linear(c[0], c[1], c[2])];
        }
        for (int i = 0; i < len; ++i)
        {
          c[axis] = i;
          const int lo = std::max(0, i - Reach), hi = std::min(len, i + Reach + 1);
          occupied[linear(c[0], c[1], c[2])] = run[hi] - run[lo] > 0 ? 1 : 0;
        }
      }
  }
  Near = std::move(occupied);
}

} // namespace gravida
