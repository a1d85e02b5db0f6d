#include "StrayPieces.h"

#include "MeshVoxelization.h"

#include <array>
#include <cmath>

namespace gravida
{
namespace
{

// Whether the voxel centres a piece of `label`'s mesh encloses hold the label (an outer
// surface) or another (a cavity's).
bool supportedBySegmentation(const TriangleMesh& piece,
  double signedVolume,
  const LabelMap& labels,
  LabelValue label)
{
  const ImageGeometry& g = labels.geometry;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& p : piece.points)
  {
    const Eigen::Vector3d ijk = g.worldToIndex(p);
    lo = lo.cwiseMin(ijk);
    hi = hi.cwiseMax(ijk);
  }
  std::array<int, 3> first{}, last{};
  for (int d = 0; d < 3; ++d)
  {
    first[d] = std::max(0, static_cast<int>(std::ceil(lo[d])));
    last[d] = std::min(g.size[d] - 1, static_cast<int>(std::floor(hi[d])));
    if (last[d] < first[d])
    {
      return false; // no voxel centre inside at all
    }
  }
  ImageGeometry sub = g;
  sub.origin = g.indexToWorld(Eigen::Vector3d(first[0], first[1], first[2]));
  for (int d = 0; d < 3; ++d)
  {
    sub.size[d] = last[d] - first[d] + 1;
  }
  const BinaryVolume inside = voxelizeMesh(piece, sub);
  const bool outer = signedVolume > 0;
  for (int k = 0; k < sub.size[2]; ++k)
  {
    for (int j = 0; j < sub.size[1]; ++j)
    {
      for (int i = 0; i < sub.size[0]; ++i)
      {
        if (inside.at(i, j, k) &&
            (labels.at(first[0] + i, first[1] + j, first[2] + k) == label) == outer)
        {
          return true;
        }
      }
    }
  }
  return false;
}

} // namespace

std::size_t removeUnsupportedPieces(TriangleMesh& mesh, const LabelMap& labels, LabelValue label)
{
  return removeComponentsIf(mesh,
    UnsupportedPieceVoxels * labels.geometry.voxelVolume(),
    [&](const TriangleMesh& piece, double volume)
    { return !supportedBySegmentation(piece, volume, labels, label); });
}

TriangleMesh withoutStrayPieces(TriangleMesh mesh,
  const LabelMap& labels,
  LabelValue label,
  std::size_t speckVoxels,
  std::vector<std::string>& warnings)
{
  const double voxel = labels.geometry.voxelVolume();
  const std::size_t dropped = removeSmallComponents(mesh, speckVoxels * voxel);
  if (dropped)
  {
    warnings.push_back(std::to_string(dropped) + " mesh pieces smaller than " +
                       std::to_string(speckVoxels) + " voxels were dropped");
  }
  const std::size_t unsupported = removeUnsupportedPieces(mesh, labels, label);
  if (unsupported)
  {
    warnings.push_back(std::to_string(unsupported) +
                       " mesh pieces that enclose none of the label's voxels (or cavities that "
                       "enclose only its own) were dropped");
  }
  return mesh;
}

} // namespace gravida
