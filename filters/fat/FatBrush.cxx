#include "FatBrush.h"

#include "MeshGeometry.h"
#include "PointCloudIndex.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gravida
{
namespace
{
using Vec = Eigen::Vector3d;

double segmentDistance(const Vec& p, const Vec& a, const Vec& b)
{
  const Vec ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}
} // namespace

double wendlandKernel(double r, double h)
{
  if (!(h > 0) || !(r < h))
  {
    return 0.0;
  }
  const double s = std::max(r, 0.0) / h;
  const double u = 1.0 - s;
  return u * u * u * u * (4.0 * s + 1.0);
}

// The push directions' smoothing scale, in mean edge lengths (pushDirection).
constexpr double SmoothingEdges = 1.0;

struct FatSculpture::Impl
{
  TriangleMesh original, sculpted;
  std::vector<Vec> normals0, normals;
  // Vertex -> incident triangles (ascending), compressed rows.
  std::vector<std::size_t> firstTriangle;
  std::vector<std::size_t> incident;
  std::vector<std::uint8_t> noFat;
  std::unique_ptr<PointCloudIndex> index; // over original.points
  double largestLift = 0;                 // max |p - p0| so far
  double meanEdge = 0;

  Vec vertexNormal(std::size_t v) const
  {
    Vec n = Vec::Zero();
    for (std::size_t k = firstTriangle[v]; k < firstTriangle[v + 1]; ++k)
    {
      const auto& t = sculpted.triangles[incident[k]];
      const Vec& a = sculpted.points[std::size_t(t[0])];
      const Vec& b = sculpted.points[std::size_t(t[1])];
      const Vec& c = sculpted.points[std::size_t(t[2])];
      n += (b - a).cross(c - a);
    }
    const double l = n.norm();
    return l > 0 ? Vec(n / l) : n;
  }
  // The vertices of v's triangles, whose normals change when v moves.
  void touch(std::size_t v, std::vector<std::size_t>& dirty) const
  {
    for (std::size_t k = firstTriangle[v]; k < firstTriangle[v + 1]; ++k)
    {
      for (int c = 0; c < 3; ++c)
      {
        dirty.push_back(std::size_t(sculpted.triangles[incident[k]][std::size_t(c)]));
      }
    }
  }
  void refreshNormals(std::vector<std::size_t>& dirty)
  {
    std::sort(dirty.begin(), dirty.end());
    dirty.erase(std::unique(dirty.begin(), dirty.end()), dirty.end());
    for (std::size_t v : dirty)
    {
      normals[v] = vertexNormal(v);
    }
  }
  // The direction vertex v is pushed: the normals around it (current normals, at original
  // positions within two mean edge lengths) weighted by exp(-(r / e)^2), e the mean edge length.
  // A vertex's own normal alone folds isosurface meshes: their vertices can lie a micrometre apart,
  // with normals degrees apart, and lifted by millimetres they pass one another and the skin
  // crosses itself. The weighted normal varies smoothly with position, at the mesh's own scale; on
  // flat skin it is the normal.
  Vec pushDirection(std::size_t v, std::vector<std::pair<std::size_t, double>>& around) const
  {
    const double scale = SmoothingEdges * meanEdge;
    index->withinRadius(original.points[v], 2 * scale, around);
    Vec n = Vec::Zero();
    for (const auto& [j, unused] : around)
    {
      (void)unused;
      const double r = (original.points[j] - original.points[v]).norm() / scale;
      n += std::exp(-r * r) * normals[j];
    }
    const double l = n.norm();
    return l > 0 ? Vec(n / l) : normals[v];
  }
  // Whether triangle t of the sculpted skin has turned over, or on edge: its normal more than 60
  // degrees from the original triangle's (a smooth lift tilts a triangle by the slope of the fat,
  // far less; a triangle of no area at the start has no side to turn and is left alone). Beside a
  // no-fat mark the fat's side is steep by design: there only a turned-over triangle counts.
  bool turnedOver(std::size_t t) const
  {
    const auto& tri = original.triangles[t];
    auto cross = [&](const TriangleMesh& m)
    {
      const Vec& a = m.points[std::size_t(tri[0])];
      return Vec((m.points[std::size_t(tri[1])] - a).cross(m.points[std::size_t(tri[2])] - a));
    };
    const Vec before = cross(original), after = cross(sculpted);
    const bool marked =
      noFat[std::size_t(tri[0])] || noFat[std::size_t(tri[1])] || noFat[std::size_t(tri[2])];
    return before.squaredNorm() > 0 &&
           after.dot(before) <=
             (marked ? 0.0 : 0.5) * std::sqrt(after.squaredNorm() * before.squaredNorm());
  }
  // Slivers: isosurface meshes hold triangles a fraction of a micrometre high. However smooth the
  // push directions, lifted by millimetres the vertices of such a triangle pass one another by
  // more than its height, and it turns over: the skin crosses itself and bounds no volume. After
  // an application, the free vertices of every turned-over triangle take their mean lift (the
  // triangle moves as one, the right way up), pass after pass over the triangles around the
  // vertices changed, until none is turned over (at most 100 passes). On a mesh without slivers
  // nothing turns over and nothing changes.
  void untangle(std::vector<std::size_t> vertices, std::vector<std::size_t>& dirty)
  {
    for (int pass = 0; pass < 100 && !vertices.empty(); ++pass)
    {
      std::vector<std::size_t> triangles, next;
      for (std::size_t v : vertices)
      {
        triangles.insert(triangles.end(),
          incident.begin() + long(firstTriangle[v]),
          incident.begin() + long(firstTriangle[v + 1]));
      }
      std::sort(triangles.begin(), triangles.end());
      triangles.erase(std::unique(triangles.begin(), triangles.end()), triangles.end());
      for (std::size_t t : triangles)
      {
        if (!turnedOver(t))
        {
          continue;
        }
        const auto& tri = original.triangles[t];
        Vec lift = Vec::Zero();
        for (int c : tri)
        {
          lift += (sculpted.points[std::size_t(c)] - original.points[std::size_t(c)]) / 3;
        }
        for (int c : tri)
        {
          const auto v = std::size_t(c);
          if (!noFat[v])
          {
            sculpted.points[v] = original.points[v] + lift;
            next.push_back(v);
            touch(v, dirty);
          }
        }
      }
      std::sort(next.begin(), next.end());
      next.erase(std::unique(next.begin(), next.end()), next.end());
      vertices = std::move(next);
    }
  }
  std::size_t nearestVertex(const Vec& q) const
  {
    std::vector<std::size_t> idx;
    std::vector<double> d2;
    index->nearest(q, 1, idx, d2);
    return idx.front();
  }
};

FatSculpture::FatSculpture(const TriangleMesh& skin)
  : D(std::make_unique<Impl>())
{
  if (skin.points.empty() || skin.triangles.empty())
  {
    throw std::invalid_argument("the skin has no triangles");
  }
  for (const auto& p : skin.points)
  {
    if (!p.allFinite())
    {
      throw std::invalid_argument("the skin has a point that is not finite");
    }
  }
  const std::size_t n = skin.points.size();
  std::vector<std::size_t> count(n + 1, 0);
  for (const auto& t : skin.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      if (t[std::size_t(k)] < 0 || std::size_t(t[std::size_t(k)]) >= n)
      {
        throw std::invalid_argument("the skin has a triangle with a point index out of range (" +
                                    std::to_string(t[std::size_t(k)]) + " of " + std::to_string(n) +
                                    " points)");
      }
      ++count[std::size_t(t[std::size_t(k)]) + 1];
    }
  }
  Impl& d = *D;
  d.original = skin;
  d.sculpted = skin;
  d.firstTriangle.assign(n + 1, 0);
  for (std::size_t v = 0; v < n; ++v)
  {
    d.firstTriangle[v + 1] = d.firstTriangle[v] + count[v + 1];
  }
  d.incident.resize(d.firstTriangle[n]);
  std::vector<std::size_t> fill(d.firstTriangle.begin(), d.firstTriangle.end() - 1);
  double edges = 0;
  for (std::size_t t = 0; t < skin.triangles.size(); ++t)
  {
    const auto& tri = skin.triangles[t];
    for (int k = 0; k < 3; ++k)
    {
      d.incident[fill[std::size_t(tri[std::size_t(k)])]++] = t;
      edges += (skin.points[std::size_t(tri[std::size_t(k)])] -
                skin.points[std::size_t(tri[std::size_t((k + 1) % 3)])])
                 .norm();
    }
  }
  d.meanEdge = edges / double(3 * skin.triangles.size());
  d.normals0 = areaWeightedVertexNormals(skin);
  d.normals = d.normals0;
  d.noFat.assign(n, 0);
  d.index = std::make_unique<PointCloudIndex>(d.original.points);
}

