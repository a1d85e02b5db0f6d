// `gravida snapshot`: a PNG of one slice of an image, with a label map blended over it — the
// quickest look at a phantom or a segmentation, at true aspect ratio for anisotropic voxels.
#pragma once

#include "ImageVolume.h"
#include "LabelTable.h"
#include "MeshPlaneCut.h"

#include <cstdint>
#include <filesystem>
#include <vector>
#include <utility>
#include <optional>
#include <string>

namespace gravida
{

struct SnapshotJob
{
  std::optional<std::filesystem::path> image;  ///< grey background (intensity image)
  std::optional<std::filesystem::path> labels; ///< coloured overlay (label map)
  std::optional<std::filesystem::path> labelTable;
  std::string plane = "axial"; ///< axial, coronal or sagittal (index axes k, j, i)
  int index = -1;              ///< slice index; -1 for the middle
  double opacity = 0.45;
  std::filesystem::path output;
};

void runSnapshot(const SnapshotJob& job);

/// One slice (index -1: the middle) of a one-byte label grid, the voxel model, in the table's
/// colours, at true aspect, as radiologists read it; square pixels of `pixel` mm (0: the finer
/// in-plane spacing). A `legend` adds a panel under the slice: per entry its label's colour and the
/// text (drawn by VTK's FreeType renderer, no window). `outlines` (world LPS millimetres, on the
/// slice's plane: the meshes cut there, cutMeshWithPlane) are drawn over it as black lines one
/// pixel wide, so the voxels can be checked against the surfaces they were made from.
void writeLabelSlicePng(const ImageVolume<std::uint8_t>& labels, const LabelTable& table,
  const std::string& plane, int index, const std::filesystem::path& output, double pixel = 0,
  const std::vector<std::pair<LabelValue, std::string>>& legend = {},
  const std::vector<LineSegment>& outlines = {});

} // namespace gravida
