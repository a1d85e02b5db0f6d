// A model folder's tissues into the labelled grid: what `gravida voxelize` and the workstation
// call. The body is "maternal body", each UFU mesh its tissue, every bone "maternal bone", the fat
// layer (the boundary of fat/fat.vtu's tetrahedra, or else fat/outer.vtp with fat/inner.vtp reversed:
// a shell) "subcutaneous fat"; labels,
// priorities and properties come from the tissue property table.
#pragma once

#include "Progress.h"
#include "TissueProperties.h"
#include "TissueVoxelization.h"
#include "WomanModel.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace gravida
{

struct ModelVoxelizationOptions
{
  double spacing = 2;    ///< mm
  double margin = -1;    ///< mm of air around the model; < 0: one voxel
  bool checkSelfIntersections = true; ///< refuse a mesh that crosses itself
  /// Bytes the machine may give; 0: its physical memory. The grid needs one byte a voxel, twice
  /// that while a file is written.
  std::size_t memoryLimit = 0;
};

/// Bad input, naming the part: which tissue or mesh and what is wrong.
class VoxelizationInputError : public std::invalid_argument
{
public:
  VoxelizationInputError(const std::string& part, const std::string& problem)
    : std::invalid_argument(part + ": " + problem)
    , Part(part)
  {
  }
  const std::string& part() const { return Part; }

private:
  std::string Part;
};

struct VoxelModel
{
  VoxelLabels labels;
  std::vector<VoxelTissueFigures> figures;   ///< per tissue voxelised
  std::vector<const TissueProperty*> tissues; ///< the same order
  std::vector<std::string> notes;
  double seconds = 0;
};

/// The tissues of a model (name, meshes), before voxelisation: body, UFU tissues, bones, fat.
std::vector<VoxelTissue> modelTissues(const WomanModel& model, const TissuePropertyTable& properties);

/// The fat layer's closed surface as the voxel model takes it: the boundary of its tetrahedra, else
/// the outer sheet with the inner one reversed (a shell); empty when the model has no fat.
TriangleMesh fatLayerSurface(const WomanModel& model);

/// The bytes voxelising the model at `spacing` needs at its peak (the grid twice).
std::size_t voxelModelBytes(const WomanModel& model, double spacing, double margin = -1);

/// Throws VoxelizationInputError for a tissue the table does not know (listing the known ones),
/// an open or self-crossing mesh, or a grid that needs more memory than the limit (saying how
/// much), std::invalid_argument for a bad spacing.
VoxelModel voxelizeModel(const WomanModel& model, const TissuePropertyTable& properties,
  const ModelVoxelizationOptions& options = {}, const ProgressCallback& progress = {});

/// The machine's physical memory in bytes.
std::size_t physicalMemoryBytes();

} // namespace gravida
