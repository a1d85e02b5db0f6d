// A multi-pole Debye model fitted to a tissue's Cole-Cole permittivity over a band, for FDTD codes
// that have Debye media and no Cole-Cole (gprMax's #add_dispersion_debye):
//
//   e*(w) = e_inf + sum_p d_p / (1 + j w tau_p) + sigma / (j w e0)
//
// The relaxation times are fixed on a logarithmic ladder around the band (two a decade); e_inf - 1,
// sigma and the d_p are the non-negative least-squares fit (Lawson-Hanson) of the real and
// imaginary parts, each sample weighted by 1 / |e*|, so the error is relative: a passive medium
// (e_inf >= 1, every pole and the conductivity non-negative), stable in FDTD.
#pragma once

#include <complex>
#include <functional>
#include <vector>

namespace gravida
{

struct DebyePole
{
  double delta = 0; ///< e_s - e_inf of the pole
  double tau = 0;   ///< relaxation time, s
};

struct DebyeModel
{
  double epsInfinity = 1;
  double conductivity = 0; ///< static, S/m
  std::vector<DebyePole> poles; ///< only those with delta > 0
  std::complex<double> complexPermittivity(double frequency) const;
};

struct DebyeFitOptions
{
  double minFrequency = 50e6; ///< Hz, the band fitted
  double maxFrequency = 3e9;
  int samples = 80;           ///< log-spaced in the band
  double polesPerDecade = 2;  ///< the ladder of relaxation times
  double ladderMargin = 1;    ///< decades of poles beyond each end of the band
  /// s: no pole faster than this (an FDTD grid's time step and a margin); 0: none
  double minimumTau = 0;
};

/// Throws std::invalid_argument for a band that is not 0 < min < max or too few samples.
DebyeModel fitDebye(const std::function<std::complex<double>(double)>& permittivity,
  const DebyeFitOptions& options = {});

/// Non-negative least squares: min |A x - b| with x >= 0 (Lawson and Hanson 1974).
std::vector<double> nonNegativeLeastSquares(const std::vector<std::vector<double>>& rows,
  const std::vector<double>& rhs);

} // namespace gravida
