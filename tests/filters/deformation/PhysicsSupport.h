// Small scenes for the physics tests and benchmarks: regular hexahedral beams and blocks with
// their nodes, cells and the helpers to read a dense stiffness matrix back.
#pragma once

#include "CorotationalHexahedronFem.h"
#include "MechanicalSystem.h"
#include "SparseBlockMatrix.h"
#include "WomanModel.h"

#include "AnalyticMeshes.h"

#include <Eigen/Dense>

#include <array>
#include <vector>

namespace gravida
{
namespace testing
{

/// A force field's forces at the given node positions (an update, then addForce from zero).
template<typename Field>
Eigen::VectorXd forcesOf(Field& field, const Eigen::VectorXd& x)
{
  field.update(x);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(x.size());
  field.addForce(f);
  return f;
}

/// A box of nx x ny x nz hexahedra of size (lx, ly, lz) / n from `origin`; node (i, j, k) is
/// i + (nx + 1) * (j + (ny + 1) * k).
struct HexBeam
{
  int nx = 1, ny = 1, nz = 1;
  std::vector<Eigen::Vector3d> nodes;
  std::vector<std::array<int, 8>> cells;
  int node(int i, int j, int k) const { return i + (nx + 1) * (j + (ny + 1) * k); }
};

inline HexBeam hexBeam(int nx,
  int ny,
  int nz,
  const Eigen::Vector3d& size,
  const Eigen::Vector3d& origin = Eigen::Vector3d::Zero())
{
  HexBeam b;
  b.nx = nx;
  b.ny = ny;
  b.nz = nz;
  for (int k = 0; k <= nz; ++k)
  {
    for (int j = 0; j <= ny; ++j)
    {
      for (int i = 0; i <= nx; ++i)
      {
        b.nodes.push_back(
          origin + Eigen::Vector3d(size.x() * i / nx, size.y() * j / ny, size.z() * k / nz));
      }
    }
  }
  for (int k = 0; k < nz; ++k)
  {
    for (int j = 0; j < ny; ++j)
    {
      for (int i = 0; i < nx; ++i)
      {
        b.cells.push_back({ { b.node(i, j, k),
          b.node(i + 1, j, k),
          b.node(i + 1, j + 1, k),
          b.node(i, j + 1, k),
          b.node(i, j, k + 1),
          b.node(i + 1, j, k + 1),
          b.node(i + 1, j + 1, k + 1),
          b.node(i, j + 1, k + 1) } });
      }
    }
  }
  return b;
}

/// The beam's hexahedra cut into 6 tetrahedra each around the diagonal 0-6 (Kuhn's decomposition,
/// conforming between neighbours), positively oriented.
inline std::vector<std::array<int, 4>> kuhnTetrahedra(const HexBeam& beam)
{
  static constexpr int Tets[6][4] = {
    { 0, 1, 2, 6 }, { 0, 2, 3, 6 }, { 0, 3, 7, 6 }, { 0, 7, 4, 6 }, { 0, 4, 5, 6 }, { 0, 5, 1, 6 }
  };
  std::vector<std::array<int, 4>> tets;
  for (const auto& c : beam.cells)
  {
    for (const auto& t : Tets)
    {
      std::array<int, 4> q{ c[std::size_t(t[0])], c[std::size_t(t[1])], c[std::size_t(t[2])],
        c[std::size_t(t[3])] };
      const auto& p = beam.nodes;
      const Eigen::Vector3d a = p[std::size_t(q[1])] - p[std::size_t(q[0])],
                            b = p[std::size_t(q[2])] - p[std::size_t(q[0])],
                            d = p[std::size_t(q[3])] - p[std::size_t(q[0])];
      if (a.dot(b.cross(d)) < 0)
      {
        std::swap(q[1], q[2]);
      }
      tets.push_back(q);
    }
  }
  return tets;
}

/// An ellipsoid (icosphere of the given level scaled by the semi-axes).
inline TriangleMesh ellipsoid(const Eigen::Vector3d& centre, const Eigen::Vector3d& axes, int level)
{
  TriangleMesh m = icosphere(1.0, level);
  for (auto& p : m.points)
  {
    p = centre + axes.cwiseProduct(p);
  }
  return m;
}

/// A model whose geometry is known: an ellipsoidal trunk (150 x 100 x 300 mm semi-axes about
/// (0, 0, 900)), a spherical unit of radius 50 at (0, -30, 880), 17 mm behind the skin, its
/// collision sphere of 53 mm, the femoral heads at (+-80, 0, 800) and the L3/L4 disc.
inline WomanModel sphereInTrunkModel()
{
  WomanModel m;
  m.body = ellipsoid({ 0, 0, 900 }, { 150, 100, 300 }, 5);
  m.ufu.push_back({ "uterine wall", ellipsoid({ 0, -30, 880 }, { 50, 50, 50 }, 4) });
  m.ufuCollision = ellipsoid({ 0, -30, 880 }, { 53, 53, 53 }, 3);
  m.landmarks = { { landmark_names::RightFemoralHead, { -80, 0, 800 }, "" },
    { landmark_names::LeftFemoralHead, { 80, 0, 800 }, "" },
    { landmark_names::L3L4Disc, { 0, 40, 950 }, "" } };
  return m;
}

/// The dense matrix of a SparseBlockMatrix in the free-node numbering.
inline Eigen::MatrixXd dense(const SparseBlockMatrix& m)
{
  return Eigen::MatrixXd(m.matrix());
}

} // namespace testing
} // namespace gravida
