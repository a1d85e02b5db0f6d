// Meshes a partition of space into regions (tissues), all regions at once, so that the meshes of
// two regions coincide where they meet and never overlap.
//
// Every node of one regular grid is evaluated once: it belongs to one region, with a margin
// m >= 0 (how much better that region's competition value is than the best competitor's). The
// region function of r is -m at the nodes of r and +m at every other node (optionally raised to
// a floor, such as the signed distance to a field of view), and each region's surface is its
// zero set by marching cubes. Where two regions meet, their functions are exactly opposite, so
// the crossings on the grid edges are the same points; an ambiguous face is decided by the
// asymptotic decider, which decides a function and its opposite oppositely, and every loop of
// crossings is triangulated in a way that depends on the loop alone. So the meshes of two
// regions that meet share their vertices and triangles there instead of crossing each other
// (marching cubes with a fixed case table decides an ambiguous face of a region and of its
// complement alike, and the two meshes then overlap by a fraction of a cell). In a cell where
// three or more regions (or a region and the void) meet, every loop is coned from the cell's
// apex, except that a region with several loops there gets an apex per loop, drawn into the part
// that loop bounds, so that it does not pinch to a point (where a guard refuses the move, the
// pinch stays). Meshes are closed, manifold (no node value is zero) and outward-oriented; CGAL's
// self_intersections finds no pair on them on the whole phantoms and the real atlases of the
// tests.
//
// Only blocks that may hold a surface are evaluated node by node (a narrow band); the other
// blocks take the value at their centre.
#pragma once

#include "Box3.h"
#include "Progress.h"
#include "TriangleMesh.h"

#include <array>
#include <cstdint>
#include <utility>
#include <functional>
#include <vector>

namespace gravida
{

/// A grid node's place in the partition: the region it belongs to, and the margin (>= 0) of that
/// region over the best competitor, a signed-distance-like value in mm.
struct PartitionNode
{
  std::uint16_t region = 0;
  float margin = 0;
};

struct PartitionMeshOptions
{
  double spacing = 1.0; ///< grid step (mm); the grid's nodes are at integer multiples of it
  int blockSize = 4;    ///< nodes per block edge for the narrow-band test
  /// Whether a block (centre, half-diagonal) may hold a surface; the nodes of other blocks take
  /// the value at the block's centre, which must then be right for every node of the block.
  std::function<bool(const Eigen::Vector3d& centre, double halfDiagonal)> blockMayHoldSurface;
  /// The nodes of a block that may hold a surface, `nodes[i]` for `points[i]` (one call per block,
  /// so that it can gather once what the block needs).
  std::function<void(const std::vector<Eigen::Vector3d>& points, std::vector<PartitionNode>& nodes)>
    evaluateBlock;
  /// One point: the centres of the other blocks.
  std::function<PartitionNode(const Eigen::Vector3d& point)> evaluatePoint;
  /// Optional: every region function is at least this (e.g. the signed distance to the field of
  /// view, positive outside it, so that regions cut by it are capped by its planes).
  std::function<double(const Eigen::Vector3d& point)> floor;
  /// Optional, per region id: on a face whose diagonals belong to different regions (marching
  /// cubes' ambiguous face), the region of higher rank keeps its two corners joined through the
  /// face and the other is split (regions without a rank, and nodes of no region, rank lowest).
  /// Ranking thin tissues above the ones around them keeps them in one piece. Empty: the
  /// asymptotic decider chooses, by the saddle of the bilinear interpolant.
  std::vector<int> joinRank;
  /// Margins are clamped to this (mm) before interpolation; 0: 10 x spacing.
  double clamp = 0;
  /// Connected pieces of the node labelling (26-connected nodes of one region, the background
  /// included) with fewer nodes than this are given to the region around them before
  /// contouring (removeSmallPieces); 0: none. Removes bubbles and splinters of the partition
  /// where three or more regions meet, without the void that dropping their meshes leaves.
  std::size_t minPieceNodes = 0;
};

struct PartitionMeshReport
{
  std::size_t blocks = 0, evaluatedBlocks = 0, evaluatedNodes = 0;
  std::size_t removedPieces = 0, removedNodes = 0; ///< by minPieceNodes
  double secondsEvaluating = 0, secondsContouring = 0;
};

/// Relabels the small pieces of a labelling of grid nodes (`labels[i + nx * (j + ny * k)]`):
/// each set of 26-connected nodes of one label with fewer than `minNodes` nodes takes the label
/// most of its outside neighbours (the 26-neighbours of its nodes not in it, counted once per
/// adjacency) have, the lowest such label on a tie. Pieces are visited in the order of their
/// first node, each seeing the labels given before it. A piece with no outside neighbour (the
/// whole grid) stays. Returns the number of pieces and of nodes relabelled.
std::pair<std::size_t, std::size_t> removeSmallPieces(
  const std::array<int, 3>& size, std::vector<std::uint16_t>& labels, std::size_t minNodes);

/// Meshes each region of `regions` (a mesh per entry, empty when the region has no node) over
/// the grid of `options.spacing` that covers `box`: the box must hold every region to mesh with
/// a margin of one step (the grid's border is outside every region, so all surfaces close).
std::vector<TriangleMesh> meshPartition(const Box3& box,
  const std::vector<std::uint16_t>& regions,
  const PartitionMeshOptions& options,
  PartitionMeshReport* report = nullptr,
  const ProgressCallback& progress = {});

} // namespace gravida
