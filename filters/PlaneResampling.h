// Sampling a voxel image on a plane in the world (LPS mm), whatever the image's direction matrix:
// the slice views of an oblique acquisition show true axial, coronal and sagittal planes.
//
// A PlaneGrid is a rectangle of nu x nv pixel centres, origin + i du u + j dv v. Each pixel centre
// is taken into the image's continuous index space (ImageGeometry::worldToIndex, done
// incrementally) and sampled there: nearest voxel (labels, and intensities shown voxel by voxel)
// or trilinear. A pixel whose centre falls outside the voxel grid (beyond half a voxel of the
// outer voxel centres) gets the `outside` value.
#pragma once

#include "ImageVolume.h"

#include <Eigen/Core>
#include <Eigen/Geometry> // cross()

#include <vector>

namespace gravida
{

struct PlaneGrid
{
  Eigen::Vector3d origin{ 0, 0, 0 }; ///< world position of pixel (0, 0)'s centre
  Eigen::Vector3d u{ 1, 0, 0 };      ///< unit direction of the first pixel index
  Eigen::Vector3d v{ 0, 1, 0 };      ///< unit direction of the second, orthogonal to u
  double du = 1, dv = 1;             ///< pixel spacing (mm)
  int nu = 0, nv = 0;                ///< pixels

  Eigen::Vector3d normal() const { return u.cross(v); }
  Eigen::Vector3d pixelToWorld(double i, double j) const
  {
    return origin + i * du * u + j * dv * v;
  }
  /// Continuous pixel coordinates of the world point's projection on the plane.
  Eigen::Vector2d worldToPixel(const Eigen::Vector3d& p) const
  {
    const Eigen::Vector3d d = p - origin;
    return { d.dot(u) / du, d.dot(v) / dv };
  }
  std::size_t pixelCount() const { return std::size_t(nu) * std::size_t(nv); }
};

enum class Interpolation
{
  Nearest,
  Linear
};

/// Pixel (i, j) goes to out[i + nu * j]; `out` is resized.
void resamplePlane(const LabelMap& image,
  const PlaneGrid& grid,
  std::vector<LabelValue>& out,
  LabelValue outside = 0);
void resamplePlane(const IntensityImage& image,
  const PlaneGrid& grid,
  Interpolation interpolation,
  std::vector<float>& out,
  float outside = 0);

/// `labels` on the voxel grid `onto` (nearest voxel at each of its voxel centres, 0 outside),
/// slice by slice through resamplePlane: a segmentation made on another grid of the same space
/// (an atlas of 182 x 218 x 182 voxels over a T1 of 181 x 217 x 181) drawn voxel by voxel over an
/// image.
LabelMap resampleOnto(const LabelMap& labels, const ImageGeometry& onto);

} // namespace gravida
