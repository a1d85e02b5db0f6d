// The tetrahedral corotational FEM (the fat layer's mechanics) against closed-form mechanics: the
// patch test (a uniform strain gives the nodal forces of its uniform stress, -V sigma grad N_i),
// rigid motions (no force, the rotation back), the tangent against finite differences, and a bar
// hanging under its own weight against u(z) = rho g (L z - z^2 / 2) / E.
#include "CorotationalTetrahedronFem.h"
#include "ImplicitEulerSolver.h"
#include "MechanicalSystem.h"
#include "PhysicsSupport.h"

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

using namespace gravida;
using gravida::testing::forcesOf;
using gravida::testing::hexBeam;
using gravida::testing::kuhnTetrahedra;

namespace
{
std::vector<Eigen::Vector3d> someTetrahedron()
{
  return { { 0, 0, 0 }, { 10, 1, 0 }, { 2, 9, 1 }, { 1, 2, 8 } };
}

Eigen::VectorXd stack(const std::vector<Eigen::Vector3d>& p)
{
  Eigen::VectorXd x(3 * long(p.size()));
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    x.segment<3>(3 * long(i)) = p[i];
  }
  return x;
}

} // namespace

TEST(TetrahedronFem, PatchTestAnyUniformStrainGivesTheForcesOfItsStress)
{
  const auto rest = someTetrahedron();
  const double E = 20, nu = 0.3;
  CorotationalTetrahedronFem fem(rest, { { 0, 1, 2, 3 } }, { { E, nu } });
  Eigen::Matrix3d eps;
  eps << 1e-3, 2e-4, -3e-4, 2e-4, -5e-4, 1e-4, -3e-4, 1e-4, 7e-4;
  std::vector<Eigen::Vector3d> moved;
  for (const auto& p : rest)
  {
    moved.push_back(p + eps * p);
  }
  const Eigen::VectorXd f = forcesOf(fem, stack(moved));
  // sigma = lambda tr(eps) I + 2 mu eps; f_i = -V sigma grad N_i.
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
  const Eigen::Matrix3d sigma = lambda * eps.trace() * Eigen::Matrix3d::Identity() + 2 * mu * eps;
  Eigen::Matrix3d Dm;
  Dm << rest[1] - rest[0], rest[2] - rest[0], rest[3] - rest[0];
  const Eigen::Matrix3d inv = Dm.inverse();
  const double V = tetrahedronVolume(rest[0], rest[1], rest[2], rest[3]);
  EXPECT_NEAR(V, Dm.determinant() / 6, 1e-12);
  Eigen::Vector3d g0 = Eigen::Vector3d::Zero();
  for (int i = 1; i < 4; ++i)
  {
    const Eigen::Vector3d g = inv.row(i - 1).transpose();
    g0 -= g;
    // The polar rotation of a symmetric strain is the identity to second order.
    EXPECT_LT((f.segment<3>(3 * i) + V * sigma * g).norm(), 1e-3 * (V * sigma * g).norm()) << i;
  }
  EXPECT_LT((f.segment<3>(0) + V * sigma * g0).norm(), 1e-3 * (V * sigma * g0).norm());
}

TEST(TetrahedronFem, RigidMotionsGiveNoForceAndTheirRotationBack)
{
  const auto rest = someTetrahedron();
  CorotationalTetrahedronFem fem(rest, { { 0, 1, 2, 3 } }, { { 50, 0.45 } });
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 20; ++trial)
  {
    Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
    q.normalize();
    const Eigen::Matrix3d R = q.toRotationMatrix();
    const Eigen::Vector3d t(100 * g(rng), 100 * g(rng), 1000 + 100 * g(rng));
    std::vector<Eigen::Vector3d> moved;
    for (const auto& p : rest)
    {
      moved.push_back(R * p + t);
    }
    const Eigen::VectorXd f = forcesOf(fem, stack(moved));
    EXPECT_LT(f.norm(), 1e-9) << trial;
    EXPECT_LT((fem.rotation(0) - R).norm(), 1e-9) << trial;
    EXPECT_NEAR(fem.potentialEnergy(), 0, 1e-15);
    EXPECT_EQ(fem.invertedCells(), 0u);
  }
  // A mirrored (inverted) element is counted.
  std::vector<Eigen::Vector3d> flipped = rest;
  flipped[3].z() = -flipped[3].z();
  forcesOf(fem, stack(flipped));
  EXPECT_EQ(fem.invertedCells(), 1u);
}