FatSculpture::~FatSculpture() = default;
FatSculpture::FatSculpture(FatSculpture&&) noexcept = default;

std::size_t FatSculpture::apply(const Eigen::Vector3d& q, double radius, double depth)
{
  if (!(radius > 0) || !std::isfinite(radius))
  {
    throw std::invalid_argument(
      "the brush radius must be positive (got " + std::to_string(radius) + " mm)");
  }
  if (!std::isfinite(depth) || !q.allFinite())
  {
    throw std::invalid_argument("the brush's centre and depth must be finite");
  }
  Impl& d = *D;
  const Vec centre = d.sculpted.points[d.nearestVertex(q)];
  // A point lies at most largestLift from its original place: search the original points.
  std::vector<std::pair<std::size_t, double>> found;
  d.index->withinRadius(centre, radius + d.largestLift, found);
  std::sort(found.begin(), found.end());
  // Every new position from the state before this application, then written.
  std::vector<std::pair<std::size_t, Vec>> moves;
  moves.reserve(found.size());
  std::vector<std::pair<std::size_t, double>> around;
  for (const auto& [i, unused] : found)
  {
    (void)unused;
    if (d.noFat[i])
    {
      continue;
    }
    const Vec& p = d.sculpted.points[i];
    const double w = wendlandKernel((p - centre).norm(), radius);
    if (w <= 0)
    {
      continue;
    }
    Vec next = p + depth * w * d.pushDirection(i, around);
    const Vec& p0 = d.original.points[i];
    if ((next - p0).dot(d.normals0[i]) <= 0)
    {
      next = p0; // never below the original skin
    }
    if (next != p)
    {
      moves.emplace_back(i, next);
    }
  }
  for (const auto& [i, next] : moves)
  {
    d.sculpted.points[i] = next;
    d.largestLift = std::max(d.largestLift, (next - d.original.points[i]).norm());
  }
  // Slivers untangled, then the normals anew where a triangle of a moved vertex changed.
  std::vector<std::size_t> dirty, moved;
  for (const auto& move : moves)
  {
    d.touch(move.first, dirty);
    moved.push_back(move.first);
  }
  d.untangle(std::move(moved), dirty);
  d.refreshNormals(dirty);
  return moves.size();
}

