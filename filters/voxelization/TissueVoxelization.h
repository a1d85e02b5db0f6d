// All the tissue meshes of a model into one labelled grid for FDTD dosimetry (both seeds: the
// models are for "rasterized computational body models"). Every voxel centre is tested with the
// exact winding-number test of voxelizeMesh (rays along the grid's third axis, simulation of
// simplicity on edges and vertices), never an approximation that leaks through thin walls. Where
// several tissues claim a voxel, the higher priority wins (resources/gravida-tissue-properties.csv:
// fetal organs > fetal body > umbilical cord > amniotic fluid > placenta > endometrium > uterine
// wall > maternal bone > subcutaneous fat > maternal body > air); among equal priorities the
// smaller mesh volume wins, then the higher label value. The tissues are painted in that order,
// each over the sub-grid of its own bounds, straight into the label grid (no mask per tissue), so
// the memory is the grid (one byte a voxel) and the meshes.
#pragma once

#include "ImageVolume.h"
#include "Progress.h"
#include "TriangleMesh.h"

#include <cstdint>
#include <string>
#include <vector>

namespace gravida
{

/// One byte a voxel: every Gravida tissue's label fits.
using VoxelLabels = ImageVolume<std::uint8_t>;

struct VoxelTissue
{
  std::uint8_t label = 0;
  std::string name;
  int priority = 0;
  /// Closed surfaces whose union is the tissue (several bones, or a shell's outer surface and its
  /// cavity's as one mesh); their winding numbers add.
  std::vector<TriangleMesh> meshes;
};

struct VoxelTissueFigures
{
  std::uint8_t label = 0;
  std::string name;
  double meshVolume = 0;        ///< mm^3, signed volumes of its meshes summed
  double meshArea = 0;          ///< mm^2
  std::size_t insideVoxels = 0; ///< voxel centres inside its meshes, counted once per mesh
  /// voxel centres inside any of its meshes (less than insideVoxels where its meshes overlap)
  std::size_t unionVoxels = 0;
  std::size_t voxels = 0;       ///< voxels it holds in the end (what higher priorities left)
  /// |insideVoxels x voxel volume - meshVolume| <= a tenth of a voxel layer over its surface.
  bool volumeAgrees = false;
};

/// The axis-aligned grid of `spacing` over the meshes' bounds plus `margin` (mm), voxel centres on
/// multiples of the spacing. Throws std::invalid_argument for a spacing that is not positive and
/// finite or no mesh.
ImageGeometry voxelGridFor(const std::vector<const TriangleMesh*>& meshes,
  double spacing,
  double margin);

/// The bytes a grid of that geometry needs (one a voxel).
inline std::size_t voxelGridBytes(const ImageGeometry& g)
{
  return g.voxelCount();
}

/// Paints the tissues into a grid of `geometry` (0 = air). `figures` (when given) gets one entry
/// per tissue, in the order given. Throws std::invalid_argument for a non-finite vertex.
VoxelLabels voxelizeTissues(const std::vector<VoxelTissue>& tissues,
  const ImageGeometry& geometry,
  std::vector<VoxelTissueFigures>* figures = nullptr,
  const ProgressCallback& progress = {});

} // namespace gravida
