#include "DebyeFit.h"

#include "TissueProperties.h"

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace gravida
{

std::complex<double> DebyeModel::complexPermittivity(double frequency) const
{
  const double w = 2 * M_PI * frequency;
  const std::complex<double> j(0, 1);
  std::complex<double> e = epsInfinity;
  for (const auto& p : poles)
  {
    e += p.delta / (1.0 + j * w * p.tau);
  }
  return e + conductivity / (j * w * VacuumPermittivity);
}

std::vector<double> nonNegativeLeastSquares(const std::vector<std::vector<double>>& rows,
  const std::vector<double>& rhs)
{
  const Eigen::Index m = Eigen::Index(rows.size()), n = rows.empty() ? 0 : Eigen::Index(rows[0].size());
  Eigen::MatrixXd A(m, n);
  Eigen::VectorXd b(m);
  for (Eigen::Index i = 0; i < m; ++i)
  {
    for (Eigen::Index k = 0; k < n; ++k)
    {
      A(i, k) = rows[std::size_t(i)][std::size_t(k)];
    }
    b(i) = rhs[std::size_t(i)];
  }
  // Columns scaled to unit norm (the fit's columns differ by many orders of magnitude).
  Eigen::VectorXd scale(n);
  for (Eigen::Index k = 0; k < n; ++k)
  {
    scale(k) = A.col(k).norm() > 0 ? 1.0 / A.col(k).norm() : 1.0;
    A.col(k) *= scale(k);
  }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(std::size_t(n), false);
  const double tol = 1e-12 * std::max(1.0, b.norm());
  auto solvePassive = [&]()
  {
    std::vector<Eigen::Index> p;
    for (Eigen::Index k = 0; k < n; ++k)
    {
      if (passive[std::size_t(k)])
      {
        p.push_back(k);
      }
    }
    Eigen::MatrixXd Ap(m, Eigen::Index(p.size()));
    for (std::size_t c = 0; c < p.size(); ++c)
    {
      Ap.col(Eigen::Index(c)) = A.col(p[c]);
    }
    const Eigen::VectorXd zp = Ap.colPivHouseholderQr().solve(b);
    Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
    for (std::size_t c = 0; c < p.size(); ++c)
    {
      z(p[c]) = zp(Eigen::Index(c));
    }
    return z;
  };
  for (int outer = 0; outer < 3 * int(n) + 10; ++outer)
  {
    const Eigen::VectorXd w = A.transpose() * (b - A * x);
    Eigen::Index best = -1;
    double bestW = tol;
    for (Eigen::Index k = 0; k < n; ++k)
    {
      if (!passive[std::size_t(k)] && w(k) > bestW)
      {
        bestW = w(k);
        best = k;
      }
    }
    if (best < 0)
    {
      break;
    }
    passive[std::size_t(best)] = true;
    for (int inner = 0; inner < 3 * int(n) + 10; ++inner)
    {
      Eigen::VectorXd z = solvePassive();
      bool feasible = true;
      double alpha = 1;
      for (Eigen::Index k = 0; k < n; ++k)
      {
        if (passive[std::size_t(k)] && z(k) <= 0)
        {
          feasible = false;
          alpha = std::min(alpha, x(k) / (x(k) - z(k)));
        }
      }
      if (feasible)
      {
        x = z;
        break;
      }
      x += alpha * (z - x);
      for (Eigen::Index k = 0; k < n; ++k)
      {
        if (passive[std::size_t(k)] && x(k) <= 1e-15)
        {
          passive[std::size_t(k)] = false;
          x(k) = 0;
        }
      }
    }
  }
  std::vector<double> out(static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k)
  {
    out[std::size_t(k)] = std::max(0.0, x(k)) * scale(k);
  }
  return out;
}

DebyeModel fitDebye(const std::function<std::complex<double>(double)>& permittivity,
  const DebyeFitOptions& o)
{
  if (!(o.minFrequency > 0) || !(o.maxFrequency > o.minFrequency) || o.samples < 4 ||
      !(o.polesPerDecade > 0) || !(o.ladderMargin >= 0))
  {
    throw std::invalid_argument("a Debye fit needs a band 0 < min < max, at least 4 samples and a pole ladder");
  }
  const double l0 = std::log10(o.minFrequency) - o.ladderMargin;
  const double l1 = std::log10(o.maxFrequency) + o.ladderMargin;
  const int nPoles = int(std::ceil((l1 - l0) * o.polesPerDecade)) + 1;
  std::vector<double> taus;
  for (int p = 0; p < nPoles; ++p)
  {
    const double f = std::pow(10.0, l0 + (l1 - l0) * p / double(nPoles - 1));
    if (1 / (2 * M_PI * f) > o.minimumTau)
    {
      taus.push_back(1 / (2 * M_PI * f));
    }
  }
  // Unknowns: e_inf, sigma, d_1..d_P. Rows: Re and Im of each sample, over |e*|.
  std::vector<std::vector<double>> rows;
  std::vector<double> rhs;
  const std::complex<double> j(0, 1);
  for (int s = 0; s < o.samples; ++s)
  {
    const double f = std::pow(10.0, std::log10(o.minFrequency) +
      (std::log10(o.maxFrequency) - std::log10(o.minFrequency)) * s / double(o.samples - 1));
    const double w = 2 * M_PI * f;
    const std::complex<double> e = permittivity(f);
    const double weight = 1 / std::abs(e);
    std::vector<double> re(taus.size() + 2), im(taus.size() + 2);
    re[0] = weight;
    im[0] = 0;
    const std::complex<double> cond = 1.0 / (j * w * VacuumPermittivity);
    re[1] = weight * cond.real();
    im[1] = weight * cond.imag();
    for (std::size_t p = 0; p < taus.size(); ++p)
    {
      const std::complex<double> t = 1.0 / (1.0 + j * w * taus[p]);
      re[p + 2] = weight * t.real();
      im[p + 2] = weight * t.imag();
    }
    rows.push_back(re);
    rhs.push_back(weight * (e.real() - 1)); // the first unknown is e_inf - 1 >= 0
    rows.push_back(im);
    rhs.push_back(weight * e.imag());
  }
  const std::vector<double> x = nonNegativeLeastSquares(rows, rhs);
  DebyeModel m;
  m.epsInfinity = 1 + x[0];
  m.conductivity = x[1];
  for (std::size_t p = 0; p < taus.size(); ++p)
  {
    if (x[p + 2] > 0)
    {
      m.poles.push_back({ x[p + 2], taus[p] });
    }
  }
  return m;
}

} // namespace gravida
