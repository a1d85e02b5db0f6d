#include "PartitionMesher.h"

#include <vtkSMPTools.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

namespace gravida
{
namespace
{
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0)
{
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A mesh vertex: 8 x (index of a grid node) + a code. Codes 1, 2 and 4 are the crossings on the
// node's edges along x, y and z; codes 0, 3, 5, 6 and 7 the extra vertices (apexes, centroids) of
// the cell whose lowest node it is.
using Key = std::uint64_t;
using Triangle = std::array<Key, 3>;
constexpr std::uint16_t NoRegion = std::numeric_limits<std::uint16_t>::max();

// Insertion sort of a few keys (std::sort on a small array upsets GCC's bounds analysis).
void sortKeys(Key* keys, int n)
{
  for (int i = 1; i < n; ++i)
  {
    const Key k = keys[i];
    int j = i;
    for (; j > 0 && keys[j - 1] > k; --j)
    {
      keys[j] = keys[j - 1];
    }
    keys[j] = k;
  }
}

// Pieces of a cell's corners (union-find over its 8 corners).
struct CornerPieces
{
  int piece[8] = { 0, 1, 2, 3, 4, 5, 6, 7 };
  int find(int c)
  {
    while (piece[c] != c)
    {
      c = piece[c] = piece[piece[c]];
    }
    return c;
  }
  void join(int a, int b) { piece[find(a)] = find(b); }
};

// The loops of crossings of one region in one cell (at most 12 crossings).
struct CellLoops
{
  std::uint16_t region = 0;
  Key keys[12];
  int start[13];
  int count = 0, loops = 0;
  bool pure = true; ///< every loop runs between the region and one other region all along
  /// Per loop: the cell's corners inside the region that the loop's crossings cut off (bit c for
  /// corner c), and whether the loop alone bounds its piece of the region's part of the cell's
  /// faces (a disk; not where the piece is an annulus, bounded by several loops).
  std::uint8_t corners[12];
  bool disk[12];
  /// Per loop: whether it runs between the region and one other all along, and that other (or
  /// NoRegion).
  bool pureLoop[12];
  std::uint16_t partner[12];
  /// Per loop: the cell's edges its crossings lie on (bit e for edge e).
  std::uint16_t edges[12];
  /// The corners inside the region, and the faces (bit f) where its two diagonal corners are
  /// joined through the face.
  std::uint8_t inside = 0, joinedFaces = 0;
};

struct RegionTriangles
{
  std::vector<Triangle> triangles;
  std::vector<std::pair<Key, Eigen::Vector3d>> apexes; ///< the extra vertices: apexes and centroids
};

// Corners of a cell: bit 0 is +x, bit 1 +y, bit 2 +z. The cell's twelve edges, and its six
// faces with their corners counter-clockwise seen from outside the cell.
int offset(int corner, int axis)
{
  return (corner >> axis) & 1;
}

struct CellTables
{
  int edgeOf[8][8];
  int edges[12][2];
  int faces[6][4];
  CellTables()
  {
    for (auto& row : edgeOf)
    {
      std::fill(row, row + 8, -1);
    }
    int e = 0;
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 8; ++c)
      {
        if (!offset(c, a))
        {
          edges[e][0] = c;
          edges[e][1] = c | (1 << a);
          edgeOf[c][c | (1 << a)] = edgeOf[c | (1 << a)][c] = e++;
        }
      }
    int f = 0;
    for (int a = 0; a < 3; ++a)
      for (int side = 0; side < 2; ++side, ++f)
      {
        const int u = (a + 1) % 3, v = (a + 2) % 3;
        const int order[4][2] = { { 0, 0 }, { 1, 0 }, { 1, 1 }, { 0, 1 } }; // about +e_a
        for (int k = 0; k < 4; ++k)
        {
          const int q = side ? k : 3 - k;
          faces[f][k] = (side << a) | (order[q][0] << u) | (order[q][1] << v);
        }
      }
  }
};
const CellTables Cell;

class Grid
{
public:
  Grid(const Box3& box, const PartitionMeshOptions& o)
    : H(o.spacing)
    , B(std::max(2, o.blockSize))
    , Clamp(o.clamp > 0 ? o.clamp : 10.0 * o.spacing)
    , Eps(1e-6 * o.spacing)
    , Options(o)
  {
    // Nodes at integer multiples of the spacing, so that grids of one spacing always align.
    for (int d = 0; d < 3; ++d)
    {
      const double lo = std::floor(box.lo[d] / H) - 1;
      const double hi = std::ceil(box.hi[d] / H) + 1;
      First[d] = static_cast<std::int64_t>(lo);
      N[d] = static_cast<int>(hi - lo) + 1;
      NB[d] = (N[d] + B - 1) / B;
    }
    if (static_cast<double>(N[0]) * N[1] * N[2] > 2e9)
    {
      throw std::invalid_argument("the partition grid would have more than 2e9 nodes: "
                                  "choose a coarser resolution");
    }
  }

  Eigen::Vector3d position(double i, double j, double k) const
  {
    return H * Eigen::Vector3d(First[0] + i, First[1] + j, First[2] + k);
  }
  std::size_t blockIndex(int ib, int jb, int kb) const
  {
    return ib + static_cast<std::size_t>(NB[0]) * (jb + static_cast<std::size_t>(NB[1]) * kb);
  }
  std::uint64_t nodeIndex(int i, int j, int k) const
  {
    return i + static_cast<std::uint64_t>(N[0]) * (j + static_cast<std::uint64_t>(N[1]) * k);
  }

