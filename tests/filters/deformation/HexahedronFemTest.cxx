// The hexahedral corotational FEM against closed-form mechanics: the patch test (uniform strain
// gives the nodal forces of the uniform stress), rigid motions (no force, the rotation back),
// renumbering, the tangent against finite differences, and the cantilever against Euler-Bernoulli
// beam theory, honest about the locking of trilinear hexahedra in bending.
#include "CorotationalHexahedronFem.h"
#include "HexahedronElement.h"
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

namespace
{
constexpr int NaturalXi[8] = { -1, 1, 1, -1, -1, 1, 1, -1 };
constexpr int NaturalEta[8] = { -1, -1, 1, 1, -1, -1, 1, 1 };
constexpr int NaturalZeta[8] = { -1, -1, -1, -1, 1, 1, 1, 1 };

HexahedronNodes unitCube()
{
  HexahedronNodes n;
  for (int i = 0; i < 8; ++i)
  {
    n[std::size_t(i)] =
      0.5 * Eigen::Vector3d(NaturalXi[i] + 1, NaturalEta[i] + 1, NaturalZeta[i] + 1);
  }
  return n;
}


Eigen::Matrix3d randomRotation(std::mt19937& rng)
{
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  return q.toRotationMatrix();
}
} // namespace

TEST(HexahedronFem, PatchTestUniformStretchGivesTheAnalyticNodalForces)
{
  // Unit cube, E = 10, nu = 0, stretch eps along x: sigma_xx = E eps on the faces x = 0 and 1,
  // a quarter of it on each of their four nodes, nothing across.
  const HexahedronNodes rest = unitCube();
  const double eps = 0.01, E = 10;
  const HexahedronStiffness K = hexahedronStiffness(rest, { E, 0.0 });
  Eigen::Matrix<double, 24, 1> u = Eigen::Matrix<double, 24, 1>::Zero();
  for (int i = 0; i < 8; ++i)
  {
    u(3 * i) = eps * rest[std::size_t(i)].x();
  }
  const Eigen::Matrix<double, 24, 1> f = K * u; // the forces that hold the element stretched
  for (int i = 0; i < 8; ++i)
  {
    const double expected = (rest[std::size_t(i)].x() > 0.5 ? 1 : -1) * E * eps / 4;
    EXPECT_NEAR(f(3 * i), expected, 1e-10) << "node " << i;
    EXPECT_NEAR(f(3 * i + 1), 0, 1e-10) << "node " << i;
    EXPECT_NEAR(f(3 * i + 2), 0, 1e-10) << "node " << i;
  }
}

TEST(HexahedronFem, PatchTestAnyUniformStrainGivesTheTractionsOfItsStress)
{
  // nu = 0.3, a general symmetric strain: every node holds a quarter of sigma n over each of its
  // three faces (area 1). Checked through the force field, both formulations: a symmetric
  // positive F has the identity as its rotation.
  const double E = 10, nu = 0.3;
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
  Eigen::Matrix3d eps;
  eps << 0.010, 0.003, -0.002, 0.003, -0.004, 0.001, -0.002, 0.001, 0.006;
  const Eigen::Matrix3d sigma = lambda * eps.trace() * Eigen::Matrix3d::Identity() + 2 * mu * eps;
  const HexahedronNodes rest = unitCube();
  std::vector<Eigen::Vector3d> nodes(rest.begin(), rest.end());
  for (auto formulation : { HexahedronFormulation::Linear, HexahedronFormulation::Corotational })
  {
    CorotationalHexahedronFem fem(
      nodes, { { { 0, 1, 2, 3, 4, 5, 6, 7 } } }, { { E, nu } }, {}, formulation);
    Eigen::VectorXd x(24);
    for (int i = 0; i < 8; ++i)
    {
      x.segment<3>(3 * i) = rest[std::size_t(i)] + eps * rest[std::size_t(i)];
    }
    const Eigen::VectorXd f = forcesOf(fem, x);
    for (int i = 0; i < 8; ++i)
    {
      Eigen::Vector3d traction = Eigen::Vector3d::Zero();
      for (int a = 0; a < 3; ++a)
      {
        Eigen::Vector3d n = Eigen::Vector3d::Zero();
        n[a] = rest[std::size_t(i)][a] > 0.5 ? 1 : -1;
        traction += sigma * n / 4;
      }
      // The internal force balances the applied tractions.
      EXPECT_LT((f.segment<3>(3 * i) + traction).norm(), 1e-10) << "node " << i;
    }
  }
}

