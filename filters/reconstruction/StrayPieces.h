// Mesh pieces that are not anatomy: smaller than a speck, or not supported by the segmentation
// (removeUnsupportedPieces, declared in TissueReconstruction.h).
#pragma once

#include "TissueReconstruction.h"

#include <string>
#include <vector>

namespace gravida
{

// Pieces smaller than a speck are noise of the implicit function, not anatomy; so are pieces the
// segmentation does not support (removeUnsupportedPieces).
TriangleMesh withoutStrayPieces(TriangleMesh mesh,
  const LabelMap& labels,
  LabelValue label,
  std::size_t speckVoxels,
  std::vector<std::string>& warnings);

} // namespace gravida
