// The fat layer as a volume (seed 000 section 3.4): the region between the original skin (inner)
// and the sculpted skin (outer, the same points moved, the same triangles; FatBrush.h) closed and
// tetrahedralised with TetGen (Si 2015, "TetGen, a Delaunay-based quality tetrahedral mesh
// generator", ACM TOMS 41(2)), where the seed used isosurface stuffing.
//
// The closed surface: every skin triangle with at least one vertex thicker than `minThickness`
// (|outer - inner| per vertex) appears twice, once on the inner points and once on the outer; a
// vertex at most `minThickness` thick is one point shared by both (skin and fat meet there: the
// rim of a pocket, a no-fat mark), so the two sheets close on each other without walls. Only on
// the layer's rim, though: a thin vertex inside it (a no-fat line across the layer) would pinch
// the layer into pockets touching along an edge (not a manifold), and gets a thin bridge of fat
// instead (FatVolume::bridgedPoints). Where an
// open skin's own border crosses the layer, a wall joins the sheets. TetGen meshes it with the
// boundary kept as given (-Y: no Steiner points on either surface, so the layer conforms to the
// body node for node) and its quality refinement inside (-q radius-edge / dihedral bounds).
//
// The layer tapers to nothing at its rim: the elements there are flat wedges whatever the mesher,
// and the quality figures (minimum dihedral angle, largest radius-edge ratio) say so.
#pragma once

#include "TriangleMesh.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace gravida
{

/// mm of fat under a no-fat vertex inside the layer (FatVolume::bridged): a tenth of a
/// millimetre, so that the layer's surface is a manifold where a no-fat line crosses it.
constexpr double BridgeThickness = 0.1;

struct FatVolumeOptions
{
  /// mm: a vertex at most this thick is where skin and fat meet (one point for both surfaces on
  /// the layer's rim; a bridge inside it).
  double minThickness = 0.05;
  /// TetGen -q, the quality refinement (Steiner points inside the layer); false: none.
  bool refine = true;
  /// TetGen -q: the radius-edge ratio bound of the refinement (> 1; TetGen's default is 2).
  double radiusEdgeRatio = 2.0;
  /// TetGen -q: the minimum dihedral angle asked of the refinement (degrees, 0: none).
  double minDihedralDegrees = 0;
  /// TetGen -a: the largest tetrahedron (mm^3); 0 leaves it to the quality bound.
  double maxVolume = 0;
  /// Throws std::invalid_argument naming the option.
  void validate() const;
};

struct FatVolume
{
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<int, 4>> tetrahedra; ///< positively oriented
  /// Per skin vertex: the node of its inner point and of its outer point (the same node where the
  /// vertex is at most minThickness thick on the layer's rim), -1 when the vertex is not in the
  /// layer.
  std::vector<int> innerNode, outerNode;
  /// Per node: 1 on the inner surface (the skin: attached to the body), 2 on the outer surface
  /// only, 0 inside (a Steiner point of the refinement).
  std::vector<std::uint8_t> surface;
  std::size_t steinerPoints = 0;
  /// Skin vertices at most minThickness thick inside the layer (not on its rim: a no-fat line or
  /// point across it) given a bridge of BridgeThickness so that the layer does not pinch; their
  /// outer node lies that far out along the skin's normal. Per skin vertex (1: bridged), and how
  /// many.
  std::vector<std::uint8_t> bridged;
  std::size_t bridgedPoints = 0;
  double tetrahedraVolume = 0; ///< mm^3
  double enclosedVolume = 0;   ///< mm^3, of the closed surface given to TetGen
  double minDihedralDegrees = 0;
  double maxRadiusEdgeRatio = 0;
  bool empty() const { return tetrahedra.empty(); }
};

/// Thrown when TetGen cannot mesh the layer (a sculpted skin that crosses itself or the body),
/// with TetGen's reason.
class FatVolumeError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// A FatVolumeError whose cause is the skin itself (it crosses itself under the layer), not the
/// sculpting.
class FatSkinError : public FatVolumeError
{
public:
  using FatVolumeError::FatVolumeError;
};

/// Volume between two skins of the same triangles (outer minus inner, mm^3), by the divergence
/// theorem (signedVolume): the fat added, exact for closed skins and for open ones whose border
/// does not move.
double volumeBetweenSkins(const TriangleMesh& inner, const TriangleMesh& outer);

/// Tetrahedralises the layer between `inner` and `outer` (same point count and order, same
/// triangles). Throws std::invalid_argument for mismatched meshes or bad options, FatVolumeError
/// when TetGen fails. An empty result when no vertex is thicker than minThickness.
FatVolume buildFatVolume(const TriangleMesh& inner,
  const TriangleMesh& outer,
  const FatVolumeOptions& options = {});

/// Recomputes tetrahedraVolume (signed), minDihedralDegrees and maxRadiusEdgeRatio at the layer's
/// current points (after they moved); returns how many tetrahedra are not positively oriented.
std::size_t measureFatVolume(FatVolume& volume);

/// The smallest dihedral angle (degrees) and the radius-edge ratio (circumradius over shortest
/// edge; 0.612 for the regular tetrahedron) of a tetrahedron.
double tetrahedronMinDihedralDegrees(const std::array<Eigen::Vector3d, 4>& p);
double tetrahedronRadiusEdgeRatio(const std::array<Eigen::Vector3d, 4>& p);

} // namespace gravida