  void evaluate(PartitionMeshReport& report)
  {
    const std::size_t blocks = static_cast<std::size_t>(NB[0]) * NB[1] * NB[2];
    Slot.assign(blocks, -1);
    Centre.assign(blocks, Packed{});
    const double halfDiagonal = 0.5 * std::sqrt(3.0) * B * H;
    std::vector<char> band(blocks, 0);
    vtkSMPTools::For(0,
      NB[2],
      [&](int kb0, int kb1)
      {
        for (int kb = kb0; kb < kb1; ++kb)
          for (int jb = 0; jb < NB[1]; ++jb)
            for (int ib = 0; ib < NB[0]; ++ib)
            {
              const std::size_t b = blockIndex(ib, jb, kb);
              const Eigen::Vector3d c = blockCentre(ib, jb, kb);
              band[b] = Options.blockMayHoldSurface(c, halfDiagonal + H) ? 1 : 0;
              if (!band[b])
              {
                Centre[b] = pack(Options.evaluatePoint(c));
              }
            }
      });
    std::vector<std::size_t> banded;
    for (std::size_t b = 0; b < blocks; ++b)
    {
      if (band[b])
      {
        Slot[b] = static_cast<std::int32_t>(banded.size());
        banded.push_back(b);
      }
    }
    const std::size_t perBlock = static_cast<std::size_t>(B) * B * B;
    Nodes.assign(banded.size() * perBlock, Packed{});
    vtkSMPTools::For(0,
      static_cast<vtkIdType>(banded.size()),
      [&](vtkIdType s0, vtkIdType s1)
      {
        std::vector<Eigen::Vector3d> points;
        std::vector<PartitionNode> values;
        for (vtkIdType s = s0; s < s1; ++s)
        {
          const std::size_t b = banded[s];
          const int ib = static_cast<int>(b % NB[0]);
          const int jb = static_cast<int>((b / NB[0]) % NB[1]);
          const int kb = static_cast<int>(b / (static_cast<std::size_t>(NB[0]) * NB[1]));
          points.clear();
          for (int k = 0; k < B; ++k)
            for (int j = 0; j < B; ++j)
              for (int i = 0; i < B; ++i)
              {
                points.push_back(position(ib * B + i, jb * B + j, kb * B + k));
              }
          values.assign(points.size(), PartitionNode{});
          Options.evaluateBlock(points, values);
          for (std::size_t v = 0; v < perBlock; ++v)
          {
            Nodes[s * perBlock + v] = pack(values[v]);
          }
        }
      });
    report.blocks = blocks;
    report.evaluatedBlocks = banded.size();
    report.evaluatedNodes = banded.size() * perBlock;
  }

  // The small pieces of the node labelling, given to the region around them (with their
  // margins: how deep a node lies in its new region is not known, and any positive margin puts
  // the surfaces on the right side of it).
  void removePieces(PartitionMeshReport& report)
  {
    if (Options.minPieceNodes < 2)
    {
      return;
    }
    std::vector<std::uint16_t> labels(static_cast<std::size_t>(N[0]) * N[1] * N[2]);
    for (int k = 0; k < N[2]; ++k)
      for (int j = 0; j < N[1]; ++j)
        for (int i = 0; i < N[0]; ++i)
        {
          labels[nodeIndex(i, j, k)] = node(i, j, k).region;
        }
    const auto [pieces, nodes] = removeSmallPieces({ N[0], N[1], N[2] }, labels, Options.minPieceNodes);
    report.removedPieces = pieces;
    report.removedNodes = nodes;
    if (!pieces)
    {
      return;
    }
    const std::size_t perBlock = static_cast<std::size_t>(B) * B * B;
    for (int k = 0; k < N[2]; ++k)
      for (int j = 0; j < N[1]; ++j)
        for (int i = 0; i < N[0]; ++i)
        {
          const std::uint16_t r = labels[nodeIndex(i, j, k)];
          if (r == node(i, j, k).region)
          {
            continue;
          }
          // A skipped block takes its centre's value at every node: give it nodes of its own.
          const std::size_t b = blockIndex(i / B, j / B, k / B);
          if (Slot[b] < 0)
          {
            Slot[b] = static_cast<std::int32_t>(Nodes.size() / perBlock);
            Nodes.insert(Nodes.end(), perBlock, Centre[b]);
          }
          Nodes[Slot[b] * perBlock + (i % B) + B * ((j % B) + static_cast<std::size_t>(B) * (k % B))]
            .region = r;
        }
  }

  int rank(std::uint16_t region) const
  {
    return region < Options.joinRank.size() ? Options.joinRank[region] : -1;
  }

  PartitionNode node(int i, int j, int k) const
  {
    const std::size_t b = blockIndex(i / B, j / B, k / B);
    const std::int32_t s = Slot[b];
    if (s < 0)
    {
      return unpack(Centre[b]);
    }
    return unpack(Nodes[s * static_cast<std::size_t>(B) * B * B + (i % B) +
                        B * ((j % B) + static_cast<std::size_t>(B) * (k % B))]);
  }

  // Nodes are kept in four bytes: the margin (at most the clamp) in 2^16 steps (about 0.15 um
  // for a 1 mm grid), the same for every region that reads it.
  struct Packed
  {
    std::uint16_t region = 0, margin = 0;
  };
  Packed pack(const PartitionNode& n) const
  {
    const double m = std::clamp(static_cast<double>(n.margin), 0.0, Clamp);
    return { n.region, static_cast<std::uint16_t>(std::lround(m / Clamp * 65535.0)) };
  }
  PartitionNode unpack(const Packed& p) const
  {
    return { p.region, static_cast<float>(p.margin * (Clamp / 65535.0)) };
  }

  // What every region function is raised to at a node: the border of the grid is outside every
  // region, and the option's floor applies inside.
  double floorAt(int i, int j, int k) const
  {
    if (i == 0 || j == 0 || k == 0 || i == N[0] - 1 || j == N[1] - 1 || k == N[2] - 1)
    {
      return H;
    }
    return Options.floor ? Options.floor(position(i, j, k)) : -1e300;
  }

