#include "MeshGeometry.h"

#include <Eigen/Geometry>

#include <cmath>

namespace gravida
{

Box3 meshBounds(const TriangleMesh& mesh)
{
  Box3 b;
  for (const auto& p : mesh.points)
  {
    b.extend(p);
  }
  return b;
}

std::vector<Eigen::Vector3d> areaWeightedVertexNormals(const TriangleMesh& m)
{
  using Vec = Eigen::Vector3d;
  std::vector<Vec> n(m.points.size(), Vec::Zero());
  for (const auto& t : m.triangles)
  {
    const Vec a = m.points[std::size_t(t[0])], b = m.points[std::size_t(t[1])],
              c = m.points[std::size_t(t[2])];
    const Vec w = (b - a).cross(c - a);
    for (int k = 0; k < 3; ++k)
    {
      n[std::size_t(t[std::size_t(k)])] += w;
    }
  }
  for (auto& v : n)
  {
    const double l = v.norm();
    if (l > 0)
    {
      v /= l;
    }
  }
  return n;
}

TriangleMesh outerUterineSurface(const std::vector<NamedMesh>& ufu, std::string* name)
{
  TriangleMesh best;
  double volume = -1;
  for (const auto& m : ufu)
  {
    TriangleMesh piece = m.mesh;
    keepLargestComponent(piece);
    const double v = std::abs(signedVolume(piece));
    if (v > volume)
    {
      volume = v;
      best = std::move(piece);
      if (name)
      {
        *name = m.name;
      }
    }
  }
  return best;
}

} // namespace gravida
