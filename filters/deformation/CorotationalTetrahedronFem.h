// Linear tetrahedral corotational FEM (the fat layer's mechanics, seed 000 section 3.4; Müller &
// Gross 2004, "Interactive virtual materials"; SOFA's TetrahedronFEMForceField, method "polar"):
// every element keeps its rest stiffness K_e = V_e B_e^T C B_e (constant strain) and, at each
// evaluation, the rotation R of its deformation gradient F = D_s D_m^-1 (polar decomposition,
// HexahedronElement.h) is factored out of the displacement:
//
//   f_e = -R K_e (R^T (x_e - c) - (X_e - C)),   tangent K_t,e = R K_e R^T,
//
// c and C the element's current and rest centroids. Rigid motions give no force however large
// the rotation; small deformations give linear elasticity. The tangent omits the derivative of R,
// as the hexahedral field (CorotationalHexahedronFem.h) and SOFA do.
//
// Evaluated colour by colour in parallel (ElementColouring.h), as the hexahedral field.
#pragma once

#include "ForceField.h"
#include "HexahedronElement.h"

#include <Eigen/StdVector>

#include <array>
#include <cstdint>
#include <vector>

namespace gravida
{

using TetrahedronStiffness = Eigen::Matrix<double, 12, 12>;

/// The 12 x 12 stiffness of a linear tetrahedron at rest (f = -K u), exact. Throws
/// std::invalid_argument for a degenerate or inverted element (non-positive volume).
TetrahedronStiffness tetrahedronStiffness(const std::array<Eigen::Vector3d, 4>& rest,
  const ElasticMaterial& material);

/// Signed volume (positive when (p1 - p0, p2 - p0, p3 - p0) is right-handed).
double tetrahedronVolume(const Eigen::Vector3d& p0,
  const Eigen::Vector3d& p1,
  const Eigen::Vector3d& p2,
  const Eigen::Vector3d& p3);

class CorotationalTetrahedronFem : public ForceField
{
public:
  /// `cells`: 4 node indices each into `restNodes`, positively oriented. `materials`: one for all
  /// cells or one per cell. Throws std::invalid_argument for a bad index, a degenerate or inverted
  /// cell, a bad material (naming the cell) or mismatched sizes.
  CorotationalTetrahedronFem(const std::vector<Eigen::Vector3d>& restNodes,
    std::vector<std::array<int, 4>> cells,
    const std::vector<ElasticMaterial>& materials);

  void collectPattern(std::vector<std::pair<int, int>>& pairs) const override;
  void update(const Eigen::VectorXd& positions) override;
  void addForce(Eigen::VectorXd& forces) const override;
  void addStiffness(SparseBlockMatrix& matrix, double factor) const override;
  /// Sum over cells of 1/2 u^T K u, u the corotated displacement.
  double potentialEnergy() const override;

  std::size_t cellCount() const { return Cells.size(); }
  const Eigen::Matrix3d& rotation(std::size_t e) const { return Rotations[e]; }
  double restVolume(std::size_t e) const { return RestVolumes[e]; }
  /// Cells whose current signed volume is not positive, at the last update().
  std::size_t invertedCells() const { return Inverted; }
  std::size_t colours() const { return ColourStart.size() - 1; }

private:
  std::vector<std::array<int, 4>> Cells;
  std::vector<Eigen::Matrix<double, 12, 1>> RestLocal; // rest nodes about the rest centroid
  std::vector<Eigen::Matrix3d> RestInverse;            // D_m^-1
  std::vector<double> RestVolumes;
  std::vector<TetrahedronStiffness, Eigen::aligned_allocator<TetrahedronStiffness>> Stiffness;
  std::vector<int> ColourOrder, ColourStart;
  std::vector<Eigen::Matrix3d> Rotations;
  std::vector<Eigen::Matrix<double, 12, 1>> Displacements;
  std::size_t Inverted = 0;
  mutable std::vector<std::array<int, 16>> Slots;
  mutable std::uint64_t SlotsPattern = 0;
};

} // namespace gravida