  // Region r's function at a node from the node's region, margin and floor; never zero (values
  // near zero become +Eps: such a node is outside every region, which keeps the regions apart
  // and the zero set off the nodes).
  double value(std::uint16_t r, const PartitionNode& n, double floorValue) const
  {
    const double m = n.margin; // at most the clamp: nodes are stored packed
    double g = std::max(n.region == r ? -m : m, floorValue);
    return g > -Eps ? std::max(g, Eps) : g;
  }

  // The crossing of region r's zero set on the edge `key`.
  Eigen::Vector3d crossing(std::uint16_t r, Key key) const
  {
    const std::uint64_t lower = key >> 3;
    const int code = static_cast<int>(key & 7);
    const int i = static_cast<int>(lower % N[0]);
    const int j = static_cast<int>((lower / N[0]) % N[1]);
    const int k = static_cast<int>(lower / (static_cast<std::uint64_t>(N[0]) * N[1]));
    const int i1 = i + offset(code, 0), j1 = j + offset(code, 1), k1 = k + offset(code, 2);
    const double ga = value(r, node(i, j, k), floorAt(i, j, k));
    const double gb = value(r, node(i1, j1, k1), floorAt(i1, j1, k1));
    const double t = ga / (ga - gb);
    return position(i + t * (i1 - i), j + t * (j1 - j), k + t * (k1 - k));
  }

  // The triangles of every region through the cells whose lowest node lies in block (ib, jb, kb).
  void contourBlock(int ib, int jb, int kb,
    const std::vector<int>& slotOf,
    std::vector<RegionTriangles>& out) const
  {
    if (quiet(ib, jb, kb))
    {
      return;
    }
    const int i0 = ib * B, j0 = jb * B, k0 = kb * B;
    const int ni = std::min(B, N[0] - 1 - i0), nj = std::min(B, N[1] - 1 - j0),
              nk = std::min(B, N[2] - 1 - k0);
    if (ni <= 0 || nj <= 0 || nk <= 0)
    {
      return;
    }
    // The block's nodes and the layer above it: region, margin, floor, and the region each
    // node is inside of (NoRegion when none).
    const int L = B + 1;
    std::vector<PartitionNode> nodes(static_cast<std::size_t>(L) * L * L);
    std::vector<double> floors(nodes.size());
    std::vector<std::uint16_t> inside(nodes.size());
    auto local = [L](int i, int j, int k) { return i + L * (j + L * k); };
    for (int k = 0; k <= nk; ++k)
      for (int j = 0; j <= nj; ++j)
        for (int i = 0; i <= ni; ++i)
        {
          const int l = local(i, j, k);
          nodes[l] = node(i0 + i, j0 + j, k0 + k);
          floors[l] = floorAt(i0 + i, j0 + j, k0 + k);
          inside[l] = value(nodes[l].region, nodes[l], floors[l]) < 0 ? nodes[l].region : NoRegion;
        }
    std::uint64_t cornerOffset[8];
    for (int c = 0; c < 8; ++c)
    {
      cornerOffset[c] = nodeIndex(offset(c, 0), offset(c, 1), offset(c, 2));
    }
    for (int k = 0; k < nk; ++k)
      for (int j = 0; j < nj; ++j)
        for (int i = 0; i < ni; ++i)
        {
          int corner[8];
          bool uniform = true;
          for (int c = 0; c < 8; ++c)
          {
            corner[c] = local(i + offset(c, 0), j + offset(c, 1), k + offset(c, 2));
            uniform = uniform && inside[corner[c]] == inside[corner[0]];
          }
          if (uniform)
          {
            continue;
          }
          const std::uint64_t base = nodeIndex(i0 + i, j0 + j, k0 + k);
          // The loops of crossings of every region some corner is inside of (meshed or not).
          CellLoops loops[8];
          int regionsHere = 0;
          for (int c = 0; c < 8; ++c)
          {
            const std::uint16_t r = inside[corner[c]];
            bool seen = r == NoRegion;
            for (int q = 0; q < regionsHere && !seen; ++q)
            {
              seen = loops[q].region == r;
            }
            if (seen)
            {
              continue;
            }
            CellLoops& l = loops[regionsHere++];
            l.region = r;
            double g[8];
            std::uint16_t beyond[8]; // what lies at each corner, seen from r
            for (int q = 0; q < 8; ++q)
            {
              g[q] = value(r, nodes[corner[q]], floors[corner[q]]);
              beyond[q] = inside[corner[q]];
            }
            cellLoops(g, beyond, base, cornerOffset, l);
          }
          // Where every loop runs between the same two regions all along, the two regions have
          // the very same loop, and any triangulation of a loop by itself is shared. Otherwise
          // (three regions, or a region and the void, meet in the cell) every loop is coned
          // from one apex for the whole cell: each region's part of the cell is then the cone
          // over its part of the cell's faces, and those are disjoint.
          bool junction = false;
          for (int q = 0; q < regionsHere; ++q)
          {
            junction = junction || !loops[q].pure;
          }
          Eigen::Vector3d apexes[8][12];
          if (junction)
          {
            junctionApexes(loops, regionsHere, base, apexes);
          }
          for (int q = 0; q < regionsHere; ++q)
          {
            const std::uint16_t r = loops[q].region;
            if (r < slotOf.size() && slotOf[r] >= 0)
            {
              emitLoops(loops[q], base, junction, apexes[q], out[slotOf[r]]);
            }
          }
        }
  }