std::size_t FatSculpture::apply(const FatStroke& stroke)
{
  std::size_t moved = 0;
  for (const auto& q : stroke.points)
  {
    moved += apply(q, stroke.radius, stroke.depth);
  }
  return moved;
}

std::size_t FatSculpture::markNoFat(const std::vector<Eigen::Vector3d>& points,
  const std::vector<std::vector<Eigen::Vector3d>>& lines,
  double reach)
{
  Impl& d = *D;
  if (!(reach >= 0) || !std::isfinite(reach))
  {
    throw std::invalid_argument(
      "the no-fat lines' reach must be 0 or more (got " + std::to_string(reach) + " mm)");
  }
  const double r = reach > 0 ? reach : 0.5 * d.meanEdge;
  std::vector<std::size_t> marked;
  for (const auto& p : points)
  {
    if (!p.allFinite())
    {
      throw std::invalid_argument("a no-fat point is not finite");
    }
    marked.push_back(d.nearestVertex(p));
  }
  std::vector<std::pair<std::size_t, double>> found;
  for (const auto& line : lines)
  {
    for (std::size_t s = 0; s < line.size(); ++s)
    {
      if (!line[s].allFinite())
      {
        throw std::invalid_argument("a no-fat line has a point that is not finite");
      }
      const Vec& a = line[s];
      const Vec& b = s + 1 < line.size() ? line[s + 1] : line[s];
      // Every original point within r of the segment lies within r + |ab| / 2 of its middle.
      d.index->withinRadius(0.5 * (a + b), r + 0.5 * (b - a).norm(), found);
      for (const auto& [i, unused] : found)
      {
        (void)unused;
        if (segmentDistance(d.original.points[i], a, b) <= r)
        {
          marked.push_back(i);
        }
      }
      // A line's ends, and a line of one point, mark at least the nearest vertex.
      if (s == 0 || s + 1 == line.size())
      {
        marked.push_back(d.nearestVertex(a));
      }
    }
  }
  std::sort(marked.begin(), marked.end());
  marked.erase(std::unique(marked.begin(), marked.end()), marked.end());
  std::vector<std::size_t> dirty;
  for (std::size_t i : marked)
  {
    d.noFat[i] = 1;
    if (d.sculpted.points[i] != d.original.points[i])
    {
      d.sculpted.points[i] = d.original.points[i];
      d.touch(i, dirty);
    }
  }
  d.refreshNormals(dirty);
  return std::size_t(std::count(d.noFat.begin(), d.noFat.end(), std::uint8_t(1)));
}

const std::vector<std::uint8_t>& FatSculpture::noFat() const
{
  return D->noFat;
}

const TriangleMesh& FatSculpture::sculpted() const
{
  return D->sculpted;
}

const TriangleMesh& FatSculpture::original() const
{
  return D->original;
}

std::vector<double> FatSculpture::thickness() const
{
  const Impl& d = *D;
  std::vector<double> t(d.original.points.size());
  for (std::size_t i = 0; i < t.size(); ++i)
  {
    t[i] = (d.sculpted.points[i] - d.original.points[i]).dot(d.normals0[i]);
  }
  return t;
}

const std::vector<Eigen::Vector3d>& FatSculpture::normals() const
{
  return D->normals;
}

double FatSculpture::meanEdgeLength() const
{
  return D->meanEdge;
}

double FatSculpture::distanceToSkin(const Eigen::Vector3d& q) const
{
  return (D->original.points[D->nearestVertex(q)] - q).norm();
}

} // namespace gravida
