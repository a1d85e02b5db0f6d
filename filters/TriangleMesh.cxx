#include "TriangleMesh.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <unordered_map>

namespace gravida
{
namespace
{
struct DisjointSets
{
  std::vector<int> parent;
  explicit DisjointSets(std::size_t n)
    : parent(n)
  {
    std::iota(parent.begin(), parent.end(), 0);
  }
  int find(int x)
  {
    while (parent[x] != x)
    {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

struct DirectedEdge
{
  int lo, hi;   // undirected key
  bool forward; // true when the triangle walks lo -> hi
};
} // namespace

MeshProperties computeMeshProperties(const TriangleMesh& mesh)
{
  MeshProperties p;
  p.points = mesh.points.size();
  p.triangles = mesh.triangles.size();
  if (mesh.points.empty())
  {
    return p;
  }
  p.boundsMin = p.boundsMax = mesh.points.front();
  for (const auto& x : mesh.points)
  {
    p.boundsMin = p.boundsMin.cwiseMin(x);
    p.boundsMax = p.boundsMax.cwiseMax(x);
  }

  std::vector<DirectedEdge> edges;
  edges.reserve(mesh.triangles.size() * 3);
  DisjointSets vertexSets(mesh.points.size());
  std::vector<char> used(mesh.points.size(), 0);
  for (const auto& t : mesh.triangles)
  {
    const Eigen::Vector3d& a = mesh.points[t[0]];
    const Eigen::Vector3d& b = mesh.points[t[1]];
    const Eigen::Vector3d& c = mesh.points[t[2]];
    const Eigen::Vector3d cr = (b - a).cross(c - a);
    const double twiceArea = cr.norm();
    p.area += 0.5 * twiceArea;
    p.signedVolume += a.dot(b.cross(c)) / 6.0;
    if (twiceArea <= 1e-14 || t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
    {
      ++p.degenerateTriangles;
    }
    for (int e = 0; e < 3; ++e)
    {
      const int u = t[e];
      const int v = t[(e + 1) % 3];
      edges.push_back({ std::min(u, v), std::max(u, v), u < v });
      used[u] = 1;
    }
    vertexSets.unite(t[0], t[1]);
    vertexSets.unite(t[1], t[2]);
  }
  std::sort(edges.begin(),
    edges.end(),
    [](const DirectedEdge& x, const DirectedEdge& y)
    { return x.lo != y.lo ? x.lo < y.lo : x.hi < y.hi; });
  for (std::size_t i = 0; i < edges.size();)
  {
    std::size_t j = i;
    int forward = 0;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi)
    {
      forward += edges[j].forward ? 1 : 0;
      ++j;
    }
    const std::size_t count = j - i;
    ++p.edges;
    if (count == 1)
    {
      ++p.boundaryEdges;
    }
    else if (count == 2)
    {
      if (forward != 1)
      {
        ++p.inconsistentEdges;
      }
    }
    else
    {
      ++p.nonManifoldEdges;
    }
    i = j;
  }

  // A vertex is manifold when the edges opposite to it in its triangles (its link) form one
  // connected path or cycle. The links of all vertices in one array (offsets per vertex), and
  // scratch space reused from vertex to vertex: a mesh of a million vertices would otherwise
  // make millions of small allocations.
  std::vector<std::size_t> start(mesh.points.size() + 1, 0);
  for (const auto& t : mesh.triangles)
  {
    for (int e = 0; e < 3; ++e)
    {
      ++start[t[e] + 1];
    }
  }
  for (std::size_t v = 0; v < mesh.points.size(); ++v)
  {
    start[v + 1] += start[v];
  }
  std::vector<std::array<int, 2>> link(start.back());
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (const auto& t : mesh.triangles)
    {
      for (int e = 0; e < 3; ++e)
      {
        link[fill[t[e]]++] = { t[(e + 1) % 3], t[(e + 2) % 3] };
      }
    }
  }
  std::size_t usedVertices = 0;
  std::vector<int> nodes;
  std::vector<int> parent;
  for (std::size_t v = 0; v < mesh.points.size(); ++v)
  {
    if (!used[v])
    {
      continue;
    }
    ++usedVertices;
    nodes.clear();
    for (std::size_t l = start[v]; l < start[v + 1]; ++l)
    {
      nodes.push_back(link[l][0]);
      nodes.push_back(link[l][1]);
    }
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    parent.resize(nodes.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&parent](int x)
    {
      while (parent[x] != x)
      {
        parent[x] = parent[parent[x]];
        x = parent[x];
      }
      return x;
    };
    auto idx = [&](int n)
    { return static_cast<int>(std::lower_bound(nodes.begin(), nodes.end(), n) - nodes.begin()); };
    for (std::size_t l = start[v]; l < start[v + 1]; ++l)
    {
      parent[find(idx(link[l][0]))] = find(idx(link[l][1]));
    }
    int roots = 0;
    for (std::size_t n = 0; n < nodes.size(); ++n)
    {
      roots += find(static_cast<int>(n)) == static_cast<int>(n) ? 1 : 0;
    }
    if (roots > 1)
    {
      ++p.nonManifoldVertices;
    }
  }
  for (std::size_t v = 0; v < mesh.points.size(); ++v)
  {
    if (used[v] && vertexSets.find(static_cast<int>(v)) == static_cast<int>(v))
    {
      ++p.components;
    }
  }
  p.manifold = p.nonManifoldEdges == 0 && p.nonManifoldVertices == 0;
  p.closed = p.manifold && p.boundaryEdges == 0 && !mesh.triangles.empty();
  p.consistentlyOriented = p.inconsistentEdges == 0 && p.nonManifoldEdges == 0;
  p.eulerCharacteristic =
    static_cast<int>(usedVertices) - static_cast<int>(p.edges) + static_cast<int>(p.triangles);
  return p;
}

namespace
{
// The given triangles of `mesh` (in that order) with only the points they use (in the order
// first used).
TriangleMesh triangleSubset(const TriangleMesh& mesh, const std::vector<int>& triangles)
{
  std::vector<int> newIndex(mesh.points.size(), -1);
  TriangleMesh out;
  out.triangles.reserve(triangles.size());
  for (int i : triangles)
  {
    const auto& t = mesh.triangles[i];
    std::array<int, 3> nt;
    for (int k = 0; k < 3; ++k)
    {
      if (newIndex[t[k]] < 0)
      {
        newIndex[t[k]] = static_cast<int>(out.points.size());
        out.points.push_back(mesh.points[t[k]]);
      }
      nt[k] = newIndex[t[k]];
    }
    out.triangles.push_back(nt);
  }
  return out;
}

// Keeps the components (through shared vertices) for which keep(root, signed enclosed volume,
// largest |volume| of all components) holds, the root being any vertex of the component in
// `sets`; returns how many were removed. Unused points are dropped.
template<typename Keep>
std::size_t filterComponents(TriangleMesh& mesh, Keep keep)
{
  DisjointSets sets(mesh.points.size());
  for (const auto& t : mesh.triangles)
  {
    sets.unite(t[0], t[1]);
    sets.unite(t[1], t[2]);
  }
  std::vector<double> volume(mesh.points.size(), 0.0);
  for (const auto& t : mesh.triangles)
  {
    volume[sets.find(t[0])] +=
      mesh.points[t[0]].dot(mesh.points[t[1]].cross(mesh.points[t[2]])) / 6.0;
  }
  double largest = 0;
  for (double v : volume)
  {
    largest = std::max(largest, std::abs(v));
  }
  std::vector<char> keepRoot(mesh.points.size(), 0);
  std::size_t removed = 0;
  std::vector<char> seen(mesh.points.size(), 0);
  for (const auto& t : mesh.triangles)
  {
    const int r = sets.find(t[0]);
    if (!seen[r])
    {
      seen[r] = 1;
      keepRoot[r] = keep(sets, r, volume[r], largest);
      removed += keepRoot[r] ? 0 : 1;
    }
  }
  if (removed == 0)
  {
    return 0;
  }
  std::vector<int> kept;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
  {
    if (keepRoot[sets.find(mesh.triangles[t][0])])
    {
      kept.push_back(static_cast<int>(t));
    }
  }
  mesh = triangleSubset(mesh, kept);
  return removed;
}
} // namespace

std::size_t removeSmallComponents(TriangleMesh& mesh, double minVolume)
{
  return filterComponents(mesh,
    [minVolume](DisjointSets&, int, double v, double) { return std::abs(v) >= minVolume; });
}

std::size_t keepLargestComponent(TriangleMesh& mesh)
{
  bool taken = false;
  return filterComponents(mesh,
    [&taken](DisjointSets&, int, double v, double largest)
    {
      const bool keep = !taken && std::abs(v) == largest;
      taken = taken || keep;
      return keep;
    });
}

std::size_t removeComponentsIf(TriangleMesh& mesh,
  double largestAsked,
  const std::function<bool(const TriangleMesh&, double)>& drop)
{
  // The triangles of each component asked about, gathered in one pass when first needed.
  std::vector<std::vector<int>> trianglesOf;
  std::vector<int> slot;
  return filterComponents(mesh,
    [&](DisjointSets& sets, int root, double v, double)
    {
      if (std::abs(v) >= largestAsked)
      {
        return true;
      }
      if (slot.empty())
      {
        slot.assign(mesh.points.size(), -1);
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        {
          const int r = sets.find(mesh.triangles[t][0]);
          if (slot[r] < 0)
          {
            slot[r] = static_cast<int>(trianglesOf.size());
            trianglesOf.emplace_back();
          }
          trianglesOf[slot[r]].push_back(static_cast<int>(t));
        }
      }
      const TriangleMesh piece = triangleSubset(mesh, trianglesOf[slot[root]]);
      return !drop(piece, v);
    });
}

double signedVolume(const TriangleMesh& mesh)
{
  double volume = 0.0;
  for (const auto& t : mesh.triangles)
  {
    const Eigen::Vector3d& a = mesh.points[t[0]];
    const Eigen::Vector3d& b = mesh.points[t[1]];
    const Eigen::Vector3d& c = mesh.points[t[2]];
    volume += a.dot(b.cross(c)) / 6.0; // as computeMeshProperties sums it
  }
  return volume;
}

void flipOrientation(TriangleMesh& mesh)
{
  for (auto& t : mesh.triangles)
  {
    std::swap(t[1], t[2]);
  }
}

void appendMesh(TriangleMesh& mesh, const TriangleMesh& other)
{
  const int offset = static_cast<int>(mesh.points.size());
  mesh.points.insert(mesh.points.end(), other.points.begin(), other.points.end());
  mesh.triangles.reserve(mesh.triangles.size() + other.triangles.size());
  for (auto t : other.triangles)
  {
    for (int& i : t)
    {
      i += offset;
    }
    mesh.triangles.push_back(t);
  }
}

} // namespace gravida

namespace gravida
{

TriangleMesh tetrahedralBoundary(
  const std::vector<Eigen::Vector3d>& points, const std::vector<std::array<int, 4>>& tetrahedra)
{
  // Every face under its sorted corners; a face seen once is on the boundary.
  struct Face
  {
    std::array<int, 3> key;
    std::array<int, 3> corners; ///< facing away from `opposite`
  };
  std::vector<Face> faces;
  faces.reserve(4 * tetrahedra.size());
  for (const auto& t : tetrahedra)
  {
    for (int f = 0; f < 4; ++f)
    {
      std::array<int, 3> c{ t[(f + 1) % 4], t[(f + 2) % 4], t[(f + 3) % 4] };
      const Eigen::Vector3d& a = points.at(std::size_t(c[0]));
      const Eigen::Vector3d n = (points.at(std::size_t(c[1])) - a).cross(points.at(std::size_t(c[2])) - a);
      if (n.dot(points.at(std::size_t(t[f])) - a) > 0)
      {
        std::swap(c[1], c[2]);
      }
      std::array<int, 3> key = c;
      std::sort(key.begin(), key.end());
      faces.push_back({ key, c });
    }
  }
  std::sort(faces.begin(), faces.end(), [](const Face& x, const Face& y) { return x.key < y.key; });
  TriangleMesh out;
  std::vector<int> index(points.size(), -1);
  for (std::size_t i = 0; i < faces.size();)
  {
    std::size_t j = i + 1;
    while (j < faces.size() && faces[j].key == faces[i].key)
    {
      ++j;
    }
    if (j == i + 1)
    {
      std::array<int, 3> tri;
      for (int k = 0; k < 3; ++k)
      {
        int& v = index[std::size_t(faces[i].corners[k])];
        if (v < 0)
        {
          v = int(out.points.size());
          out.points.push_back(points[std::size_t(faces[i].corners[k])]);
        }
        tri[k] = v;
      }
      out.triangles.push_back(tri);
    }
    i = j;
  }
  return out;
}

bool isWatertight(const TriangleMesh& mesh)
{
  if (mesh.triangles.empty())
  {
    return false;
  }
  // +1 for a -> b with a < b, -1 for the reverse: every edge must sum to zero.
  std::unordered_map<std::uint64_t, int> balance;
  balance.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      const auto a = std::uint32_t(t[std::size_t(k)]), b = std::uint32_t(t[std::size_t((k + 1) % 3)]);
      if (a == b)
      {
        continue;
      }
      const std::uint64_t key = a < b ? (std::uint64_t(a) << 32 | b) : (std::uint64_t(b) << 32 | a);
      balance[key] += a < b ? 1 : -1;
    }
  }
  for (const auto& [edge, sum] : balance)
  {
    (void)edge;
    if (sum != 0)
    {
      return false;
    }
  }
  return true;
}

} // namespace gravida
