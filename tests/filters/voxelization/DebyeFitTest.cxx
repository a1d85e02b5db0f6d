// The Debye fit for gprMax against independent truth: a Debye medium it must recover exactly, and
// every Gravida tissue's Cole-Cole model (Gabriel 1996), reproduced at 64, 128, 900 and 2450 MHz
// within 0.5 %, with every relaxation time above the Courant time step of a
// 0.5 mm grid.
#include "DebyeFit.h"
#include "TissuePropertiesIO.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace gravida;

TEST(DebyeFit, NonNegativeLeastSquaresMatchesAKnownSolution)
{
  // min |A x - b|, x >= 0, with A = I and b = (1, -2, 3): x = (1, 0, 3).
  const std::vector<std::vector<double>> A = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  const std::vector<double> x = nonNegativeLeastSquares(A, { 1, -2, 3 });
  EXPECT_NEAR(x[0], 1, 1e-12);
  EXPECT_NEAR(x[1], 0, 1e-12);
  EXPECT_NEAR(x[2], 3, 1e-12);
}

TEST(DebyeFit, RecoversADebyeMediumOnItsLadder)
{
  // Water-like (e_inf 4.9, a pole of 75.2 near 10 GHz) plus a conductivity, the pole on the fit's
  // ladder (two a decade from a decade below the band to a decade above), so that the medium is
  // exactly representable and must come back.
  DebyeFitOptions o;
  const double l0 = std::log10(o.minFrequency) - 1, l1 = std::log10(o.maxFrequency) + 1;
  const int n = int(std::ceil((l1 - l0) * 2)) + 1;
  const double tau = 1 / (2 * M_PI * std::pow(10.0, l0 + (l1 - l0) * (n - 2) / double(n - 1)));
  DebyeModel truth;
  truth.epsInfinity = 4.9;
  truth.conductivity = 0.5;
  truth.poles = { { 75.2, tau } };
  const DebyeModel fit = fitDebye([&](double f) { return truth.complexPermittivity(f); }, o);
  for (double f : { 64e6, 900e6, 2.45e9 })
  {
    EXPECT_LT(std::abs(fit.complexPermittivity(f) / truth.complexPermittivity(f) - 1.0), 1e-6) << f;
  }
  EXPECT_NEAR(fit.conductivity, 0.5, 1e-4);
}

TEST(DebyeFit, EveryTissueReproducesColeColeAtTheDosimetryFrequencies)
{
  // Courant step of a 0.5 mm cubic grid: dx / (c sqrt 3).
  const double courant = 0.5e-3 / (299792458.0 * std::sqrt(3.0));
  double worst = 0;
  for (const auto& t : defaultTissueProperties().tissues())
  {
    const DebyeModel m = fitDebye([&](double f) { return t.complexPermittivity(f); });
    ASSERT_FALSE(m.poles.empty()) << t.name;
    for (const auto& p : m.poles)
    {
      EXPECT_GT(p.tau, courant) << t.name;
      EXPECT_GT(p.delta, 0) << t.name;
    }
    for (double f : { 64e6, 128e6, 900e6, 2450e6 })
    {
      const Dielectric cc = t.dielectricAt(f);
      const Dielectric d = dielectricOf(m.complexPermittivity(f), f);
      const double es = std::abs(d.conductivity / cc.conductivity - 1);
      const double ee = std::abs(d.relativePermittivity / cc.relativePermittivity - 1);
      worst = std::max({ worst, es, ee });
      EXPECT_LT(es, 0.005) << t.name << " conductivity at " << f;
      EXPECT_LT(ee, 0.005) << t.name << " permittivity at " << f;
    }
  }
  std::printf("worst relative error of the Debye fits at 64-2450 MHz: %.4f\n", worst);
}
