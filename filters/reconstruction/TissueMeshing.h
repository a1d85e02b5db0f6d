// The meshing stage: every tissue's MLS mesh from one partition (PartitionMesher), or a
// tissue's own Poisson surface; stray pieces dropped either way.
#pragma once

#include "TissuePartition.h"
#include "TissueReconstruction.h"
#include "TissueSampling.h"

#include <string>
#include <vector>

namespace gravida
{

// The MLS meshes of every tissue, from one evaluation of the partition on one grid for all of
// them (PartitionMesher: the meshes of two tissues share their vertices where the tissues meet
// and cannot cross), without pieces smaller than a speck.
std::vector<TriangleMesh> mlsMeshes(const TissuePartition& partition,
  const std::vector<TissueSamples>& tissues,
  const LabelMap& labels,
  const ReconstructionOptions& o,
  std::vector<std::vector<std::string>>& warnings);

// The tissue's own Poisson surface; false (with CGAL's complaint as a warning) when it fails.
bool meshByPoisson(TissueSurface& s,
  const TissueSamples& ts,
  const LabelMap& labels,
  const ReconstructionOptions& o);

} // namespace gravida
