// Solids on voxel grids: which voxel centres a closed triangle mesh encloses, Euclidean distance
// transforms, and the morphological closing of a solid (filling clefts and gaps narrower than a
// given width) as a smooth closed surface. Plain kernels on ImageVolume; the collision models use
// them to close the gaps between touching limbs, and the voxelisation of a scene for FDTD codes
// fills its labelled grid with voxelizeMesh.
#pragma once

#include "ImageVolume.h"
#include "Progress.h"
#include "TriangleMesh.h"

#include <cstdint>
#include <functional>

namespace gravida
{

using BinaryVolume = ImageVolume<std::uint8_t>;

/// 1 where the voxel centre lies inside the mesh (non-zero winding number), else 0. The mesh must
/// be closed and consistently oriented (either way round); the grid may be oblique. Rays run along
/// the grid's third axis through every voxel column; a centre exactly on an edge or a vertex is
/// decided by simulation of simplicity, so that shared edges count once. Parallel over triangles
/// and columns. Throws std::invalid_argument on an empty grid or a non-finite vertex.
BinaryVolume voxelizeMesh(const TriangleMesh& mesh, const ImageGeometry& grid);

/// The inside voxel centres of voxelizeMesh as spans of a column along the grid's index axis
/// `axis` (0, 1 or 2): span(column, k0, k1) for the centres k0..k1 along that axis of column
/// a + n_a * b, a and b the indices along the next two axes in cyclic order (axis 2: i + nx * j;
/// axis 0: j + ny * k, whose spans are contiguous in memory). Called in parallel for different
/// columns, possibly several times for one column. For painting labels straight into a grid of
/// one's own.
void forEachInsideSpan(const TriangleMesh& mesh,
  const ImageGeometry& grid,
  const std::function<void(std::size_t column, int k0, int k1)>& span,
  int axis = 2);

/// Squared Euclidean distance (mm^2, the grid's spacing) from every voxel centre to the nearest
/// voxel with a non-zero value (0 on such voxels, +infinity when there is none). Exact, separable
/// (Felzenszwalb & Huttenlocher 2012), parallel over lines. Axis-aligned grids only in the sense
/// that the distance is measured with the spacing along each index axis (true for any direction
/// matrix that is a rotation).
ImageVolume<float> squaredDistanceTransform(const BinaryVolume& mask);

struct GapClosingOptions
{
  double radius = 8;  ///< mm: gaps and clefts narrower than 2 x radius are filled
  double spacing = 0; ///< mm of the working grid; 0: radius / 3
  /// mm: the solid is dilated by radius + offset and eroded by radius only, which puts convex parts
  /// this far out (room for the grid's error) while every gap that stays open is still at least
  /// twice the radius wide.
  double offset = 0;
  ProgressCallback progress;
};

/// The surface of the morphological closing of the mesh's solid by a ball of the given radius
/// (dilation, then erosion; with the offset, see above), contoured on an axis-aligned grid: closed,
/// manifold and outward, accurate to about the grid spacing. Convex parts are unchanged; concave
/// clefts narrower than twice the radius are bridged with round fillets. Throws
/// std::invalid_argument for a radius or spacing that is not positive and finite, a negative
/// offset, or when the grid would exceed 200 million voxels.
TriangleMesh closeGaps(const TriangleMesh& mesh, const GapClosingOptions& options = {});

} // namespace gravida
