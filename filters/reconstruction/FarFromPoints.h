// A conservative "nothing near" test for a point set, cheaper than a kD-tree query.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace gravida
{

// Which parts of space are certainly farther than `radius` from every point of a set: a grid of
// cells (about radius / 4 wide) marking the cells that hold a point, dilated by enough cells to
// cover the radius. far(q) is true only when no point lies within `radius` of q (a point in a
// cell more than `Reach` cells away along some axis is more than Reach - 1 cells, i.e. more
// than the radius plus a cell, away), so it can skip an exact query without changing its answer.
class FarFromPoints
{
public:
  FarFromPoints(const std::vector<Eigen::Vector3d>& points, double radius);

  /// True only when no point lies within `radius` (given at construction, or less) of q.
  bool far(const Eigen::Vector3d& q, double radius) const
  {
    if (Near.empty())
    {
      return true;
    }
    if (radius > Radius)
    {
      return false; // not known: ask the exact query
    }
    int c[3];
    for (int d = 0; d < 3; ++d)
    {
      const double x = std::floor((q[d] - Lo[d]) / Cell);
      if (!(x >= 0) || x >= N[d])
      {
        return true; // beyond the padding, which is wider than the radius
      }
      c[d] = static_cast<int>(x);
    }
    return !Near[linear(c[0], c[1], c[2])];
  }

private:
  std::size_t linear(int i, int j, int k) const
  {
    return i + static_cast<std::size_t>(N[0]) * (j + static_cast<std::size_t>(N[1]) * k);
  }
  double Radius = 0, Cell = 1;
  int Reach = 0;
  Eigen::Vector3d Lo{ 0, 0, 0 };
  int N[3] = { 0, 0, 0 };
  std::vector<char> Near; ///< empty: no points at all
};

} // namespace gravida