TEST(HexahedronFem, RigidMotionsGiveNoForceAndTheirRotationBack)
{
  std::mt19937 rng(7);
  const HexahedronNodes rest = unitCube();
  std::vector<Eigen::Vector3d> nodes(rest.begin(), rest.end());
  CorotationalHexahedronFem fem(nodes, { { { 0, 1, 2, 3, 4, 5, 6, 7 } } }, { { 10, 0.3 } });
  for (int trial = 0; trial < 20; ++trial)
  {
    const Eigen::Matrix3d Q = randomRotation(rng);
    const Eigen::Vector3d t(std::uniform_real_distribution<double>(-100, 100)(rng), 3.5, -20);
    Eigen::VectorXd x(24);
    for (int i = 0; i < 8; ++i)
    {
      x.segment<3>(3 * i) = Q * rest[std::size_t(i)] + t;
    }
    const Eigen::VectorXd f = forcesOf(fem, x);
    EXPECT_LT(f.cwiseAbs().maxCoeff(), 1e-10) << "trial " << trial;
    EXPECT_LT((fem.rotation(0) - Q).cwiseAbs().maxCoeff(), 1e-10) << "trial " << trial;
    EXPECT_LT(fem.potentialEnergy(), 1e-20); // E L^3 = 10: nothing but round-off
  }
  // The small-strain element is not rotation invariant: a 30 degree turn gives forces.
  CorotationalHexahedronFem linear(
    nodes, { { { 0, 1, 2, 3, 4, 5, 6, 7 } } }, { { 10, 0.3 } }, {}, HexahedronFormulation::Linear);
  Eigen::VectorXd x(24);
  const Eigen::Matrix3d Q =
    Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (int i = 0; i < 8; ++i)
  {
    x.segment<3>(3 * i) = Q * rest[std::size_t(i)];
  }
  EXPECT_GT(forcesOf(linear, x).cwiseAbs().maxCoeff(), 0.1);
}

TEST(HexahedronFem, PolarRotationDoesNotDependOnTheNodeNumbering)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> noise(-0.08, 0.08);
  HexahedronNodes rest = unitCube();
  for (auto& p : rest)
  {
    p = 3.0 * p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)); // an irregular element
  }
  const Eigen::Matrix3d Q = randomRotation(rng);
  Eigen::Matrix3d F = Q * (Eigen::Matrix3d::Identity() + 0.1 * Eigen::Matrix3d::Random());
  HexahedronNodes current;
  for (int i = 0; i < 8; ++i)
  {
    current[std::size_t(i)] =
      F * rest[std::size_t(i)] + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  }
  const Eigen::Matrix3d R =
    polarRotation(centreDeformationGradient(hexahedronCentreShapeGradients(rest), current));
  EXPECT_NEAR(R.determinant(), 1, 1e-12);
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  // Every proper symmetry of the cube relabels the nodes; the rotation must not change.
  int relabelings = 0;
  for (int axis = 0; axis < 3; ++axis)
  {
    for (int quarter = 1; quarter <= 3; ++quarter)
    {
      const Eigen::Matrix3d S =
        Eigen::AngleAxisd(quarter * M_PI / 2, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
      HexahedronNodes rest2, current2;
      for (int j = 0; j < 8; ++j)
      {
        const Eigen::Vector3d want =
          (S * Eigen::Vector3d(NaturalXi[j], NaturalEta[j], NaturalZeta[j])).array().round();
        int old = -1;
        for (int i = 0; i < 8; ++i)
        {
          if (Eigen::Vector3d(NaturalXi[i], NaturalEta[i], NaturalZeta[i]) == want)
          {
            old = i;
          }
        }
        ASSERT_GE(old, 0);
        rest2[std::size_t(j)] = rest[std::size_t(old)];
        current2[std::size_t(j)] = current[std::size_t(old)];
      }
      const Eigen::Matrix3d R2 =
        polarRotation(centreDeformationGradient(hexahedronCentreShapeGradients(rest2), current2));
      EXPECT_LT((R2 - R).cwiseAbs().maxCoeff(), 1e-10) << "axis " << axis << " quarter " << quarter;
      ++relabelings;
    }
  }
  EXPECT_EQ(relabelings, 9);
}

