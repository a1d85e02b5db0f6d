// Closed tissue surfaces from a label map (seed 001, section 3.1), all tissues at once:
//   mls    point-normal sampling of each tissue's boundary, PCA normals, Plane Fit Criterion
//          outlier removal and MLS smoothing, then the implicit point set surface of every
//          tissue meshed at once (PartitionMesher: one grid, a narrow band, marching cubes).
//          Neighbouring tissues share one partition of space (a point belongs to the tissue whose
//          MLS function is lowest), so their meshes share vertices on common interfaces and
//          never overlap.
//   mc     direct marching cubes (flying edges) of each label's binary mask: the staircase.
//   slicer the 3D Slicer closed-surface chain: discrete flying edges in voxel index space,
//          windowed-sinc smoothing (factor 0.5: pass band 0.01, 40 iterations, normalised
//          coordinates), then to world.
//   poisson the same filtered samples, each tissue on its own, by CGAL's Poisson reconstruction
//          (PoissonSurface), which bridges large holes in the sampling with a smooth patch.
//          With mls, a tissue whose MLS mesh leaves a hole wider than `holeThreshold` without
//          samples (a side cut by the field of view) is meshed by Poisson automatically.
// Meshes are in LPS millimetres, closed, manifold and outward-oriented.
#pragma once

#include "ImageVolume.h"
#include "Progress.h"
#include "TriangleMesh.h"

#include <string>
#include <vector>

