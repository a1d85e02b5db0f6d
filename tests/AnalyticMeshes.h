// Closed, outward-oriented meshes of shapes whose geometry is known in closed form, for the tests
// and benchmarks: boxes, spheres (icosahedral and latitude-longitude), a torus, an L-shaped prism,
// and two overlapping spheres (a non-convex solid with a sharp concave crease).
#pragma once

#include "ImplicitSurfaceMesher.h"
#include "TriangleMesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

namespace gravida
{
namespace testing
{

/// 8 corners, 12 triangles.
inline TriangleMesh box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi)
{
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
  {
    m.points.emplace_back(
      (i & 1) ? hi[0] : lo[0], ((i >> 1) & 1) ? hi[1] : lo[1], ((i >> 2) & 1) ? hi[2] : lo[2]);
  }
  const int quads[6][4] = {
    { 0, 2, 3, 1 }, { 4, 5, 7, 6 }, { 0, 1, 5, 4 }, { 2, 6, 7, 3 }, { 0, 4, 6, 2 }, { 1, 3, 7, 5 }
  };
  for (const auto& q : quads)
  {
    m.triangles.push_back({ { q[0], q[1], q[2] } });
    m.triangles.push_back({ { q[0], q[2], q[3] } });
  }
  return m;
}

/// An icosahedron subdivided `level` times, vertices on the sphere: 20 * 4^level triangles.
inline TriangleMesh icosphere(double radius, int level)
{
  const double g = (1 + std::sqrt(5.0)) / 2;
  TriangleMesh m;
  m.points = { { -1, g, 0 },
    { 1, g, 0 },
    { -1, -g, 0 },
    { 1, -g, 0 },
    { 0, -1, g },
    { 0, 1, g },
    { 0, -1, -g },
    { 0, 1, -g },
    { g, 0, -1 },
    { g, 0, 1 },
    { -g, 0, -1 },
    { -g, 0, 1 } };
  m.triangles = { { { 0, 11, 5 } },
    { { 0, 5, 1 } },
    { { 0, 1, 7 } },
    { { 0, 7, 10 } },
    { { 0, 10, 11 } },
    { { 1, 5, 9 } },
    { { 5, 11, 4 } },
    { { 11, 10, 2 } },
    { { 10, 7, 6 } },
    { { 7, 1, 8 } },
    { { 3, 9, 4 } },
    { { 3, 4, 2 } },
    { { 3, 2, 6 } },
    { { 3, 6, 8 } },
    { { 3, 8, 9 } },
    { { 4, 9, 5 } },
    { { 2, 4, 11 } },
    { { 6, 2, 10 } },
    { { 8, 6, 7 } },
    { { 9, 8, 1 } } };
  for (auto& p : m.points)
  {
    p = radius * p.normalized();
  }
  for (int l = 0; l < level; ++l)
  {
    std::map<std::pair<int, int>, int> middle;
    auto mid = [&](int a, int b)
    {
      const auto key = std::minmax(a, b);
      auto it = middle.find(key);
      if (it != middle.end())
      {
        return it->second;
      }
      m.points.push_back(radius * (m.points[a] + m.points[b]).normalized());
      return middle[key] = static_cast<int>(m.points.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& t : m.triangles)
    {
      const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      next.push_back({ { t[0], ab, ca } });
      next.push_back({ { t[1], bc, ab } });
      next.push_back({ { t[2], ca, bc } });
      next.push_back({ { ab, bc, ca } });
    }
    m.triangles.swap(next);
  }
  return m;
}

/// An icosphere of radius r centred at c.
inline TriangleMesh sphereAt(const Eigen::Vector3d& c, double r, int level = 5)
{
  TriangleMesh m = icosphere(r, level);
  for (auto& p : m.points)
  {
    p += c;
  }
  return m;
}

/// Latitude-longitude sphere with a single vertex at each pole (slivers there):
/// 2 * segments * (rings - 1) triangles.
inline TriangleMesh uvSphere(double radius, int rings, int segments)
{
  TriangleMesh m;
  m.points.emplace_back(0, 0, radius);
  for (int i = 1; i < rings; ++i)
  {
    const double phi = M_PI * i / rings;
    for (int j = 0; j < segments; ++j)
    {
      const double theta = 2 * M_PI * j / segments;
      m.points.emplace_back(radius * std::sin(phi) * std::cos(theta),
        radius * std::sin(phi) * std::sin(theta),
        radius * std::cos(phi));
    }
  }
  m.points.emplace_back(0, 0, -radius);
  const int south = static_cast<int>(m.points.size()) - 1;
  auto at = [&](int ring, int j) { return 1 + (ring - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j)
  {
    m.triangles.push_back({ { 0, at(1, j), at(1, j + 1) } });
    m.triangles.push_back({ { south, at(rings - 1, j + 1), at(rings - 1, j) } });
    for (int i = 1; i + 1 < rings; ++i)
    {
      m.triangles.push_back({ { at(i, j), at(i + 1, j), at(i + 1, j + 1) } });
      m.triangles.push_back({ { at(i, j), at(i + 1, j + 1), at(i, j + 1) } });
    }
  }
  return m;
}

/// Torus about the z axis: tube centre radius R, tube radius r; 2 * nu * nv triangles.
inline TriangleMesh torus(double R, double r, int nu, int nv)
{
  TriangleMesh m;
  for (int i = 0; i < nu; ++i)
  {
    const double u = 2 * M_PI * i / nu;
    for (int j = 0; j < nv; ++j)
    {
      const double v = 2 * M_PI * j / nv;
      m.points.emplace_back(
        (R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    }
  }
  auto at = [&](int i, int j) { return (i % nu) * nv + (j % nv); };
  for (int i = 0; i < nu; ++i)
  {
    for (int j = 0; j < nv; ++j)
    {
      m.triangles.push_back({ { at(i, j), at(i + 1, j), at(i + 1, j + 1) } });
      m.triangles.push_back({ { at(i, j), at(i + 1, j + 1), at(i, j + 1) } });
    }
  }
  return m;
}

/// The L-shaped polygon (0,0) (2a,0) (2a,a) (a,a) (a,2a) (0,2a) extruded from z = 0 to z = h:
/// 20 large triangles, one concave edge. Volume 3 a^2 h.
inline TriangleMesh lPrism(double a, double h)
{
  const double xy[6][2] = {
    { 0, 0 }, { 2 * a, 0 }, { 2 * a, a }, { a, a }, { a, 2 * a }, { 0, 2 * a }
  };
  TriangleMesh m;
  for (const double z : { 0.0, h })
  {
    for (const auto& p : xy)
    {
      m.points.emplace_back(p[0], p[1], z);
    }
  }
  for (int k = 1; k + 1 < 6; ++k) // caps: a fan from corner 0 stays inside the L
  {
    m.triangles.push_back({ { 0, k + 1, k } });
    m.triangles.push_back({ { 6, 6 + k, 6 + k + 1 } });
  }
  for (int i = 0; i < 6; ++i)
  {
    const int j = (i + 1) % 6;
    m.triangles.push_back({ { i, j, 6 + j } });
    m.triangles.push_back({ { i, 6 + j, 6 + i } });
  }
  return m;
}

/// Union of two spheres of radius r centred at (+-d, 0, 0) (d < r), meshed at `spacing`.
inline TriangleMesh twoSpheres(double r, double d, double spacing)
{
  auto f = [=](const Eigen::Vector3d& p)
  {
    return std::min((p - Eigen::Vector3d(d, 0, 0)).norm(), (p + Eigen::Vector3d(d, 0, 0)).norm()) -
           r;
  };
  Box3 b;
  b.extend(Eigen::Vector3d(-d - r, -r, -r));
  b.extend(Eigen::Vector3d(d + r, r, r));
  ImplicitMeshOptions o;
  o.spacing = spacing;
  o.lipschitz = 1.0;
  return meshImplicitFunction(f, b.padded(2 * spacing), o);
}

} // namespace testing
} // namespace gravida
