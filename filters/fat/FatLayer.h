// The fat stage as one library call (seed 000 sections 3.3-3.4), what `gravida fat` and the
// workstation run: the strokes sculpted on the skin with the no-fat marks held (FatBrush.h), the
// layer between the original and the sculpted skin tetrahedralised (FatVolume.h) and, on request,
// settled under gravity (FatSettling.h). Plain data in, plain data out.
#pragma once

#include "FatBrush.h"
#include "FatSettling.h"
#include "FatVolume.h"
#include "Progress.h"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace gravida
{

struct FatLayerOptions
{
  /// mm: how far from a no-fat line a vertex is held (0: half the mean edge length).
  double markReach = 0;
  FatVolumeOptions volume;
  bool settle = false;
  FatSettleOptions settling;
  /// Moves points of the body's frame with a deformation of the body (the standing posture's
  /// lattice, standFatLayerWithModel): applied to the skins and to the layer's nodes after
  /// sculpting and before settling, so that the abdominal wall and the fat move together. The
  /// moved layer is the fat's rest shape. Empty: nothing moves.
  std::function<void(std::vector<Eigen::Vector3d>& points)> carry;
};

struct FatLayerResult
{
  TriangleMesh inner; ///< the original skin
  /// the sculpted skin (settled when asked): the same points moved, with the layer's bridges
  /// under no-fat lines across it (FatVolume::bridged)
  TriangleMesh outer;
  std::vector<double> thickness;  ///< per skin vertex, |outer - inner| (mm)
  std::vector<std::uint8_t> noFat; ///< per skin vertex
  FatVolume volume;                ///< the tetrahedra at rest (the sculpted shape)
  std::vector<Eigen::Vector3d> points; ///< the tetrahedra's nodes, settled when asked
  std::optional<FatSettleResult> settled;
  double betweenVolume = 0; ///< mm^3, the volume between the skins before settling (carried)
  std::size_t applications = 0, markedVertices = 0;
  std::vector<std::string> warnings;
};

/// Thrown for a stroke point farther from the skin than the stroke's radius, naming it
/// ("strokes[1].points[4]").
class FatStrokeError : public std::invalid_argument
{
public:
  using std::invalid_argument::invalid_argument;
};

/// Runs the stage on `skin`. With options.carry, `inner`, `outer`, the layer's rest nodes and the
/// figures are those of the carried (moved) shape. Throws FatStrokeError, std::invalid_argument (bad options, a bad
/// skin), FatVolumeError (TetGen), SimulationDiverged.
FatLayerResult buildFatLayer(const TriangleMesh& skin,
  const std::vector<FatStroke>& strokes,
  const NoFatMarks& marks,
  const FatLayerOptions& options = {},
  const ProgressCallback& progress = {});

} // namespace gravida