  int blocks(int d) const { return NB[d]; }

private:
  Eigen::Vector3d blockCentre(int ib, int jb, int kb) const
  {
    const int i0 = ib * B, j0 = jb * B, k0 = kb * B;
    const int i1 = std::min(N[0], i0 + B), j1 = std::min(N[1], j0 + B), k1 = std::min(N[2], k0 + B);
    return position(0.5 * (i0 + i1 - 1), 0.5 * (j0 + j1 - 1), 0.5 * (k0 + k1 - 1));
  }

  // True when the block and its neighbours above are all skipped blocks whose centres lie in
  // the same region (or in none): no cell whose lowest node is in the block holds a surface.
  bool quiet(int ib, int jb, int kb) const
  {
    int region = -1;
    for (int c = 0; c < 8; ++c)
    {
      const int a = ib + offset(c, 0), b = jb + offset(c, 1), d = kb + offset(c, 2);
      if (a >= NB[0] || b >= NB[1] || d >= NB[2])
      {
        continue;
      }
      const std::size_t idx = blockIndex(a, b, d);
      if (Slot[idx] >= 0)
      {
        return false;
      }
      const PartitionNode n = unpack(Centre[idx]);
      const double fl = Options.floor ? Options.floor(blockCentre(a, b, d)) : -1e300;
      const int here = value(n.region, n, fl) < 0 ? n.region : NoRegion;
      if (region >= 0 && here != region)
      {
        return false;
      }
      region = here;
    }
    // The grid's border forces every region outside: a block on it is never quiet.
    return ib > 0 && jb > 0 && kb > 0 && (ib + 1) * B < N[0] - 1 && (jb + 1) * B < N[1] - 1 &&
           (kb + 1) * B < N[2] - 1;
  }

  // Marching cubes of one region in one cell, with the ambiguous faces decided by the asymptotic
  // decider (Nielson & Hamann 1991), whose choices for a function and for its opposite are
  // opposite: the loops of crossings, outward from the region (counter-clockwise seen from
  // outside it), and whether each runs between the region and one other all along.
  void cellLoops(const double* g, const std::uint16_t* beyond, std::uint64_t base,
    const std::uint64_t* cornerOffset, CellLoops& out) const
  {
    int next[12];
    std::fill(next, next + 12, -1);
    // The pieces of the region's part of the faces, by its corners: joined along the cell's
    // edges and through the faces where the region's diagonal is joined.
    CornerPieces pieces;
    for (const auto& edge : Cell.edges)
    {
      if (g[edge[0]] < 0 && g[edge[1]] < 0)
      {
        pieces.join(edge[0], edge[1]);
      }
    }
    out.inside = 0;
    out.joinedFaces = 0;
    for (int c = 0; c < 8; ++c)
    {
      out.inside |= static_cast<std::uint8_t>(g[c] < 0 ? 1u << c : 0u);
    }
    for (int f = 0; f < 6; ++f)
    {
      const int* face = Cell.faces[f];
      int crossing[4], count = 0;
      bool entry[4];
      for (int k = 0; k < 4; ++k)
      {
        const int a = face[k], b = face[(k + 1) % 4];
        if ((g[a] < 0) != (g[b] < 0))
        {
          entry[count] = g[b] < 0;
          crossing[count++] = Cell.edgeOf[a][b];
        }
      }
      if (count == 2)
      {
        // Counter-clockwise, a segment runs from where the region is entered to where it is left.
        const int e = entry[0] ? 0 : 1;
        next[crossing[e]] = crossing[1 - e];
      }
      else if (count == 4)
      {
        // Corners alternate. The saddle value of the bilinear interpolant, with the diagonals
        // taken in an order both cells of the face agree on (the one through the face's lowest
        // node first), so that both compute the same bits.
        const int lowest = *std::min_element(face, face + 4);
        const int first = static_cast<int>(std::find(face, face + 4, lowest) - face) % 2;
        const double a0 = g[face[first]], a1 = g[face[first + 2]];
        const double b0 = g[face[1 - first]], b1 = g[face[3 - first]];
        const double num = a0 * a1 - b0 * b1, den = (a0 + a1) - (b0 + b1);
        // With ranks, the region joins its two corners through the face when it outranks what
        // lies on the other diagonal (the choice of that region is then the opposite). Without,
        // it joins them when the saddle is inside it; on a tie, the diagonal through the lowest
        // node is joined.
        bool joined = num != 0 ? ((num < 0) != (den < 0)) : g[lowest] < 0;
        if (!Options.joinRank.empty())
        {
          const int own = rank(out.region);
          joined = own > rank(beyond[face[1 - first]]) && own > rank(beyond[face[3 - first]]);
          if (g[face[first]] >= 0) // the region's corners are the other diagonal
          {
            joined = own > rank(beyond[face[first]]) && own > rank(beyond[face[first + 2]]);
          }
        }
        for (int q = 0; q < 4; ++q)
        {
          if (entry[q])
          {
            next[crossing[q]] = crossing[joined ? (q + 3) % 4 : (q + 1) % 4];
          }
        }
        if (joined)
        {
          const int d = g[face[first]] < 0 ? first : 1 - first;
          pieces.join(face[d], face[d + 2]);
          out.joinedFaces |= static_cast<std::uint8_t>(1u << f);
        }
      }
    }
    out.count = 0;
    out.loops = 0;
    out.pure = true;
    for (int start = 0; start < 12; ++start)
    {
      if (next[start] < 0)
      {
        continue;
      }
      out.corners[out.loops] = 0;
      out.edges[out.loops] = 0;
      out.pureLoop[out.loops] = true;
      out.start[out.loops++] = out.count;
      int other = -1;
      for (int e = start; next[e] >= 0;)
      {
        const int lower = Cell.edges[e][0], upper = Cell.edges[e][1];
        out.keys[out.count++] = ((base + cornerOffset[lower]) << 3) | static_cast<Key>(lower ^ upper);
        const int outside = g[lower] < 0 ? upper : lower;
        out.corners[out.loops - 1] |= static_cast<std::uint8_t>(1u << (lower ^ upper ^ outside));
        out.edges[out.loops - 1] |= static_cast<std::uint16_t>(1u << e);
        if (other >= 0 && other != beyond[outside])
        {
          out.pure = false;
          out.pureLoop[out.loops - 1] = false;
        }
        other = beyond[outside];
        out.partner[out.loops - 1] = beyond[outside];
        const int following = next[e];
        next[e] = -1;
        e = following;
      }
    }
    out.start[out.loops] = out.count;
    int loopsOfPiece[8] = { 0, 0, 0, 0, 0, 0, 0, 0 };
    int pieceOf[12];
    for (int q = 0; q < out.loops; ++q)
    {
      pieceOf[q] = -1;
      for (int c = 0; c < 8 && pieceOf[q] < 0; ++c)
      {
        pieceOf[q] = (out.corners[q] >> c) & 1 ? pieces.find(c) : -1;
      }
      if (pieceOf[q] >= 0)
      {
        ++loopsOfPiece[pieceOf[q]];
      }
    }
    for (int q = 0; q < out.loops; ++q)
    {
      out.disk[q] = pieceOf[q] >= 0 && loopsOfPiece[pieceOf[q]] == 1;
    }
  }

