#include "PointCloudIndex.h"

#include "Box3.h"

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

namespace gravida
{
namespace
{
struct Cloud
{
  const std::vector<Eigen::Vector3d>& pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return pts[i][static_cast<int>(d)]; }
  template <class B>
  bool kdtree_get_bbox(B&) const
  {
    return false;
  }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 3, std::size_t>;
} // namespace

// The points sorted into cubic cells (compressed rows: the points of cell c are
// Sorted[Start[c] .. Start[c + 1])), with their coordinates copied in that order.
struct CellGrid
{
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double cell = 1;
  int n[3] = { 1, 1, 1 };
  std::vector<std::uint32_t> start, sorted;
  std::vector<Eigen::Vector3d> position;

  explicit CellGrid(const std::vector<Eigen::Vector3d>& p)
  {
    Box3 box;
    for (const auto& x : p)
    {
      box.extend(x);
    }
    // Half the spacing the points would have if they filled the box evenly: samples of a
    // surface fill it far more thinly, so the ball of a point's k nearest spans a few cells.
    const Eigen::Vector3d size = box.size().cwiseMax(1e-9);
    const double volume = size.prod();
    cell = std::max(0.5 * std::cbrt(volume / static_cast<double>(p.size())), 1e-6 * size.maxCoeff());
    // At most about four cells per point.
    while ((size / cell).array().ceil().prod() > 4.0 * static_cast<double>(p.size()) + 64.0)
    {
      cell *= 1.25;
    }
    origin = box.lo;
    for (int d = 0; d < 3; ++d)
    {
      n[d] = std::max(1, static_cast<int>(std::ceil(size[d] / cell)));
    }
    const std::size_t cells = static_cast<std::size_t>(n[0]) * n[1] * n[2];
    start.assign(cells + 1, 0);
    std::vector<std::uint32_t> cellOf(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
    {
      cellOf[i] = static_cast<std::uint32_t>(cellIndex(p[i]));
      ++start[cellOf[i] + 1];
    }
    for (std::size_t c = 0; c < cells; ++c)
    {
      start[c + 1] += start[c];
    }
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    sorted.resize(p.size());
    position.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
    {
      const std::uint32_t at = fill[cellOf[i]]++;
      sorted[at] = static_cast<std::uint32_t>(i);
      position[at] = p[i];
    }
  }
  int axisCell(double x, int d) const
  {
    return std::clamp(static_cast<int>(std::floor((x - origin[d]) / cell)), 0, n[d] - 1);
  }
  std::size_t cellIndex(const Eigen::Vector3d& x) const
  {
    return (static_cast<std::size_t>(axisCell(x[2], 2)) * n[1] + axisCell(x[1], 1)) * n[0] + axisCell(x[0], 0);
  }
};

struct PointCloudIndex::Impl
{
  Cloud cloud;
  Tree tree;
  mutable std::once_flag gridOnce;
  mutable std::unique_ptr<CellGrid> grid;
  explicit Impl(const std::vector<Eigen::Vector3d>& p)
    : cloud{ p }
    , tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(12))
  {
    if (!p.empty())
    {
      tree.buildIndex();
    }
  }
};

PointCloudIndex::PointCloudIndex(const std::vector<Eigen::Vector3d>& points)
  : D(std::make_unique<Impl>(points))
{
}

PointCloudIndex::~PointCloudIndex() = default;

std::size_t PointCloudIndex::size() const
{
  return D->cloud.pts.size();
}

void PointCloudIndex::nearest(const Eigen::Vector3d& q, std::size_t k, std::vector<std::size_t>& indices,
  std::vector<double>& squaredDistances) const
{
  k = std::min(k, size());
  indices.resize(k);
  squaredDistances.resize(k);
  if (k == 0)
  {
    return;
  }
  const std::size_t n = D->tree.knnSearch(q.data(), k, indices.data(), squaredDistances.data());
  indices.resize(n);
  squaredDistances.resize(n);
}

void PointCloudIndex::nearest(const Eigen::Vector3d& q, std::size_t k, std::size_t ordered,
  std::vector<std::size_t>& indices, std::vector<double>& squaredDistances, Cursor& cursor) const
{
  k = std::min(k, size());
  indices.clear();
  squaredDistances.clear();
  if (k == 0)
  {
    return;
  }
  std::call_once(D->gridOnce, [this]() { D->grid = std::make_unique<CellGrid>(D->cloud.pts); });
  const CellGrid& g = *D->grid;
  auto& found = cursor.found;
  double r = cursor.radius > 0 && std::isfinite(cursor.radius) ? cursor.radius : g.cell;
  // Every point of a cell within the radius; a point outside the grid's box is clamped to
  // its border cells, so the box of cells scanned is that of the ball, clamped.
  for (;;)
  {
    found.clear();
    const double r2 = r * r;
    int lo[3], hi[3];
    bool wholeGrid = true;
    for (int d = 0; d < 3; ++d)
    {
      lo[d] = g.axisCell(q[d] - r, d);
      hi[d] = g.axisCell(q[d] + r, d);
      wholeGrid = wholeGrid && lo[d] == 0 && hi[d] == g.n[d] - 1;
    }
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
      {
        const std::size_t row = (static_cast<std::size_t>(z) * g.n[1] + y) * g.n[0];
        const std::uint32_t b = g.start[row + lo[0]], e = g.start[row + hi[0] + 1];
        for (std::uint32_t at = b; at < e; ++at)
        {
          const double d2 = (g.position[at] - q).squaredNorm();
          if (d2 <= r2)
          {
            found.emplace_back(d2, g.sorted[at]);
          }
        }
      }
    if (found.size() >= k || wholeGrid)
    {
      break;
    }
    r *= 1.5;
  }
  if (found.size() < k)
  {
    // Only when the whole grid was scanned with too small a ball: every point, brute force.
    found.clear();
    for (std::size_t i = 0; i < size(); ++i)
    {
      found.emplace_back((D->cloud.pts[i] - q).squaredNorm(), static_cast<std::uint32_t>(i));
    }
  }
  if (found.size() > k)
  {
    std::nth_element(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(k - 1), found.end());
    found.resize(k);
  }
  // The next query, near this one, needs about the ball of this one's k-th nearest.
  double kth = 0;
  for (const auto& f : found)
  {
    kth = std::max(kth, f.first);
  }
  cursor.radius = 1.05 * std::sqrt(kth) + 1e-9;
  ordered = std::min(ordered, found.size());
  if (ordered < found.size())
  {
    std::nth_element(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(ordered), found.end());
  }
  std::sort(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(ordered));
  for (const auto& [d2, i] : found)
  {
    indices.push_back(i);
    squaredDistances.push_back(d2);
  }
}

void PointCloudIndex::withinRadius(
  const Eigen::Vector3d& q, double radius, std::vector<std::pair<std::size_t, double>>& found) const
{
  found.clear();
  if (size() == 0)
  {
    return;
  }
  nanoflann::SearchParams params;
  params.sorted = false;
  D->tree.radiusSearch(q.data(), radius * radius, found, params);
}

double PointCloudIndex::nearestDistance(const Eigen::Vector3d& q) const
{
  if (size() == 0)
  {
    return std::numeric_limits<double>::infinity();
  }
  std::size_t i;
  double d2;
  D->tree.knnSearch(q.data(), 1, &i, &d2);
  return std::sqrt(d2);
}

} // namespace gravida
