#include "CorotationalTetrahedronFem.h"

#include "ElementColouring.h"
#include "SparseBlockMatrix.h"

#include <vtkSMPTools.h>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gravida
{

double tetrahedronVolume(const Eigen::Vector3d& p0,
  const Eigen::Vector3d& p1,
  const Eigen::Vector3d& p2,
  const Eigen::Vector3d& p3)
{
  return (p1 - p0).dot((p2 - p0).cross(p3 - p0)) / 6;
}

TetrahedronStiffness tetrahedronStiffness(const std::array<Eigen::Vector3d, 4>& p,
  const ElasticMaterial& material)
{
  material.validate();
  const double volume = tetrahedronVolume(p[0], p[1], p[2], p[3]);
  const double scale = (p[1] - p[0]).norm() + (p[2] - p[0]).norm() + (p[3] - p[0]).norm();
  if (!(volume > 1e-12 * scale * scale * scale))
  {
    throw std::invalid_argument("the tetrahedron is degenerate or inverted (volume " +
                                std::to_string(volume) + ")");
  }
  Eigen::Matrix3d Dm;
  Dm << p[1] - p[0], p[2] - p[0], p[3] - p[0];
  const Eigen::Matrix3d inv = Dm.inverse();
  // Shape-function gradients: rows of D_m^-1 for nodes 1..3, minus their sum for node 0.
  std::array<Eigen::Vector3d, 4> g;
  for (int i = 0; i < 3; ++i)
  {
    g[std::size_t(i) + 1] = inv.row(i).transpose();
  }
  g[0] = -(g[1] + g[2] + g[3]);
  Eigen::Matrix<double, 6, 12> B = Eigen::Matrix<double, 6, 12>::Zero();
  for (int i = 0; i < 4; ++i)
  {
    const Eigen::Vector3d& d = g[std::size_t(i)];
    B(0, 3 * i) = d.x();
    B(1, 3 * i + 1) = d.y();
    B(2, 3 * i + 2) = d.z();
    B(3, 3 * i) = d.y();
    B(3, 3 * i + 1) = d.x();
    B(4, 3 * i + 1) = d.z();
    B(4, 3 * i + 2) = d.y();
    B(5, 3 * i) = d.z();
    B(5, 3 * i + 2) = d.x();
  }
  const double E = material.youngModulus, nu = material.poissonRatio;
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
  Eigen::Matrix<double, 6, 6> C = Eigen::Matrix<double, 6, 6>::Zero();
  C.topLeftCorner<3, 3>().setConstant(lambda);
  C.topLeftCorner<3, 3>().diagonal().array() += 2 * mu;
  C.bottomRightCorner<3, 3>().diagonal().setConstant(mu); // engineering shear strains
  return volume * B.transpose() * C * B;
}

CorotationalTetrahedronFem::CorotationalTetrahedronFem(const std::vector<Eigen::Vector3d>& rest,
  std::vector<std::array<int, 4>> cells,
  const std::vector<ElasticMaterial>& materials)
  : Cells(std::move(cells))
{
  const std::size_t n = Cells.size();
  if (materials.size() != 1 && materials.size() != n)
  {
    throw std::invalid_argument("tetrahedral FEM: " + std::to_string(materials.size()) +
                                " materials for " + std::to_string(n) +
                                " cells (give one, or one per cell)");
  }
  RestLocal.resize(n);
  RestInverse.resize(n);
  RestVolumes.resize(n);
  Stiffness.resize(n);
  for (std::size_t e = 0; e < n; ++e)
  {
    std::array<Eigen::Vector3d, 4> p;
    for (int k = 0; k < 4; ++k)
    {
      const int node = Cells[e][std::size_t(k)];
      if (node < 0 || std::size_t(node) >= rest.size())
      {
        throw std::invalid_argument("tetrahedral FEM: cell " + std::to_string(e) + " names node " +
                                    std::to_string(node) + " of " + std::to_string(rest.size()));
      }
      p[std::size_t(k)] = rest[std::size_t(node)];
    }
    try
    {
      Stiffness[e] = tetrahedronStiffness(p, materials[materials.size() == 1 ? 0 : e]);
    }
    catch (const std::invalid_argument& err)
    {
      throw std::invalid_argument("tetrahedral FEM, cell " + std::to_string(e) + ": " + err.what());
    }
    const Eigen::Vector3d c = (p[0] + p[1] + p[2] + p[3]) / 4;
    for (int k = 0; k < 4; ++k)
    {
      RestLocal[e].segment<3>(3 * k) = p[std::size_t(k)] - c;
    }
    Eigen::Matrix3d Dm;
    Dm << p[1] - p[0], p[2] - p[0], p[3] - p[0];
    RestInverse[e] = Dm.inverse();
    RestVolumes[e] = tetrahedronVolume(p[0], p[1], p[2], p[3]);
  }
  colourCells(Cells, rest.size(), ColourOrder, ColourStart);
  Rotations.assign(n, Eigen::Matrix3d::Identity());
  Displacements.assign(n, Eigen::Matrix<double, 12, 1>::Zero());
}

void CorotationalTetrahedronFem::collectPattern(std::vector<std::pair<int, int>>& pairs) const
{
  for (const auto& c : Cells)
  {
    for (int i = 0; i < 4; ++i)
    {
      for (int j = i + 1; j < 4; ++j)
      {
        pairs.emplace_back(c[std::size_t(i)], c[std::size_t(j)]);
      }
    }
  }
}

void CorotationalTetrahedronFem::update(const Eigen::VectorXd& x)
{
  std::atomic<std::size_t> inverted{ 0 };
  vtkSMPTools::For(0,
    Cells.size(),
    [&](std::size_t b, std::size_t end)
    {
      std::size_t local = 0;
      for (std::size_t e = b; e < end; ++e)
      {
        std::array<Eigen::Vector3d, 4> p;
        for (int k = 0; k < 4; ++k)
        {
          p[std::size_t(k)] = x.segment<3>(3 * long(Cells[e][std::size_t(k)]));
        }
        Eigen::Matrix3d Ds;
        Ds << p[1] - p[0], p[2] - p[0], p[3] - p[0];
        const Eigen::Matrix3d F = Ds * RestInverse[e];
        if (!(F.determinant() > 0))
        {
          ++local;
        }
        const Eigen::Matrix3d R = polarRotation(F);
        Rotations[e] = R;
        const Eigen::Vector3d c = (p[0] + p[1] + p[2] + p[3]) / 4;
        for (int k = 0; k < 4; ++k)
        {
          Displacements[e].segment<3>(3 * k) =
            R.transpose() * (p[std::size_t(k)] - c) - RestLocal[e].segment<3>(3 * k);
        }
      }
      inverted += local;
    });
  Inverted = inverted;
}

void CorotationalTetrahedronFem::addForce(Eigen::VectorXd& forces) const
{
  forEachColour(ColourOrder,
    ColourStart,
    [&](std::size_t e)
    {
      const Eigen::Matrix<double, 12, 1> local = Stiffness[e] * Displacements[e];
      const Eigen::Matrix3d& R = Rotations[e];
      for (int k = 0; k < 4; ++k)
      {
        forces.segment<3>(3 * long(Cells[e][std::size_t(k)])) -= R * local.segment<3>(3 * k);
      }
    });
}

void CorotationalTetrahedronFem::addStiffness(SparseBlockMatrix& matrix, double factor) const
{
  if (SlotsPattern != matrix.patternId())
  {
    Slots.resize(Cells.size());
    for (std::size_t e = 0; e < Cells.size(); ++e)
    {
      for (int i = 0; i < 4; ++i)
      {
        for (int j = 0; j < 4; ++j)
        {
          Slots[e][std::size_t(4 * i + j)] =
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
      const TetrahedronStiffness& K = Stiffness[e];
      const Eigen::Matrix3d& R = Rotations[e];
      const auto& slots = Slots[e];
      for (int i = 0; i < 4; ++i)
      {
        for (int j = i; j < 4; ++j)
        {
          const Eigen::Matrix3d B = factor * (R * K.block<3, 3>(3 * i, 3 * j) * R.transpose());
          matrix.add(slots[std::size_t(4 * i + j)], B);
          if (j != i)
          {
            matrix.add(slots[std::size_t(4 * j + i)], B.transpose());
          }
        }
      }
    });
}

double CorotationalTetrahedronFem::potentialEnergy() const
{
  double e = 0;
  for (std::size_t c = 0; c < Cells.size(); ++c)
  {
    e += 0.5 * Displacements[c].dot(Stiffness[c] * Displacements[c]);
  }
  return e;
}

} // namespace gravida