TEST(TetrahedronFem, StiffnessMatchesFiniteDifferencesOfTheForcesAtRestAndRotated)
{
  const auto rest = someTetrahedron();
  CorotationalTetrahedronFem fem(rest, { { 0, 1, 2, 3 } }, { { 30, 0.4 } });
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  std::vector<Eigen::Vector3d> turned;
  for (const auto& p : rest)
  {
    turned.push_back(R * p);
  }
  const Eigen::VectorXd x = stack(turned);
  MechanicalSystem system(rest);
  auto field = std::make_shared<CorotationalTetrahedronFem>(fem);
  system.addForceField(field);
  system.positions() = x;
  system.totalForce();
  const Eigen::MatrixXd K = Eigen::MatrixXd(system.assembleStiffness(1.0).matrix());
  const double h = 1e-6;
  for (int j = 0; j < 12; ++j)
  {
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    const Eigen::VectorXd df = (forcesOf(fem, xp) - forcesOf(fem, xm)) / (2 * h);
    // About a rigidly turned rest state the tangent R K R^T is exact (no stress, so the omitted
    // derivative of R multiplies zero).
    EXPECT_LT((K.col(j) + df).norm(), 1e-5 * K.col(j).norm()) << j;
  }
}

TEST(TetrahedronFem, BarHangingUnderItsOwnWeightMatchesTheClosedForm)
{
  // A 10 x 10 x 100 mm bar, nu = 0 (uniaxial), fixed at its top z = L, hanging under gravity:
  // sigma_zz = rho g (L - d) at distance d below the support, and the downward displacement there
  // is rho g (L d - d^2 / 2) / E (lumped masses are the consistent loads of linear tetrahedra).
  const double L = 100, E = 100, rho = 1e-6, gz = 9810;
  const int layers = 20;
  const auto beam = hexBeam(2, 2, layers, { 10, 10, L });
  const auto tets = kuhnTetrahedra(beam);
  auto fem = std::make_shared<CorotationalTetrahedronFem>(
    beam.nodes, tets, std::vector<ElasticMaterial>{ { E, 0.0 } });
  MechanicalSystem system(beam.nodes);
  std::vector<double> masses(beam.nodes.size(), 0);
  for (std::size_t e = 0; e < tets.size(); ++e)
  {
    for (int n : tets[e])
    {
      masses[std::size_t(n)] += rho * fem->restVolume(e) / 4;
    }
  }
  system.setNodeMasses(masses);
  system.setGravity({ 0, 0, -gz });
  system.addForceField(fem);
  for (int j = 0; j <= 2; ++j)
  {
    for (int i = 0; i <= 2; ++i)
    {
      system.fixNode(std::size_t(beam.node(i, j, layers)));
    }
  }
  ImplicitEulerOptions o;
  o.maxCgIterations = 5000;
  o.cgTolerance = 1e-10;
  ImplicitEulerSolver solver(o);
  SettleOptions so;
  so.maxSteps = 100;
  so.forceTolerance = 1e-8;
  so.motionTolerance = 1e-8;
  const SettleResult r = solver.settle(system, so);
  EXPECT_TRUE(r.converged) << r.forceResidual;
  const double tip = rho * gz * L * L / (2 * E);
  ASSERT_GT(tip, 0.4);
  for (int k = 0; k < layers; k += 5)
  {
    const double d = L - L * k / layers; // distance below the support
    const double expected = rho * gz * (L * d - d * d / 2) / E;
    double mean = 0;
    for (int j = 0; j <= 2; ++j)
    {
      for (int i = 0; i <= 2; ++i)
      {
        const auto n = std::size_t(beam.node(i, j, k));
        mean += (beam.nodes[n].z() - system.position(n).z()) / 9;
      }
    }
    EXPECT_NEAR(mean, expected, 0.01 * tip) << "layer " << k;
  }
  EXPECT_EQ(fem->invertedCells(), 0u);
}
