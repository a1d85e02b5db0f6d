#include "CorotationalHexahedronFem.h"

#include "ElementColouring.h"
#include "SparseBlockMatrix.h"

#include <vtkSMPTools.h>

#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>

namespace gravida
{

CorotationalHexahedronFem::CorotationalHexahedronFem(const std::vector<Eigen::Vector3d>& restNodes,
  std::vector<std::array<int, 8>> cells,
  const std::vector<ElasticMaterial>& materials,
  std::vector<double> scales,
  HexahedronFormulation formulation)
  : Formulation(formulation)
  , Cells(std::move(cells))
  , Scales(std::move(scales))
{
  const std::size_t n = Cells.size();
  if (materials.size() != 1 && materials.size() != n)
  {
    throw std::invalid_argument("hexahedral FEM: " + std::to_string(materials.size()) +
                                " materials for " + std::to_string(n) +
                                " cells (give one, or one per cell)");
  }
  if (Scales.empty())
  {
    Scales.assign(n, 1.0);
  }
  if (Scales.size() != n)
  {
    throw std::invalid_argument("hexahedral FEM: " + std::to_string(Scales.size()) +
                                " scales for " + std::to_string(n) + " cells");
  }
  RestNodes.resize(n);
  CentreGradients.resize(n);
  StiffnessOf.resize(n);
  // Cells that are translates of one another with the same material share their stiffness (all the
  // full cells of a regular lattice).
  std::map<std::array<long long, 23>, int> distinct;
  for (std::size_t e = 0; e < n; ++e)
  {
    for (int k = 0; k < 8; ++k)
    {
      const int node = Cells[e][std::size_t(k)];
      if (node < 0 || std::size_t(node) >= restNodes.size())
      {
        throw std::invalid_argument("hexahedral FEM: cell " + std::to_string(e) + " names node " +
                                    std::to_string(node) + " of " +
                                    std::to_string(restNodes.size()));
      }
      RestNodes[e][std::size_t(k)] = restNodes[std::size_t(node)];
    }
    if (!(Scales[e] > 0 && Scales[e] <= 1))
    {
      throw std::invalid_argument("hexahedral FEM: the scale of cell " + std::to_string(e) +
                                  " must lie in (0, 1] (got " + std::to_string(Scales[e]) + ")");
    }
    const std::size_t m = materials.size() == 1 ? 0 : e;
    const Eigen::Vector3d& o = RestNodes[e][0];
    const double size = (RestNodes[e][6] - o).norm();
    std::array<long long, 23> key{};
    std::memcpy(&key[0], &materials[m].youngModulus, sizeof(double));
    std::memcpy(&key[22], &materials[m].poissonRatio, sizeof(double));
    for (int k = 1; k < 8; ++k)
    {
      for (int d = 0; d < 3; ++d)
      {
        key[std::size_t(3 * (k - 1) + d + 1)] =
          std::llround((RestNodes[e][std::size_t(k)][d] - o[d]) / (size * 1e-9 + 1e-300));
      }
    }
    try
    {
      CentreGradients[e] = hexahedronCentreShapeGradients(RestNodes[e]);
      auto it = distinct.find(key);
      if (it == distinct.end())
      {
        it = distinct.emplace(key, int(Stiffness.size())).first;
        Stiffness.push_back(hexahedronStiffness(RestNodes[e], materials[m]));
      }
      StiffnessOf[e] = it->second;
    }
    catch (const std::invalid_argument& err)
    {
      throw std::invalid_argument("hexahedral FEM, cell " + std::to_string(e) + ": " + err.what());
    }
  }
  RestCentroids.resize(n);
  for (std::size_t e = 0; e < n; ++e)
  {
    RestCentroids[e].setZero();
    for (const auto& p : RestNodes[e])
    {
      RestCentroids[e] += p / 8;
    }
  }
  colourCells(Cells, restNodes.size(), ColourOrder, ColourStart);
  Rotations.assign(n, Eigen::Matrix3d::Identity());
  Displacements.assign(n, Eigen::Matrix<double, 24, 1>::Zero());
}

void CorotationalHexahedronFem::collectPattern(std::vector<std::pair<int, int>>& pairs) const
{
  for (const auto& c : Cells)
  {
    for (int i = 0; i < 8; ++i)
    {
      for (int j = i + 1; j < 8; ++j)
      {
        pairs.emplace_back(c[std::size_t(i)], c[std::size_t(j)]);
      }
    }
  }
}

void CorotationalHexahedronFem::update(const Eigen::VectorXd& x)
{
  vtkSMPTools::For(0,
    Cells.size(),
    [&](std::size_t b, std::size_t end)
    {
      for (std::size_t e = b; e < end; ++e)
      {
        HexahedronNodes current;
        for (int k = 0; k < 8; ++k)
        {
          current[std::size_t(k)] = x.segment<3>(3 * long(Cells[e][std::size_t(k)]));
        }
        Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
        if (Formulation == HexahedronFormulation::Corotational)
        {
          R = polarRotation(centreDeformationGradient(CentreGradients[e], current));
        }
        Rotations[e] = R;
        // About the centroids: the stiffness ignores translations, and large coordinates (a body
        // a metre above its soles) would only add round-off.
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        for (int k = 0; k < 8; ++k)
        {
          c += current[std::size_t(k)];
        }
        c /= 8;
        for (int k = 0; k < 8; ++k)
        {
          Displacements[e].segment<3>(3 * k) = R.transpose() * (current[std::size_t(k)] - c) -
                                               (RestNodes[e][std::size_t(k)] - RestCentroids[e]);
        }
      }
    });
}

void CorotationalHexahedronFem::addForce(Eigen::VectorXd& forces) const
{
  forEachColour(ColourOrder,
    ColourStart,
    [&](std::size_t e)
    {
      const Eigen::Matrix<double, 24, 1> local =
        Stiffness[std::size_t(StiffnessOf[e])] * Displacements[e];
      const Eigen::Matrix3d& R = Rotations[e];
      for (int k = 0; k < 8; ++k)
      {
        forces.segment<3>(3 * long(Cells[e][std::size_t(k)])) -=
          Scales[e] * (R * local.segment<3>(3 * k));
      }
    });
}

void CorotationalHexahedronFem::addStiffness(SparseBlockMatrix& matrix, double factor) const
{
  if (SlotsPattern != matrix.patternId())
  {
    Slots.resize(Cells.size());
    for (std::size_t e = 0; e < Cells.size(); ++e)
    {
      for (int i = 0; i < 8; ++i)
      {
        for (int j = 0; j < 8; ++j)
        {
          Slots[e][std::size_t(8 * i + j)] =
            matrix.slot(Cells[e][std::size_t(i)], Cells[e][std::size_t(j)]);
        }
      }
    }
    SlotsPattern = matrix.patternId();
  }
  forEachColour(ColourOrder,
    ColourStart,
    [&](std::size_t e)
    {
      const HexahedronStiffness& K = Stiffness[std::size_t(StiffnessOf[e])];
      const Eigen::Matrix3d R = Rotations[e];
      const double s = factor * Scales[e];
      const auto& slots = Slots[e];
      // K is symmetric: block (j, i) is the transpose of block (i, j).
      for (int i = 0; i < 8; ++i)
      {
        for (int j = i; j < 8; ++j)
        {
          const Eigen::Matrix3d B = s * (R * K.block<3, 3>(3 * i, 3 * j) * R.transpose());
          matrix.add(slots[std::size_t(8 * i + j)], B);
          if (j != i)
          {
            matrix.add(slots[std::size_t(8 * j + i)], B.transpose());
          }
        }
      }
    });
}

double CorotationalHexahedronFem::potentialEnergy() const
{
  double e = 0;
  for (std::size_t c = 0; c < Cells.size(); ++c)
  {
    e += 0.5 * Scales[c] *
         Displacements[c].dot(Stiffness[std::size_t(StiffnessOf[c])] * Displacements[c]);
  }
  return e;
}

} // namespace gravida
