// The options of the reconstruction: method and fit names, and the automatic values.
#include "TissueReconstruction.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace gravida
{

std::string toString(ReconstructionMethod m)
{
  switch (m)
  {
  case ReconstructionMethod::MLS:
    return "mls";
  case ReconstructionMethod::Poisson:
    return "poisson";
  case ReconstructionMethod::MarchingCubes:
    return "mc";
  default:
    return "slicer";
  }
}

ReconstructionMethod reconstructionMethod(const std::string& name)
{
  for (ReconstructionMethod m : { ReconstructionMethod::MLS,
         ReconstructionMethod::MarchingCubes,
         ReconstructionMethod::Slicer,
         ReconstructionMethod::Poisson })
  {
    if (toString(m) == name)
    {
      return m;
    }
  }
  throw std::invalid_argument(
    "reconstruction method '" + name + "' is not mls, poisson, mc or slicer");
}

std::string toString(MlsFit f)
{
  return f == MlsFit::Sphere ? "sphere" : "plane";
}

MlsFit mlsFit(const std::string& name)
{
  for (MlsFit f : { MlsFit::Sphere, MlsFit::Plane })
  {
    if (toString(f) == name)
    {
      return f;
    }
  }
  throw std::invalid_argument("MLS fit '" + name + "' is not sphere or plane");
}

ReconstructionOptions resolvedOptions(const ReconstructionOptions& options,
  const ImageGeometry& grid)
{
  ReconstructionOptions o = options;
  const double finest = grid.spacing.minCoeff();
  const double coarsest = grid.spacing.maxCoeff();
  if (o.resolution < 0 || o.support < 0 || o.outlierThreshold < 0 || o.neighbours < 0 || o.outlierIterations < 0 ||
      o.holeThreshold < 0)
  {
    throw std::invalid_argument("reconstruction parameters must not be negative");
  }
  if (o.resolution == 0)
  {
    o.resolution = finest;
  }
  if (o.neighbours == 0)
  {
    // Anisotropic sampling needs larger neighbourhoods (seed 001: k in [50, 120]).
    o.neighbours =
      static_cast<int>(std::clamp(50.0 + 70.0 * (coarsest / finest - 1.0) / 3.0, 50.0, 120.0));
  }
  if (o.support == 0)
  {
    // 1.6 slices across the slices of MRI (6.4 mm at 1 x 1 x 4 mm); on fine isotropic grids
    // (ultrasound, 0.6 mm) 1.6 voxels hold too few samples to smooth the staircase and a
    // voxel's jitter, so at least 2.5 voxels: 1.5 mm there (figures in docs/reconstruction.md).
    o.support = std::max(1.6 * coarsest, 2.5 * finest);
  }
  if (o.outlierThreshold == 0)
  {
    // The staircase of the slices puts honest samples up to half a slice off the surface.
    o.outlierThreshold = 0.6 * coarsest;
  }
  if (o.holeThreshold == 0)
  {
    // A hole wider than the support's diameter has a middle that no sample's fit reaches. At
    // fine spacings (ultrasound, h ~ 1 mm) intact samplings still show gaps of 3-4 mm, which the
    // label map patches at voxel scale: holes under 10 mm stay with MLS.
    o.holeThreshold = std::max(2.0 * o.support, 10.0);
  }
  if (o.boundReach > 0.5 || o.boundReachThick > 0.5 || o.boundReach < 0 || o.boundReachThick < 0)
  {
    throw std::invalid_argument("the label map's bound reaches " + std::to_string(o.boundReach) + " / " +
                                std::to_string(o.boundReachThick) +
                                " voxels beyond a tissue's voxels: it must lie between 0 and 0.5");
  }
  if (o.support < coarsest)
  {
    throw std::invalid_argument("the MLS support " + std::to_string(o.support) +
                                " mm is smaller than the voxel size " + std::to_string(coarsest) +
                                " mm: the samples of neighbouring slices would not see each other");
  }
  return o;
}

Eigen::Vector3d boundReachPerAxis(const ReconstructionOptions& o, const ImageGeometry& grid)
{
  Eigen::Vector3d reach;
  for (int d = 0; d < 3; ++d)
  {
    reach[d] = grid.spacing[d] > 1.5 * grid.spacing.minCoeff() ? o.boundReachThick : o.boundReach;
  }
  return reach;
}

} // namespace gravida