namespace gravida
{

enum class ReconstructionMethod
{
  MLS,
  MarchingCubes,
  Slicer,
  Poisson
};

/// The local fit of the MLS surface: the plane of seed 001, or the algebraic sphere of APSS,
/// which keeps small curved structures (eyes, spine) from shrinking.
enum class MlsFit
{
  Plane,
  Sphere
};

std::string toString(ReconstructionMethod m);
/// The method named by toString; throws std::invalid_argument for another name.
ReconstructionMethod reconstructionMethod(const std::string& name);
/// "sphere" or "plane".
std::string toString(MlsFit f);
/// The fit named by toString; throws std::invalid_argument for another name.
MlsFit mlsFit(const std::string& name);

struct ReconstructionOptions
{
  ReconstructionMethod method = ReconstructionMethod::MLS;
  MlsFit fit = MlsFit::Sphere;
  double resolution = 0;       ///< marching grid (mm); 0: the finest voxel spacing
  int neighbours = 0;          ///< k of the PCA normals; 0: 50 for isotropic voxels up to 120
  double support = 0;          ///< MLS support h (mm); 0: 1.6 x the coarsest spacing, at least 2.5 x the finest
  double outlierThreshold = 0; ///< final Plane Fit Criterion bound (mm); 0: 0.6 x coarsest spacing
  std::size_t speckVoxels = 8; ///< connected pieces of a label smaller than this are specks
  /// Plane Fit Criterion passes of the outlier removal (seed 001: 3); 0 skips it.
  int outlierIterations = 3;
  /// The PCA normals are estimated on the raw samples and, by default, again after the outlier
  /// removal and after the smoothing projection (seed 001: after each major step). The later two
  /// passes can be skipped for speed (costs and gains in docs/reconstruction.md).
  bool normalsAfterOutliers = true;
  bool normalsAfterSmoothing = true;
  /// mls only: a tissue whose MLS mesh bridges a hole in its sampling wider than this (mm) is
  /// meshed by Poisson instead; 0: 2 x the support, at least 10 mm; infinity: never.
  double holeThreshold = 0;
  /// mls only: a locally adapted support for the meshing. Where a tissue is thinner than the
  /// support (a lateral ventricle, a thin fluid gap), each sample's support shrinks to 0.9 x the
  /// distance to the nearest of the tissue's samples facing the other way, never below the
  /// coarsest voxel spacing. Keeps thin slabs from thickening; splits some thin limbs and gaps
  /// (figures in docs/reconstruction.md).
  bool adaptiveSupport = false;
  /// mls only: pieces of the partition's node labelling smaller than a speck (26-connected grid
  /// nodes of one tissue, or of the background, holding less than speckVoxels voxels' volume)
  /// are given to the tissue around them before contouring, so that no bubble or splinter where
  /// tissues meet becomes a mesh piece, nor the hole a dropped piece would leave.
  bool removePartitionPieces = true;
  /// mls only: a point may belong only to a tissue (or the background) whose voxels' boxes,
  /// grown by `boundReach` voxels (`boundReachThick` along an axis more than 1.5 x coarser than
  /// the finest, the slices of 1 x 1 x 4 mm MRI), hold it; a tissue's function is at least the
  /// distance to that grown region's wall, so that the surfaces keep to the cells where their
  /// label meets another (no fins, frills or long flat ends between slices beyond them).
  bool boundByLabelMap = true;
  /// voxels, 0-0.5: 0.49, just short of the neighbouring voxel centre (at 0.5 the wall falls on
  /// the nodes of a marching grid aligned with the voxels, and the contour runs through them)
  double boundReach = 0.49;
  double boundReachThick = 0.3125; ///< voxels, 0-0.5 (at 4 mm slices: 1.25 mm beyond the face)
};

/// Fills the automatic (zero) options from the label map's spacing; throws std::invalid_argument
/// for a support smaller than the voxel size or a negative value.
ReconstructionOptions resolvedOptions(const ReconstructionOptions& options, const ImageGeometry& grid);

/// The label map's bound per index axis (voxels): boundReachThick along an axis more than 1.5 x
/// coarser than the finest, boundReach along the others.
Eigen::Vector3d boundReachPerAxis(const ReconstructionOptions& o, const ImageGeometry& grid);

struct TissueSurface
{
  LabelValue label = 0;
  TriangleMesh mesh;
  std::string method;       ///< the method that made the mesh: mls, poisson, mc, slicer
  std::string methodReason; ///< "requested", or "automatic: hole of 23.0 mm (threshold 12.8 mm)"
  /// mls and poisson: the diameter of the largest disc of the MLS mesh (of the Poisson mesh when
  /// poisson was requested) with no sample, i.e. twice the largest vertex-to-sample distance.
  double largestHole = 0;
  std::size_t samples = 0;
  std::size_t outliers = 0; ///< removed by the filter: Plane Fit Criterion, or too few neighbours
  std::size_t specks = 0;   ///< connected pieces below the speck size, relabelled
  double labelVolume = 0;   ///< mm^3, voxels x voxel volume (after speck removal)
  double meshVolume = 0;    ///< mm^3 enclosed by the mesh
  bool closed = false;
  std::size_t components = 0;
  double secondsSampling = 0, secondsNormals = 0, secondsFiltering = 0, secondsMeshing = 0;
  std::vector<std::string> warnings;
};

/// Removes the pieces (connected components) of `label`'s mesh that the segmentation does not
/// support: an outer surface that encloses none of the label's voxel centres, or a cavity that
/// encloses only the label's own. On a jagged segmentation the implicit function can close a
/// bubble of fluid inside a thin layer of skin; no fluid voxel lies in it. Pieces enclosing
/// UnsupportedPieceVoxels voxels or more are kept without looking. Returns how many were removed.
constexpr double UnsupportedPieceVoxels = 10000;
std::size_t removeUnsupportedPieces(TriangleMesh& mesh, const LabelMap& labels, LabelValue label);

/// Reconstructs the given labels (every non-zero label present when empty). A label absent from
/// the map, or one that has too few samples for a surface, gives a warning and no mesh.
std::vector<TissueSurface> reconstructTissues(const LabelMap& labels, std::vector<LabelValue> which,
  const ReconstructionOptions& options, const ProgressCallback& progress = {});

} // namespace gravida