  // The common apex of a cell where regions meet: the mean of its crossings, each once, summed in
  // key order (the same point for every region).
  Eigen::Vector3d cellApex(const CellLoops* loops, int count) const
  {
    Key all[8 * 12];
    int n = 0;
    for (int q = 0; q < count; ++q)
    {
      std::copy(loops[q].keys, loops[q].keys + loops[q].count, all + n);
      n += loops[q].count;
    }
    sortKeys(all, n);
    n = static_cast<int>(std::unique(all, all + n) - all);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int k = 0; k < n; ++k)
    {
      // Every region that crosses an edge crosses it at the same point: take the first.
      sum += crossingOf(loops, count, all[k]);
    }
    return sum / std::max(1, n);
  }

  Eigen::Vector3d crossingOf(const CellLoops* loops, int count, Key key) const
  {
    for (int q = 0; q < count; ++q)
    {
      if (std::find(loops[q].keys, loops[q].keys + loops[q].count, key) != loops[q].keys + loops[q].count)
      {
        return crossing(loops[q].region, key);
      }
    }
    return Eigen::Vector3d::Zero();
  }

  // Triangles of a region's loops (in order, outward). In a junction cell every loop is fanned
  // from its apex (`apexes`, junctionApexes: the cell's apex, or one of the loop's own). Elsewhere: a triangle; a
  // quad split at its vertex of lowest key; a larger loop fanned from its centroid (the mean of
  // its crossings summed in key order; a fan from one of its vertices could reuse a diagonal
  // that the neighbouring cell uses too, which makes an edge of four triangles). Either way the
  // triangles depend only on the loop, its direction and the cell, so two regions with one loop
  // get the same triangles.
  void emitLoops(const CellLoops& l, std::uint64_t base, bool junction,
    const Eigen::Vector3d* apexes, RegionTriangles& out) const
  {
    // Codes 0, 3, 5, 6 and 7 are no edge of marching cubes: keys for the extra vertices of up
    // to five loops per region and cell.
    static constexpr Key Codes[5] = { 0, 3, 5, 6, 7 };
    int extra = 0;
    for (int q = 0; q < l.loops; ++q)
    {
      const Key* loop = l.keys + l.start[q];
      const int n = l.start[q + 1] - l.start[q];
      if (n < 3)
      {
        continue;
      }
      if (!junction && n <= 4)
      {
        const int m = static_cast<int>(std::min_element(loop, loop + n) - loop);
        for (int k = 1; k + 1 < n; ++k)
        {
          out.triangles.push_back({ loop[m], loop[(m + k) % n], loop[(m + k + 1) % n] });
        }
        continue;
      }
      Eigen::Vector3d centre = junction ? apexes[q] : Eigen::Vector3d::Zero();
      if (!junction)
      {
        Key sorted[12];
        std::copy(loop, loop + n, sorted);
        sortKeys(sorted, n);
        centre.setZero();
        for (int k = 0; k < n; ++k)
        {
          centre += crossing(l.region, sorted[k]);
        }
        centre /= n;
      }
      const Key key = (base << 3) | Codes[std::min(extra++, 4)];
      out.apexes.push_back({ key, centre });
      for (int k = 0; k < n; ++k)
      {
        out.triangles.push_back({ key, loop[k], loop[(k + 1) % n] });
      }
    }
  }

  // Whether loop qb of b is loop qa of a run the other way round (the same crossings in the
  // reverse cyclic order: the same triangles seen from the other side).
  static bool sameLoop(const CellLoops& a, int qa, const CellLoops& b, int qb)
  {
    const int n = a.start[qa + 1] - a.start[qa];
    if (n != b.start[qb + 1] - b.start[qb])
    {
      return false;
    }
    const Key* x = a.keys + a.start[qa];
    const Key* y = b.keys + b.start[qb];
    const int at = static_cast<int>(std::find(y, y + n, x[0]) - y);
    if (at == n)
    {
      return false;
    }
    for (int k = 1; k < n; ++k)
    {
      if (y[((at - k) % n + n) % n] != x[k])
      {
        return false;
      }
    }
    return true;
  }

