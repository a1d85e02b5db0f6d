// The field of view of a label map as a signed distance: the partition caps tissues cut by the
// image border with its planes.
#pragma once

#include "ImageVolume.h"

#include <Eigen/Core>

#include <algorithm>

namespace gravida
{

// Signed distance (mm) to the field of view, the box of the voxels' extents: negative inside.
// Where the image border cuts a tissue nothing is known beyond it, so every surface is closed
// by the border planes (a flat cap) instead of a guess that leaves the image.
class FieldOfView
{
public:
  explicit FieldOfView(const ImageGeometry& g)
    : Origin(g.origin)
    , ToIndex(g.indexToWorldMatrix().inverse())
    , Spacing(g.spacing)
  {
    for (int d = 0; d < 3; ++d)
    {
      Last[d] = g.size[d] - 0.5;
    }
  }
  double distance(const Eigen::Vector3d& q) const
  {
    const Eigen::Vector3d ijk = ToIndex * (q - Origin);
    Eigen::Vector3d d;
    for (int a = 0; a < 3; ++a)
    {
      d[a] = Spacing[a] * std::max(-0.5 - ijk[a], ijk[a] - Last[a]);
    }
    const double outside = d.cwiseMax(0.0).norm();
    return outside > 0 ? outside : d.maxCoeff();
  }

private:
  Eigen::Vector3d Origin;
  Eigen::Matrix3d ToIndex;
  Eigen::Vector3d Spacing, Last;
};

} // namespace gravida