TEST(HexahedronFem, StiffnessMatchesFiniteDifferencesOfTheForces)
{
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> noise(-1, 1);
  const HexahedronNodes rest = unitCube();
  std::vector<Eigen::Vector3d> nodes(rest.begin(), rest.end());
  auto check = [&](HexahedronFormulation formulation, double strain, double rotate)
  {
    auto fem = std::make_shared<CorotationalHexahedronFem>(nodes,
      std::vector<std::array<int, 8>>{ { { 0, 1, 2, 3, 4, 5, 6, 7 } } },
      std::vector<ElasticMaterial>{ { 10, 0.3 } },
      std::vector<double>{},
      formulation);
    MechanicalSystem system(nodes);
    system.addForceField(fem);
    const Eigen::Matrix3d Q =
      Eigen::AngleAxisd(rotate, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    Eigen::VectorXd x(24);
    for (int i = 0; i < 8; ++i)
    {
      x.segment<3>(3 * i) =
        Q * (rest[std::size_t(i)] + strain * Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    }
    system.positions() = x;
    system.totalForce();
    const Eigen::MatrixXd K = gravida::testing::dense(system.assembleStiffness(1.0));
    Eigen::MatrixXd Kfd(24, 24);
    const double h = 1e-6;
    for (int j = 0; j < 24; ++j)
    {
      Eigen::VectorXd xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      Kfd.col(j) = -(forcesOf(*fem, xp) - forcesOf(*fem, xm)) / (2 * h);
    }
    return (K - Kfd).norm() / K.norm();
  };
  // Linear element: the tangent is exact (finite differences of a linear map).
  EXPECT_LT(check(HexahedronFormulation::Linear, 0.1, 0.0), 1e-7);
  // Corotational: exact at rest and under any rotation without strain...
  EXPECT_LT(check(HexahedronFormulation::Corotational, 0.0, 0.0), 1e-7);
  EXPECT_LT(check(HexahedronFormulation::Corotational, 0.0, 1.2), 1e-7);
  // ... and off by the omitted derivative of R, which grows with the strain: at most 2 x the
  // strain (relative Frobenius norm) for strains of 0.1 % to 10 %.
  for (double strain : { 0.001, 0.01, 0.1 })
  {
    const double e = check(HexahedronFormulation::Corotational, strain, 0.7);
    std::printf(
      "corotational tangent vs finite differences at %.1f %% strain: %.2e\n", 100 * strain, e);
    EXPECT_LT(e, 2 * strain) << "strain " << strain;
  }
}

namespace
{
struct CantileverResult
{
  double tipDeflection = 0; ///< mean z displacement of the tip face
  double centrelineLength = 0;
  bool converged = false;
};

// A beam along x, L x b x b, fixed at x = 0, a total load P along -z spread over the tip face by
// its nodes' tributary areas; solved to equilibrium by the engine (quasi-static).
CantileverResult cantilever(int nx,
  int nb,
  double P,
  HexahedronFormulation formulation,
  double nu = 0.3)
{
  const double L = 40, b = 4, E = 1000;
  const auto beam = hexBeam(nx, nb, nb, { L, b, b });
  auto fem = std::make_shared<CorotationalHexahedronFem>(beam.nodes,
    beam.cells,
    std::vector<ElasticMaterial>{ { E, nu } },
    std::vector<double>{},
    formulation);
  MechanicalSystem system(beam.nodes);
  system.setNodeMasses(std::vector<double>(beam.nodes.size(), 1e-12));
  system.addForceField(fem);
  struct TipLoad : ForceField
  {
    std::vector<std::pair<int, Eigen::Vector3d>> loads;
    void collectPattern(std::vector<std::pair<int, int>>&) const override {}
    void addForce(Eigen::VectorXd& f) const override
    {
      for (const auto& [n, v] : loads)
      {
        f.segment<3>(3 * n) += v;
      }
    }
    void addStiffness(SparseBlockMatrix&, double) const override {}
  };
  auto load = std::make_shared<TipLoad>();
  for (int k = 0; k <= nb; ++k)
  {
    for (int j = 0; j <= nb; ++j)
    {
      const double wj = (j == 0 || j == nb) ? 0.5 : 1.0, wk = (k == 0 || k == nb) ? 0.5 : 1.0;
      load->loads.emplace_back(
        beam.node(nx, j, k), Eigen::Vector3d(0, 0, -P * wj * wk / (nb * nb)));
      system.fixNode(std::size_t(beam.node(0, j, k)));
    }
  }
  system.addForceField(load);
  ImplicitEulerOptions o;
  o.maxCgIterations = 20000;
  o.cgTolerance = 1e-12;
  ImplicitEulerSolver solver(o);
  SettleOptions so;
  so.maxSteps = 200;
  so.forceTolerance = 1e-7; // round-off leaves a few 1e-9
  so.motionTolerance = 1e-9;
  const SettleResult r = solver.settle(system, so);
  if (!r.converged)
  {
    std::printf("cantilever %dx%d: %d steps, force residual %.3g, motion %.3g, cg %ld\n",
      nx,
      nb,
      r.steps,
      r.forceResidual,
      r.lastMotion,
      r.cgIterations);
  }
  CantileverResult out;
  out.converged = r.converged;
  int count = 0;
  for (int k = 0; k <= nb; ++k)
  {
    for (int j = 0; j <= nb; ++j)
    {
      const auto n = std::size_t(beam.node(nx, j, k));
      out.tipDeflection += -(system.position(n).z() - beam.nodes[n].z());
      ++count;
    }
  }
  out.tipDeflection /= count;
  // Centre line: the mean of each cross-section's nodes.
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (int i = 0; i <= nx; ++i)
  {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k <= nb; ++k)
    {
      for (int j = 0; j <= nb; ++j)
      {
        c += system.position(std::size_t(beam.node(i, j, k)));
      }
    }
    c /= (nb + 1) * (nb + 1);
    if (i > 0)
    {
      out.centrelineLength += (c - previous).norm();
    }
    previous = c;
  }
  return out;
}

double eulerBernoulli(double P)
{
  const double L = 40, b = 4, E = 1000, I = b * b * b * b / 12;
  return P * L * L * L / (3 * E * I);
}
} // namespace

TEST(HexahedronFem, CantileverAgainstEulerBernoulliWithTheLockingOfTrilinearHexahedra)
{
  const double P = 0.1; // 0.1 mm of deflection: 0.25 % of the length, the linear regime
  const double beam = eulerBernoulli(P);
  const auto fine = cantilever(40, 4, P, HexahedronFormulation::Corotational);
  const auto coarse = cantilever(10, 2, P, HexahedronFormulation::Corotational);
  const auto middle = cantilever(20, 2, P, HexahedronFormulation::Corotational);
  const auto coarsest = cantilever(10, 1, P, HexahedronFormulation::Corotational);
  ASSERT_TRUE(fine.converged && coarse.converged && middle.converged && coarsest.converged);
  std::printf("cantilever / Euler-Bernoulli (%.4f mm): 40x4x4 %.4f, 20x2x2 %.4f, 10x2x2 %.4f, "
              "10x1x1 %.4f\n",
    beam,
    fine.tipDeflection / beam,
    middle.tipDeflection / beam,
    coarse.tipDeflection / beam,
    coarsest.tipDeflection / beam);
  EXPECT_NEAR(fine.tipDeflection / beam, 1.0, 0.06);
  EXPECT_GT(coarse.tipDeflection / beam, 0.60);
  EXPECT_LT(coarse.tipDeflection / beam, 0.85);
  // Refining reduces the error.
  const auto err = [&](const CantileverResult& r) { return std::abs(r.tipDeflection / beam - 1); };
  EXPECT_LT(err(coarse), err(coarsest));
  EXPECT_LT(err(middle), err(coarse));
  EXPECT_LT(err(fine), err(middle));
}

TEST(HexahedronFem, CantileverUnderLargeRotationStaysStableAndKeepsItsLength)
{
  // A load that bends the tip by half the length in linear theory.
  const double P = 0.5 * 40 / eulerBernoulli(1.0);
  const auto corot = cantilever(20, 2, P, HexahedronFormulation::Corotational);
  const auto linear = cantilever(20, 2, P, HexahedronFormulation::Linear);
  ASSERT_TRUE(corot.converged);
  EXPECT_TRUE(std::isfinite(corot.tipDeflection));
  // The linear element stretches the beam as it bends; the corotational one keeps its length and
  // bends less than linear theory says (the load turns away from the bending direction of the
  // rotated beam).
  EXPECT_GT(linear.centrelineLength, 40 * 1.05);
  EXPECT_NEAR(corot.centrelineLength, 40, 40 * 0.02);
  EXPECT_LT(corot.tipDeflection, linear.tipDeflection);
  EXPECT_GT(corot.tipDeflection, 0.2 * 40);
}

TEST(HexahedronFem, TwoMaterialsInSeriesStretchAsTheirSprings)
{
  // A bar of 10 cells along x, the first 4 with E1, the rest with E2, nu = 0; a pull P at x = L:
  // u(L) = P (L1 / E1 + L2 / E2) / A.
  const auto beam = hexBeam(10, 1, 1, { 10, 1, 1 });
  std::vector<ElasticMaterial> m;
  for (int e = 0; e < 10; ++e)
  {
    m.push_back({ e < 4 ? 50.0 : 200.0, 0.0 });
  }
  auto fem = std::make_shared<CorotationalHexahedronFem>(beam.nodes, beam.cells, m);
  EXPECT_EQ(fem->distinctStiffnesses(), 2u);
  MechanicalSystem system(beam.nodes);
  system.setNodeMasses(std::vector<double>(beam.nodes.size(), 1e-12));
  system.addForceField(fem);
  struct Pull : ForceField
  {
    std::vector<int> nodes;
    void collectPattern(std::vector<std::pair<int, int>>&) const override {}
    void addForce(Eigen::VectorXd& f) const override
    {
      for (int n : nodes)
      {
        f(3 * n) += 0.25;
      }
    }
    void addStiffness(SparseBlockMatrix&, double) const override {}
  };
  auto pull = std::make_shared<Pull>();
  for (int k = 0; k <= 1; ++k)
  {
    for (int j = 0; j <= 1; ++j)
    {
      pull->nodes.push_back(beam.node(10, j, k));
      system.fixNode(std::size_t(beam.node(0, j, k)));
    }
  }
  system.addForceField(pull);
  ImplicitEulerOptions o;
  o.maxCgIterations = 5000;
  o.cgTolerance = 1e-13;
  SettleOptions so;
  so.forceTolerance = 1e-10;
  so.motionTolerance = 1e-12;
  ASSERT_TRUE(ImplicitEulerSolver(o).settle(system, so).converged);
  const double expected = 1.0 * (4 / 50.0 + 6 / 200.0);
  EXPECT_NEAR(
    system.position(std::size_t(beam.node(10, 0, 0))).x() - 10, expected, 1e-3 * expected);
}