  // The apex of every loop of every region in a junction cell: the cell's apex, except where a
  // region has several loops, which coned from one point would pinch the region there (two
  // vertices at one place: CGAL counts their triangles as intersecting). Such a region's holes
  // move first, each with what fills it (moveHole), then its disks (ownApex), until at most one
  // of its loops is left at the cell's apex, where the guards allow. A loop that runs between
  // two regions all along is, where the other region has it run the other way round
  // (sameLoop), the same loop for both: where it moved for one, the other follows (it gains what
  // the first loses), so that the two meshes still share its triangles; elsewhere the sliver is
  // left to no region.
  void junctionApexes(const CellLoops* loops, int count, std::uint64_t base, Eigen::Vector3d (*apexes)[12]) const
  {
    const Eigen::Vector3d apex = cellApex(loops, count);
    bool moved[8][12];
    for (int q = 0; q < count; ++q)
    {
      std::fill(apexes[q], apexes[q] + 12, apex);
      std::fill(moved[q], moved[q] + 12, false);
    }
    // The holes of a region with several loops at the cell's apex, with what fills them
    // (moveHole); then its disks (ownApex); each until one loop at most is left there (or the
    // guards refuse: the pinch then stays).
    auto stillAtApex = [&](int q)
    {
      int n = 0;
      for (int w = 0; w < loops[q].loops; ++w)
      {
        n += moved[q][w] ? 0 : 1;
      }
      return n;
    };
    for (int q = 0; q < count; ++q)
    {
      for (int w = 0; w < loops[q].loops && stillAtApex(q) > 1; ++w)
      {
        if (!loops[q].disk[w] && !moved[q][w])
        {
          moveHole(loops, count, q, w, base, apex, apexes, moved);
        }
      }
    }
    for (int q = 0; q < count; ++q)
    {
      for (int w = 0; w < loops[q].loops && stillAtApex(q) > 1; ++w)
      {
        if (loops[q].disk[w] && !moved[q][w])
        {
          apexes[q][w] = ownApex(loops[q], w, base, apex);
          moved[q][w] = apexes[q][w] != apex;
        }
      }
    }
    // A loop that runs between two regions all along, moved for one of them: the other follows.
    for (int q = 0; q < count; ++q)
    {
      for (int w = 0; w < loops[q].loops; ++w)
      {
        const CellLoops& l = loops[q];
        if (!moved[q][w] || !l.pureLoop[w] || l.partner[w] == NoRegion)
        {
          continue;
        }
        for (int p = 0; p < count; ++p)
        {
          for (int v = 0; v < loops[p].loops && loops[p].region == l.partner[w]; ++v)
          {
            if (!moved[p][v] && sameLoop(l, w, loops[p], v))
            {
              apexes[p][v] = apexes[q][w];
              moved[p][v] = true;
            }
          }
        }
      }
    }
  }

  // A hole of a region's part of the faces (a loop of an annulus) that other regions fill: the
  // loops of every region inside the hole, and the region's own loop round it, together form a
  // cone from the cell's apex over the hole (their triangles shared among themselves only), which
  // may move to an apex of its own, drawn towards the hole's corners: what fills the hole
  // shrinks as a whole and the region round it gains the sliver. Only where that cone lies inside
  // the old one (the hole's corners in front of every outward triangle of the region's loop),
  // each region has one loop in it and none of them moved yet. Returns whether the hole moved.
  bool moveHole(const CellLoops* loops, int count, int q, int w, std::uint64_t base, const Eigen::Vector3d& apex,
    Eigen::Vector3d (*apexes)[12], bool (*moved)[12]) const
  {
    const CellLoops& l = loops[q];
    // The corners outside the region, in pieces: joined along edges and through the faces where
    // the region's diagonal is not joined.
    CornerPieces pieces;
    auto outside = [&l](int c) { return !((l.inside >> c) & 1); };
    for (const auto& edge : Cell.edges)
    {
      if (outside(edge[0]) && outside(edge[1]))
      {
        pieces.join(edge[0], edge[1]);
      }
    }
    for (int f = 0; f < 6; ++f)
    {
      const int* face = Cell.faces[f];
      if (!((l.joinedFaces >> f) & 1) && outside(face[0]) == outside(face[2]) && outside(face[1]) == outside(face[3]) &&
          outside(face[0]) != outside(face[1]))
      {
        const int d = outside(face[0]) ? 0 : 1;
        pieces.join(face[d], face[d + 2]);
      }
    }
    // The hole: the piece of the outside corners the loop's edges reach.
    int hole = -1;
    for (int e = 0; e < 12; ++e)
    {
      if ((l.edges[w] >> e) & 1)
      {
        const int c = outside(Cell.edges[e][0]) ? Cell.edges[e][0] : Cell.edges[e][1];
        if (hole >= 0 && pieces.find(c) != hole)
        {
          return false;
        }
        hole = pieces.find(c);
      }
    }
    if (hole < 0)
    {
      return false;
    }
    std::uint16_t holeEdges = 0;
    std::uint8_t holeCorners = 0;
    for (int c = 0; c < 8; ++c)
    {
      holeCorners |= static_cast<std::uint8_t>(outside(c) && pieces.find(c) == hole ? 1u << c : 0u);
    }
    for (int e = 0; e < 12; ++e)
    {
      holeEdges |= static_cast<std::uint16_t>(
        ((holeCorners >> Cell.edges[e][0]) & 1) || ((holeCorners >> Cell.edges[e][1]) & 1) ? 1u << e : 0u);
    }
    // The loops in the hole: one per region, none moved.
    int members[8][2], n = 0;
    for (int p = 0; p < count; ++p)
    {
      int mine = 0;
      for (int v = 0; v < loops[p].loops; ++v)
      {
        if (loops[p].edges[v] & ~holeEdges)
        {
          continue;
        }
        if (moved[p][v] || ++mine > 1 || n == 8)
        {
          return false;
        }
        members[n][0] = p;
        members[n++][1] = v;
      }
    }
    const Eigen::Vector3d moving = drawnApex(l, w, apex, meanCorner(base, holeCorners), +1);
    if (moving == apex)
    {
      return false;
    }
    for (int k = 0; k < n; ++k)
    {
      apexes[members[k][0]][members[k][1]] = moving;
      moved[members[k][0]][members[k][1]] = true;
    }
    return true;
  }

