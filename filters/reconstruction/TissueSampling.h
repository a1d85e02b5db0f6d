// The samples stages of the method (seed 001, section 3.1) for every tissue at once:
// point-normal sampling of the faces between labels (BoundarySampling), PCA normals,
// Plane Fit Criterion outlier removal and MLS projection (MlsSurface), each interface within
// the surface of its owner and, where it continues the other tissue's surfaces, of that tissue
// too (docs/reconstruction.md, step 3).
#pragma once

#include "PointCloudIndex.h"
#include "Progress.h"
#include "TissueReconstruction.h"

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace gravida
{

// The MLS samples of one tissue after filtering.
struct TissueSamples
{
  LabelValue label = 0;
  std::vector<Eigen::Vector3d> points, normals;
  std::unique_ptr<PointCloudIndex> index;
};

// Samples of every tissue with voxels, taken, oriented and filtered per interface once, so that
// the two tissues on either side of an interface share the very same samples (with opposite
// normals) and their surfaces coincide. Fills the sample counts, filter figures and times of
// `out`; a tissue left with too few samples gets a warning and no entry.
std::vector<TissueSamples> filteredSamples(const LabelMap& labels,
  std::vector<TissueSurface>& out,
  const ReconstructionOptions& o,
  const ProgressCallback& progress);

} // namespace gravida
