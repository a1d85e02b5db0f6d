#include "TissueMeshing.h"

#include "PoissonSurface.h"
#include "StrayPieces.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace gravida
{

std::vector<TriangleMesh> mlsMeshes(const TissuePartition& partition,
  const std::vector<TissueSamples>& tissues,
  const LabelMap& labels,
  const ReconstructionOptions& o,
  std::vector<std::vector<std::string>>& warnings)
{
  Box3 box;
  for (const auto& p : partition.samples())
  {
    box.extend(p);
  }
  PartitionMeshOptions mo;
  mo.spacing = o.resolution;
  mo.blockSize = 4;
  if (o.removePartitionPieces)
  {
    mo.minPieceNodes = static_cast<std::size_t>(
      std::ceil(o.speckVoxels * labels.geometry.voxelVolume() / std::pow(o.resolution, 3) - 1e-9));
  }
  const double reach = surfaceReach(labels, o);
  const FieldOfView& view = partition.fieldOfView();
  // Most blocks of the box are far from every sample: a coarse grid of the samples says so
  // without a kD-tree query (the radius the mesher asks about: a block's half-diagonal plus a
  // grid step, plus the reach).
  const double blockReach = 0.5 * std::sqrt(3.0) * mo.blockSize * o.resolution + o.resolution;
  const FarFromPoints allFar(partition.samples(), blockReach + reach);
  const PointCloudIndex& index = partition.index();
  mo.blockMayHoldSurface = [&](const Eigen::Vector3d& c, double r)
  {
    return (!allFar.far(c, r + reach) && index.nearestDistance(c) <= r + reach) ||
           std::abs(view.distance(c)) <= r;
  };
  mo.evaluateBlock = [&](const std::vector<Eigen::Vector3d>& qs, std::vector<PartitionNode>& nodes)
  { partition.nodeBlock(qs, nodes); };
  mo.evaluatePoint = [&](const Eigen::Vector3d& q) { return partition.nodeAt(q); };
  // Outside the field of view everything is background: tissues cut by the image border are
  // capped by its planes.
  mo.floor = [&view](const Eigen::Vector3d& q) { return view.distance(q); };
  std::vector<std::uint16_t> regions(tissues.size());
  for (std::size_t t = 0; t < tissues.size(); ++t)
  {
    regions[t] = static_cast<std::uint16_t>(t);
  }
  // Where marching cubes must choose which of two tissues stays joined through a cell face, the
  // one with fewer samples (the smaller, thinner one: a limb in fluid, a vessel in an organ)
  // does; the background ranks below every tissue.
  std::vector<std::size_t> order(tissues.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(),
    order.end(),
    [&tissues](std::size_t a, std::size_t b)
    { return tissues[a].points.size() > tissues[b].points.size(); });
  mo.joinRank.assign(tissues.size(), 0);
  for (std::size_t r = 0; r < order.size(); ++r)
  {
    mo.joinRank[order[r]] = static_cast<int>(r);
  }
  std::vector<TriangleMesh> meshes = meshPartition(box.padded(o.support), regions, mo);
  warnings.assign(tissues.size(), {});
  for (std::size_t t = 0; t < tissues.size(); ++t)
  {
    meshes[t] = withoutStrayPieces(
      std::move(meshes[t]), labels, tissues[t].label, o.speckVoxels, warnings[t]);
  }
  return meshes;
}

bool meshByPoisson(TissueSurface& s,
  const TissueSamples& ts,
  const LabelMap& labels,
  const ReconstructionOptions& o)
{
  try
  {
    s.mesh = withoutStrayPieces(poissonSurface(ts.points, ts.normals, o.resolution),
      labels,
      ts.label,
      o.speckVoxels,
      s.warnings);
  }
  catch (const std::exception& e)
  {
    s.warnings.push_back(e.what());
    return false;
  }
  return true;
}

} // namespace gravida