  Eigen::Vector3d meanCorner(std::uint64_t base, std::uint8_t corners) const
  {
    const int i = static_cast<int>(base % N[0]);
    const int j = static_cast<int>((base / N[0]) % N[1]);
    const int k = static_cast<int>(base / (static_cast<std::uint64_t>(N[0]) * N[1]));
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    int n = 0;
    for (int corner = 0; corner < 8; ++corner)
    {
      if ((corners >> corner) & 1)
      {
        c += position(i + offset(corner, 0), j + offset(corner, 1), k + offset(corner, 2));
        ++n;
      }
    }
    return c / std::max(1, n);
  }

  // In a junction cell where a region has several loops, coning them all from the cell's apex
  // would pinch the region there (two vertices at one place, which touch). Each loop gets its
  // own apex instead, drawn a little from the cell's apex towards the region's corners the loop
  // cuts off (their mean c). The region's part of the cell, the cone over its part of the faces,
  // then shrinks into itself: for a loop round one corner the new cone (a union of tetrahedra
  // (apex', corner, two crossings)) lies inside the old one (apex' lies on the old tetrahedra's
  // edge from the apex to the corner), and in general it does where the region's part of the
  // faces, seen from the apex, is star-shaped about c; checked here by c lying behind every
  // triangle of the old cone (else the cell's apex is kept). The sliver between the old cone and
  // the new one goes to the region across a loop that runs between two regions all along (it
  // follows), and to no region otherwise.
  Eigen::Vector3d ownApex(const CellLoops& l, int q, std::uint64_t base, const Eigen::Vector3d& apex) const
  {
    return l.corners[q] ? drawnApex(l, q, apex, meanCorner(base, l.corners[q]), -1) : apex;
  }

  // The apex of loop w drawn from the cell's apex a little towards c, where c lies on the side
  // `side` (+1 in front, -1 behind) of every outward triangle (apex, crossing, next crossing) of
  // the loop's old cone; else the cell's apex.
  Eigen::Vector3d drawnApex(const CellLoops& l, int w, const Eigen::Vector3d& apex, const Eigen::Vector3d& c, int side) const
  {
    const Key* loop = l.keys + l.start[w];
    const int m = l.start[w + 1] - l.start[w];
    for (int e = 0; e < m; ++e)
    {
      const Eigen::Vector3d a = crossing(l.region, loop[e]) - apex;
      const Eigen::Vector3d b = crossing(l.region, loop[(e + 1) % m]) - apex;
      if (side * a.cross(b).dot(c - apex) <= 0)
      {
        return apex;
      }
    }
    return apex + OwnApexShare * (c - apex);
  }
  static constexpr double OwnApexShare = 0.05;

  double H;
  int B;
  double Clamp, Eps;
  const PartitionMeshOptions& Options;
  std::int64_t First[3] = { 0, 0, 0 };
  int N[3] = { 0, 0, 0 }, NB[3] = { 0, 0, 0 };
  std::vector<std::int32_t> Slot; ///< per block: its place in Nodes, or -1 (skipped)
  std::vector<Packed> Centre;
  std::vector<Packed> Nodes;
};
} // namespace

std::pair<std::size_t, std::size_t> removeSmallPieces(
  const std::array<int, 3>& size, std::vector<std::uint16_t>& labels, std::size_t minNodes)
{
  const std::int64_t nx = size[0], ny = size[1], nz = size[2];
  const std::size_t total = static_cast<std::size_t>(nx * ny * nz);
  if (labels.size() != total)
  {
    throw std::invalid_argument("removeSmallPieces: the labels do not match the grid's size");
  }
  std::size_t pieces = 0, relabelled = 0;
  if (minNodes < 2 || total == 0)
  {
    return { pieces, relabelled };
  }
  std::vector<std::uint8_t> visited(total, 0);
  std::vector<std::uint64_t> queue, members;
  std::vector<std::pair<std::uint16_t, std::size_t>> around; // label, adjacencies
  auto eachNeighbour = [&](std::uint64_t v, auto&& f)
  {
    const std::int64_t i = static_cast<std::int64_t>(v % nx);
    const std::int64_t j = static_cast<std::int64_t>((v / nx) % ny);
    const std::int64_t k = static_cast<std::int64_t>(v / (nx * ny));
    for (std::int64_t dk = -1; dk <= 1; ++dk)
    {
      if (k + dk < 0 || k + dk >= nz)
        continue;
      for (std::int64_t dj = -1; dj <= 1; ++dj)
      {
        if (j + dj < 0 || j + dj >= ny)
          continue;
        for (std::int64_t di = -1; di <= 1; ++di)
        {
          if ((di | dj | dk) == 0 || i + di < 0 || i + di >= nx)
            continue;
          f(static_cast<std::uint64_t>((i + di) + nx * ((j + dj) + ny * (k + dk))));
        }
      }
    }
  };
  for (std::uint64_t start = 0; start < total; ++start)
  {
    if (visited[start])
    {
      continue;
    }
    const std::uint16_t label = labels[start];
    // Breadth first over the piece; its nodes are kept only while it may still be small.
    queue.assign(1, start);
    visited[start] = 1;
    members.clear();
    std::size_t count = 0, head = 0;
    while (head < queue.size())
    {
      const std::uint64_t v = queue[head++];
      ++count;
      if (count < minNodes)
      {
        members.push_back(v);
      }
      eachNeighbour(v,
        [&](std::uint64_t w)
        {
          if (!visited[w] && labels[w] == label)
          {
            visited[w] = 1;
            queue.push_back(w);
          }
        });
      if (head > 4096 && 2 * head > queue.size())
      {
        queue.erase(queue.begin(), queue.begin() + static_cast<std::ptrdiff_t>(head));
        head = 0;
      }
    }
    if (count >= minNodes)
    {
      continue;
    }
    around.clear();
    for (std::uint64_t v : members)
    {
      eachNeighbour(v,
        [&](std::uint64_t w)
        {
          const std::uint16_t l = labels[w];
          if (l == label)
            return;
          auto it = std::find_if(
            around.begin(), around.end(), [l](const auto& a) { return a.first == l; });
          if (it == around.end())
            around.push_back({ l, 1 });
          else
            ++it->second;
        });
    }
    if (around.empty())
    {
      continue;
    }
    auto best = around.begin();
    for (auto it = around.begin(); it != around.end(); ++it)
    {
      if (it->second > best->second || (it->second == best->second && it->first < best->first))
      {
        best = it;
      }
    }
    for (std::uint64_t v : members)
    {
      labels[v] = best->first;
    }
    ++pieces;
    relabelled += members.size();
  }
  return { pieces, relabelled };
}

