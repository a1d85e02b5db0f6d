// Skins for the fat-layer tests: a triangulated square of flat skin.
#pragma once

#include "TriangleMesh.h"

#include <cmath>

namespace gravida
{
namespace testing
{

/// A square of flat skin in the plane z = 0, side 2 * half mm, vertices every `step` mm, the
/// triangles' normals +z.
inline TriangleMesh flatSkin(double half, double step)
{
  TriangleMesh m;
  const int n = int(std::lround(2 * half / step));
  for (int j = 0; j <= n; ++j)
  {
    for (int i = 0; i <= n; ++i)
    {
      m.points.emplace_back(-half + i * step, -half + j * step, 0.0);
    }
  }
  auto at = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
  {
    for (int i = 0; i < n; ++i)
    {
      m.triangles.push_back({ at(i, j), at(i + 1, j), at(i + 1, j + 1) });
      m.triangles.push_back({ at(i, j), at(i + 1, j + 1), at(i, j + 1) });
    }
  }
  return m;
}

} // namespace testing
} // namespace gravida
