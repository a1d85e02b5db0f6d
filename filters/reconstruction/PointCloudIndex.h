// A kD-tree over 3-D points (nanoflann) for the k-nearest and fixed-radius queries of the
// reconstruction: PCA normals, MLS neighbourhoods, narrow-band tests. Queries are thread-safe.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace gravida
{

class PointCloudIndex
{
public:
  /// Keeps a reference to `points`: they must outlive the index and not move.
  explicit PointCloudIndex(const std::vector<Eigen::Vector3d>& points);
  ~PointCloudIndex();

  /// The k nearest points (fewer when the cloud is smaller), nearest first.
  void nearest(const Eigen::Vector3d& q, std::size_t k, std::vector<std::size_t>& indices,
    std::vector<double>& squaredDistances) const;
  /// A caller's state for a run of k-nearest queries in spatial order: the radius the last one
  /// needed, and working memory.
  struct Cursor
  {
    double radius = 0;
    std::vector<std::pair<double, std::uint32_t>> found;
  };
  /// The same k nearest (ties by index), the `ordered` nearest of them first and nearest first,
  /// the others after them in no order; from a uniform grid of the points (built on the first
  /// such query) scanned out to the radius the previous query of `cursor` needed, grown until
  /// it holds k points. For large k (PCA normals: 50-120) it is faster than the kD-tree's
  /// k-nearest search, whose result set is kept sorted.
  void nearest(const Eigen::Vector3d& q, std::size_t k, std::size_t ordered, std::vector<std::size_t>& indices,
    std::vector<double>& squaredDistances, Cursor& cursor) const;
  /// Every point within `radius`, as (index, squared distance), unsorted.
  void withinRadius(const Eigen::Vector3d& q, double radius,
    std::vector<std::pair<std::size_t, double>>& found) const;
  /// Distance to the nearest point (infinity for an empty cloud).
  double nearestDistance(const Eigen::Vector3d& q) const;
  std::size_t size() const;

private:
  struct Impl;
  std::unique_ptr<Impl> D;
};

} // namespace gravida
