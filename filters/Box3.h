// An axis-aligned box in LPS millimetres: bounds of shapes, regions and sample sets.
#pragma once

#include <Eigen/Core>

namespace gravida
{

/// An axis-aligned box, for culling evaluations far from a shape.
struct Box3
{
  Eigen::Vector3d lo{ 1e300, 1e300, 1e300 };
  Eigen::Vector3d hi{ -1e300, -1e300, -1e300 };
  void extend(const Eigen::Vector3d& p)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void extend(const Box3& b)
  {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  Box3 padded(double r) const
  {
    Box3 b = *this;
    b.lo.array() -= r;
    b.hi.array() += r;
    return b;
  }
  bool contains(const Eigen::Vector3d& p) const
  {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  }
  bool valid() const { return (lo.array() <= hi.array()).all(); }
  bool intersects(const Box3& b) const
  {
    return (lo.array() <= b.hi.array()).all() && (b.lo.array() <= hi.array()).all();
  }
  /// Distance to the box from outside (0 inside): a lower bound of the distance to anything in it.
  double distanceOutside(const Eigen::Vector3d& p) const
  {
    return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).norm();
  }
  Eigen::Vector3d size() const { return hi - lo; }
  Eigen::Vector3d center() const { return 0.5 * (lo + hi); }
};

} // namespace gravida
