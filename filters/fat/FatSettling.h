// The fat layer under gravity (seed 000 section 3.4): its tetrahedra (FatVolume.h) as a
// corotational linear FEM (CorotationalTetrahedronFem.h), the inner surface attached to the body
// and the no-fat marks held, gravity along the posture's vertical, settled to equilibrium with the
// physics engine's quasi-static solver (ImplicitEulerSolver::settle).
//
// Material defaults: E = 3.25 kPa, the mean modulus of normal fat over 169 ex-vivo samples in
// Samani, Zubovits & Plewes, "Elastic moduli of normal and pathological human breast tissues",
// Phys. Med. Biol. 52:1565-1576, 2007 (3.25 +/- 0.91 kPa); nu = 0.45 (nearly incompressible, as
// the abdominal lattice, docs/physics.md); density 911 kg/m^3, the tissue table's subcutaneous fat
// (IT'IS database, resources/gravida-tissue-properties.csv).
#pragma once

#include "FatVolume.h"
#include "HexahedronElement.h"
#include "ImplicitEulerSolver.h"
#include "PostureSimulation.h"
#include "Progress.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace gravida
{

/// Gravity (mm/s^2) in the body's LPS frame: standing, down is -z; supine (lying on the back),
/// down is +y, towards the back.
Eigen::Vector3d gravityInPosture(Posture posture);

struct FatSettleOptions
{
  ElasticMaterial material{ 3.25, 0.45 };
  double density = 911e-9;                      ///< kg/mm^3 (911 kg/m^3)
  Eigen::Vector3d gravity{ 0, 0, -9810 };       ///< mm/s^2
  ImplicitEulerOptions solver = defaultSolver(); ///< the quasi-static steps' linear solves
  SettleOptions settle = defaultSettle();
  /// Throws std::invalid_argument naming the parameter.
  void validate() const;

  static ImplicitEulerOptions defaultSolver();
  static SettleOptions defaultSettle();
};

struct FatSettleResult
{
  std::vector<Eigen::Vector3d> points; ///< the layer's nodes after settling (same order)
  SettleResult settle;
  std::size_t fixedNodes = 0;
  std::size_t invertedTetrahedra = 0;
  double maxDisplacement = 0;                                 ///< mm
  Eigen::Vector3d centroidBefore{ 0, 0, 0 }, centroidShift{ 0, 0, 0 }; ///< volume-weighted, mm
  double seconds = 0;
};

/// The volume-weighted centroid of a layer's tetrahedra at the given node positions (mm).
Eigen::Vector3d layerCentroid(const std::vector<Eigen::Vector3d>& points,
  const std::vector<std::array<int, 4>>& tetrahedra);

/// Settles `layer` under gravity: its inner-surface nodes fixed, and the outer node of every skin
/// vertex flagged in `noFat` (one flag per skin vertex, or empty). Throws std::invalid_argument
/// for bad options or an empty layer, SimulationDiverged when the solver diverges.
FatSettleResult settleFatLayer(const FatVolume& layer,
  const std::vector<std::uint8_t>& noFat,
  const FatSettleOptions& options = {},
  const ProgressCallback& progress = {});

} // namespace gravida