std::vector<TriangleMesh> meshPartition(const Box3& box,
  const std::vector<std::uint16_t>& regions,
  const PartitionMeshOptions& options,
  PartitionMeshReport* report,
  const ProgressCallback& progress)
{
  if (!(options.spacing > 0) || !options.blockMayHoldSurface || !options.evaluateBlock ||
      !options.evaluatePoint)
  {
    throw std::invalid_argument(
      "meshPartition needs a positive spacing, a band test and both evaluation functions");
  }
  std::vector<TriangleMesh> meshes(regions.size());
  if (!box.valid() || regions.empty())
  {
    return meshes;
  }
  PartitionMeshReport r;
  auto t0 = Clock::now();
  reportProgress(progress, 0.0, "evaluating the partition");
  Grid grid(box, options);
  grid.evaluate(r);
  grid.removePieces(r);
  r.secondsEvaluating = since(t0);
  t0 = Clock::now();
  reportProgress(progress, 0.7, "contouring");
  std::vector<int> slotOf;
  for (std::size_t s = 0; s < regions.size(); ++s)
  {
    if (regions[s] >= slotOf.size())
    {
      slotOf.resize(regions[s] + 1, -1);
    }
    slotOf[regions[s]] = static_cast<int>(s);
  }
  // Triangles per slab of blocks, joined in slab order: the same meshes on every run.
  std::vector<std::vector<RegionTriangles>> slabs(grid.blocks(2));
  vtkSMPTools::For(0,
    grid.blocks(2),
    [&](int kb0, int kb1)
    {
      for (int kb = kb0; kb < kb1; ++kb)
      {
        slabs[kb].assign(regions.size(), {});
        for (int jb = 0; jb < grid.blocks(1); ++jb)
          for (int ib = 0; ib < grid.blocks(0); ++ib)
          {
            grid.contourBlock(ib, jb, kb, slotOf, slabs[kb]);
          }
      }
    });
  // One region at a time, releasing its triangles as it goes (memory), each step in parallel.
  for (std::size_t s = 0; s < regions.size(); ++s)
  {
    std::vector<Key> keys;
    std::vector<std::pair<Key, Eigen::Vector3d>> apexes;
    std::size_t triangles = 0;
    for (const auto& slab : slabs)
    {
      triangles += slab[s].triangles.size();
    }
    keys.reserve(3 * triangles);
    for (auto& slab : slabs)
    {
      for (const Triangle& t : slab[s].triangles)
      {
        keys.insert(keys.end(), t.begin(), t.end());
      }
      apexes.insert(apexes.end(), slab[s].apexes.begin(), slab[s].apexes.end());
      slab[s] = RegionTriangles{};
    }
    std::sort(apexes.begin(),
      apexes.end(),
      [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<Key> vertices = keys;
    vtkSMPTools::Sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    TriangleMesh& mesh = meshes[s];
    mesh.points.resize(vertices.size());
    mesh.triangles.resize(keys.size() / 3);
    vtkSMPTools::For(0,
      static_cast<vtkIdType>(vertices.size()),
      [&](vtkIdType v0, vtkIdType v1)
      {
        for (vtkIdType v = v0; v < v1; ++v)
        {
          const Key key = vertices[v];
          const int code = static_cast<int>(key & 7);
          if (code == 1 || code == 2 || code == 4)
          {
            mesh.points[v] = grid.crossing(regions[s], key);
          }
          else
          {
            mesh.points[v] = std::lower_bound(apexes.begin(),
              apexes.end(),
              key,
              [](const auto& c, Key k) { return c.first < k; })
                               ->second;
          }
        }
      });
    vtkSMPTools::For(0,
      static_cast<vtkIdType>(mesh.triangles.size()),
      [&](vtkIdType t0_, vtkIdType t1_)
      {
        for (vtkIdType t = t0_; t < t1_; ++t)
        {
          for (int c = 0; c < 3; ++c)
          {
            mesh.triangles[t][c] = static_cast<int>(
              std::lower_bound(vertices.begin(), vertices.end(), keys[3 * t + c]) -
              vertices.begin());
          }
        }
      });
  }
  r.secondsContouring = since(t0);
  if (report)
  {
    *report = r;
  }
  reportProgress(progress, 1.0, "done");
  return meshes;
}

} // namespace gravida
