// The MLS projection operator and point set surface of seed 001 (section 3.1), after Alexa et
// al. and the simplified operator of Adamson & Alexa: with Wendland's compactly supported weight
//   w(t) = (1 - t/h)^4 (4 t/h + 1) for t <= h, 0 beyond,
// the weighted centroid c(q) and weighted normal n(q) of the samples near q define a plane;
// Pi(q) = q - <q - c(q), n(q)> n(q) projects onto it; iterating Pi (at most 5 times, or until a
// step is shorter than epsilon) converges to the point set surface, whose implicit form is
//   f(q) = n(q)^T (q - c(q)).
#pragma once

#include "PointCloudIndex.h"

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace gravida
{

/// Wendland's kernel of support h.
inline double wendlandWeight(double t, double h)
{
  if (t >= h)
  {
    return 0.0;
  }
  const double u = 1.0 - t / h;
  const double u2 = u * u;
  return u2 * u2 * (4.0 * t / h + 1.0);
}

class MlsSurface
{
public:
  /// points and normals must outlive the surface; normals are unit and oriented outwards.
  MlsSurface(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& normals,
    double support, bool sphereFit = false);
  /// The same on a kD-tree already built over `points` (shared, so that the steps of the filter
  /// that see the same points build it once).
  MlsSurface(const std::vector<Eigen::Vector3d>& points,
    const std::vector<Eigen::Vector3d>& normals,
    double support,
    bool sphereFit,
    std::shared_ptr<const PointCloudIndex> index);

  struct Plane
  {
    Eigen::Vector3d center{ 0, 0, 0 };
    Eigen::Vector3d normal{ 0, 0, 1 };
    double weight = 0; ///< sum of weights
    int count = 0;     ///< samples with non-zero weight
  };
  /// The weighted plane at q; false when no sample lies within the support. `exclude` leaves one
  /// sample out (for the plane fit criterion).
  bool plane(const Eigen::Vector3d& q, Plane& out, std::ptrdiff_t exclude = -1) const;
  /// Pi^infinity(q): at most `iterations` projections, stopping when a step is below epsilon.
  /// With the sphere fit, each step projects onto the algebraic sphere (APSS) instead.
  Eigen::Vector3d project(const Eigen::Vector3d& q, int iterations = 5, double epsilon = 1e-4) const;
  /// f(q) = n(q)^T (q - c(q)); `supported` is false (and the value meaningless) without samples.
  double implicit(const Eigen::Vector3d& q, bool& supported) const;

  double support() const { return H; }
  /// Samples count in a plane only if their normal is within acos(SheetCosine) of the nearest
  /// sample's: one side of a thin sheet at a time.
  static constexpr double SheetCosine = 0.2;
  const PointCloudIndex& index() const { return *Index; }

private:
  /// plane() on the samples `found` within the support of q, as (index, squared distance).
  bool planeFrom(const std::vector<std::pair<std::size_t, double>>& found,
    Plane& out,
    std::ptrdiff_t exclude = -1) const;

  const std::vector<Eigen::Vector3d>& Points;
  const std::vector<Eigen::Vector3d>& Normals;
  double H;
  bool SphereFit;
  std::shared_ptr<const PointCloudIndex> Index;
};

/// PCA normals, parallel. For each sample:
/// - its side: the vote of the orientations (seed 001: the direction towards the dilated
///   boundary) of its OrientationVoters nearest samples, nearer ones weighing more (Wendland
///   weights out to 1.5 x the farthest voter's distance). Not the sample's own orientation alone:
///   on a jagged hand segmentation a voxel cut off by a flipped neighbour has a face whose
///   direction to the dilated boundary points into the tissue, and its sample alone would get the
///   normal of the wrong side (bubbles on the surface); and not all k, whose far ones may lie on
///   the other side of a thin limb or plate;
/// - its normal: the eigenvector of the smallest eigenvalue of the covariance of those of the k
///   nearest samples that face this side (SheetOrientation), with the sign of the side. The
///   other sheet of a plate or limb thinner than the neighbourhood would tilt the plane.
constexpr std::size_t OrientationVoters = 24;
/// Neighbours whose orientation makes a cosine below this with the sample's side are on
/// another sheet and left out of its covariance.
constexpr double SheetOrientation = -0.5;
std::vector<Eigen::Vector3d> estimatePcaNormals(const std::vector<Eigen::Vector3d>& points,
  const std::vector<Eigen::Vector3d>& orientation, int k);
/// The same with a kD-tree already built over `points`.
std::vector<Eigen::Vector3d> estimatePcaNormals(const std::vector<Eigen::Vector3d>& points,
  const std::vector<Eigen::Vector3d>& orientation,
  int k,
  const PointCloudIndex& index);

struct MlsFilterOptions
{
  double support = 6.0;        ///< h of the smoothing projection (mm)
  bool sphereFit = true;       ///< APSS projection for the smoothing (plane: seed 001)
  double outlierThreshold = 0.5; ///< final Plane Fit Criterion bound (mm)
  int outlierIterations = 3;   ///< seed 001: "the number of iterations can be fixed to 3"
  int minNeighbours = 8;       ///< samples with fewer neighbours within h are outliers
  int normalNeighbours = 60;   ///< k of the PCA normals, re-estimated after each step
  bool normalsAfterOutliers = true;  ///< re-estimate the normals after the outlier removal
  bool normalsAfterSmoothing = true; ///< re-estimate the normals after the smoothing projection
};

struct MlsFilterReport
{
  std::size_t outliers = 0;
  std::size_t isolated = 0;
};

/// Outlier removal with the Plane Fit Criterion (Weirich et al.: the distance of a sample to the
/// MLS plane of its neighbours, itself left out), iterated with a quadratically decreasing bound
/// down to the threshold (Bradley et al.), then MLS smoothing (every sample projected onto the
/// point set surface it defines). Normals are re-estimated after each step.
MlsFilterReport filterPointSet(std::vector<Eigen::Vector3d>& points, std::vector<Eigen::Vector3d>& normals,
  const MlsFilterOptions& options);
/// The same, given a kD-tree built over `points` as they come in (it is not used after the
/// points change). With `tags` (one per point), the tags of the points kept are kept alongside;
/// points tagged negative are context (they take part, but are not counted in the report).
MlsFilterReport filterPointSet(std::vector<Eigen::Vector3d>& points,
  std::vector<Eigen::Vector3d>& normals,
  const MlsFilterOptions& options,
  std::shared_ptr<const PointCloudIndex> index,
  std::vector<int>* tags = nullptr);

} // namespace gravida
