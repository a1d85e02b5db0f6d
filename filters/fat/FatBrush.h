// The fat layer's sculpting brush (seed 000 section 3.3, eq. (1)-(2)): for a brush centre q on the
// skin, every skin vertex p within the support radius h moves along its normal by
//
//   alpha * w(|q - p|),   w(r) = (1 - r/h)^4 (4 r/h + 1)   (Wendland's C2 kernel, w(0) = 1),
//
// one application per stroke point, the normals updated between applications. A negative alpha
// removes fat, never below the original skin (the thickness along the original normal stays >= 0).
// No-fat vertices never move: there skin and fat stay attached and bound fat pockets (Fig. 3).
//
// The sculpted skin keeps the original's points, in the same order (moved), and its triangles, so
// that the fat volume between the two surfaces and every later stage can map between them. The
// kernel is plain C++ on Eigen, single-threaded and in a fixed order: a replay of the same strokes
// gives the same bits. Callers: `gravida fat` and the workstation's brush (issue 17).
#pragma once

#include "TriangleMesh.h"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <vector>

namespace gravida
{

/// A stroke: the brush applied once at each of its points (LPS mm), radius h and depth alpha (mm).
struct FatStroke
{
  std::vector<Eigen::Vector3d> points;
  double radius = 30;
  double depth = 2;
};

/// Where skin and fat stay attached: points, and polylines (LPS mm).
struct NoFatMarks
{
  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<Eigen::Vector3d>> lines;
};

/// Wendland's C2 kernel with support h: (1 - r/h)^4 (4 r/h + 1) for 0 <= r < h, 0 beyond. Its
/// integral over the plane is pi h^2 / 7.
double wendlandKernel(double r, double h);

class FatSculpture
{
public:
  /// `skin`: the original skin (triangles outward; open or closed), finite points. Throws
  /// std::invalid_argument for an empty mesh, a non-finite point or a triangle index out of range.
  explicit FatSculpture(const TriangleMesh& skin);
  ~FatSculpture();
  FatSculpture(FatSculpture&&) noexcept;

  /// One application of the brush at the skin vertex nearest to `q` (of the original skin):
  /// radius h (mm, > 0), depth alpha (mm, finite; negative removes). Returns how many vertices
  /// moved. Throws std::invalid_argument for a radius that is not positive or a non-finite input.
  std::size_t apply(const Eigen::Vector3d& q, double radius, double depth);
  /// apply() at each of the stroke's points in turn; returns the moves summed.
  std::size_t apply(const FatStroke& stroke);

  /// No-fat vertices: each point marks the vertex nearest to it; each line (a polyline) marks
  /// every vertex within `reach` mm of it (0: half the mean edge length, so that a line drawn on
  /// the skin marks one row of vertices). Marks add up; a marked vertex returns to the original
  /// skin. Returns how many vertices are marked in all.
  std::size_t markNoFat(const std::vector<Eigen::Vector3d>& points,
    const std::vector<std::vector<Eigen::Vector3d>>& lines,
    double reach = 0);
  std::size_t markNoFat(const NoFatMarks& marks, double reach = 0)
  {
    return markNoFat(marks.points, marks.lines, reach);
  }
  const std::vector<std::uint8_t>& noFat() const;

  /// The sculpted skin: the original's points moved, its triangles.
  const TriangleMesh& sculpted() const;
  const TriangleMesh& original() const;
  /// Per vertex, mm: the sculpted point's height over the original skin along the original normal.
  std::vector<double> thickness() const;
  /// The current unit vertex normals (area-weighted), one per point.
  const std::vector<Eigen::Vector3d>& normals() const;
  /// The mean edge length of the original skin (mm).
  double meanEdgeLength() const;
  /// Distance from q to the original skin's nearest vertex (mm): how far a stroke point lies off
  /// the skin.
  double distanceToSkin(const Eigen::Vector3d& q) const;

private:
  struct Impl;
  std::unique_ptr<Impl> D;
};

} // namespace gravida
