// Contours an implicit function into a closed, outward-oriented triangle mesh: sampling on a
// regular grid (parallel, in a narrow band around the surface), flying edges at the zero level,
// then Newton projection of every vertex onto the zero set, so the vertices lie on the exact
// surface to within `tolerance`. Vertices whose projection would fold a triangle over (slivers
// where the surface runs close to grid nodes) keep their interpolated positions; with
// `restoreCrossings`, so do the corners of triangles that cross others (two sheets of a thin part
// projected through each other, found by CGAL), and then the mesh never overlaps itself.
#pragma once

#include "Box3.h"
#include "Progress.h"
#include "TriangleMesh.h"

#include <functional>
#include <vector>

namespace gravida
{

struct ImplicitMeshOptions
{
  double spacing = 0.5;     ///< grid step (mm); error before projection ~ spacing^2 * curvature
  int projectionSteps = 4;  ///< Newton steps per vertex (0: keep the linear interpolation)
  double tolerance = 1e-6;  ///< stop projecting a vertex when |f| is below this (mm)
  /// Bound on |grad f|: blocks whose centre value exceeds it times their half-diagonal are not
  /// sampled (narrow band). f must never overestimate the distance to its zero set by more.
  double lipschitz = 1.5;
  int blockSize = 8; ///< samples per block edge for the narrow-band test
  /// After the projection, find the triangles that cross each other (CGAL's self-intersection
  /// test) and give their corners back their interpolated positions, until none crosses. Off by
  /// default: the test costs about 3-5 s per million triangles on one core (the 32-week
  /// phantom's 15 truth surfaces, 3.5 M triangles: 25 -> 37 s), and only thin parts cross.
  bool restoreCrossings = false;
  /// When set, decides instead of the Lipschitz test whether a block (centre, half-diagonal) may
  /// hold surface; skipped blocks take f at their centre, which must then have the right sign.
  std::function<bool(const Eigen::Vector3d& center, double halfDiagonal)> blockMayHoldSurface;
};

/// Negative inside. The box must hold the whole zero set with a margin of one grid step.
TriangleMesh meshImplicitFunction(const std::function<double(const Eigen::Vector3d&)>& f,
  const Box3& box, const ImplicitMeshOptions& options = {}, const ProgressCallback& progress = {});

} // namespace gravida
