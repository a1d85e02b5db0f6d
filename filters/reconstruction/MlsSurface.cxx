#include "MlsSurface.h"

#include <Eigen/Eigenvalues>

#include <vtkSMPTools.h>

#include <algorithm>
#include <cmath>

namespace gravida
{

MlsSurface::MlsSurface(const std::vector<Eigen::Vector3d>& points,
  const std::vector<Eigen::Vector3d>& normals,
  double support,
  bool sphereFit)
  : MlsSurface(points, normals, support, sphereFit, std::make_shared<PointCloudIndex>(points))
{
}

MlsSurface::MlsSurface(const std::vector<Eigen::Vector3d>& points,
  const std::vector<Eigen::Vector3d>& normals,
  double support,
  bool sphereFit,
  std::shared_ptr<const PointCloudIndex> index)
  : Points(points)
  , Normals(normals)
  , H(support)
  , SphereFit(sphereFit)
  , Index(std::move(index))
{
}

bool MlsSurface::plane(const Eigen::Vector3d& q, Plane& out, std::ptrdiff_t exclude) const
{
  thread_local std::vector<std::pair<std::size_t, double>> found;
  Index->withinRadius(q, H, found);
  return planeFrom(found, out, exclude);
}

bool MlsSurface::planeFrom(const std::vector<std::pair<std::size_t, double>>& found,
  Plane& out,
  std::ptrdiff_t exclude) const
{
  // Only the sheet nearest to q: samples whose normals face away from the nearest sample's lie
  // on the other side of a thin structure (a 2 mm CSF layer seen with a 6 mm support), and
  // averaging both sides would cancel the normal.
  std::ptrdiff_t nearest = -1;
  double best = 1e300;
  for (const auto& [i, d2] : found)
  {
    if (static_cast<std::ptrdiff_t>(i) != exclude && d2 < best)
    {
      best = d2;
      nearest = static_cast<std::ptrdiff_t>(i);
    }
  }
  if (nearest < 0)
  {
    return false;
  }
  const Eigen::Vector3d reference = Normals[nearest];
  Eigen::Vector3d c = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
  double wsum = 0;
  int count = 0;
  for (const auto& [i, d2] : found)
  {
    if (static_cast<std::ptrdiff_t>(i) == exclude || Normals[i].dot(reference) < SheetCosine)
    {
      continue;
    }
    const double w = wendlandWeight(std::sqrt(d2), H);
    if (w <= 0)
    {
      continue;
    }
    c += w * Points[i];
    n += w * Normals[i];
    wsum += w;
    ++count;
  }
  if (wsum <= 0 || n.squaredNorm() < 1e-24)
  {
    return false;
  }
  out.center = c / wsum;
  out.normal = n.normalized();
  out.weight = wsum;
  out.count = count;
  return true;
}

Eigen::Vector3d MlsSurface::project(const Eigen::Vector3d& q, int iterations, double epsilon) const
{
  Eigen::Vector3d x = q;
  Plane p;
  thread_local std::vector<std::pair<std::size_t, double>> found;
  for (int it = 0; it < iterations; ++it)
  {
    // One neighbourhood per step, for the plane and the sphere alike.
    Index->withinRadius(x, H, found);
    if (!planeFrom(found, p))
    {
      break;
    }
    Eigen::Vector3d next = x - (x - p.center).dot(p.normal) * p.normal;
    if (SphereFit)
    {
      // Algebraic sphere through the same neighbourhood (Guennebaud & Gross 2007).
      double w = 0, pn = 0, pp = 0;
      Eigen::Vector3d P = Eigen::Vector3d::Zero(), N = Eigen::Vector3d::Zero();
      for (const auto& [i, d2] : found)
      {
        if (Normals[i].dot(p.normal) < SheetCosine)
        {
          continue;
        }
        const double wi = wendlandWeight(std::sqrt(d2), H);
        const Eigen::Vector3d y = Points[i] - x;
        w += wi;
        P += wi * y;
        N += wi * Normals[i];
        pn += wi * y.dot(Normals[i]);
        pp += wi * y.squaredNorm();
      }
      if (w > 0)
      {
        P /= w;
        N /= w;
        const double den = pp / w - P.squaredNorm();
        const double u4 = den > 1e-12 ? 0.5 * (pn / w - P.dot(N)) / den : 0.0;
        const Eigen::Vector3d u = N - 2.0 * u4 * P;
        const double u0 = -u.dot(P) - u4 * pp / w;
        if (std::abs(u4) > 1e-9)
        {
          const Eigen::Vector3d c = -u / (2.0 * u4);
          const double r2 = c.squaredNorm() - u0 / u4;
          if (r2 > 0 && c.norm() > 1e-12)
          {
            next = x + c - c.normalized() * std::sqrt(r2) * (c.norm() > 0 ? 1.0 : 0.0);
            // The point of the sphere nearest to x (x is the origin here): c - r c/|c|.
          }
        }
        else if (u.norm() > 1e-12)
        {
          next = x - (u0 / u.squaredNorm()) * u;
        }
      }
    }
    const double step = (next - x).norm();
    x = next;
    if (step < epsilon)
    {
      break;
    }
  }
  return x;
}

double MlsSurface::implicit(const Eigen::Vector3d& q, bool& supported) const
{
  Plane p;
  supported = plane(q, p);
  return supported ? p.normal.dot(q - p.center) : 0.0;
}

std::vector<Eigen::Vector3d> estimatePcaNormals(const std::vector<Eigen::Vector3d>& points,
  const std::vector<Eigen::Vector3d>& orientation, int k)
{
  if (points.empty())
  {
    return {};
  }
  return estimatePcaNormals(points, orientation, k, PointCloudIndex(points));
}

std::vector<Eigen::Vector3d> estimatePcaNormals(const std::vector<Eigen::Vector3d>& points,
  const std::vector<Eigen::Vector3d>& orientation,
  int k,
  const PointCloudIndex& index)
{
  std::vector<Eigen::Vector3d> normals(points.size(), Eigen::Vector3d::UnitZ());
  if (points.empty())
  {
    return normals;
  }
  vtkSMPTools::For(0, static_cast<vtkIdType>(points.size()), [&](vtkIdType b, vtkIdType e) {
    std::vector<std::size_t> idx;
    std::vector<double> d2;
    PointCloudIndex::Cursor cursor; // the samples come in spatial order
    for (vtkIdType i = b; i < e; ++i)
    {
      index.nearest(points[i], static_cast<std::size_t>(k), OrientationVoters, idx, d2, cursor);
      // The side this sample faces: the vote of its nearest neighbours' orientations, nearer
      // ones weighing more; the sample's own orientation on a tie.
      const std::size_t voters = std::min<std::size_t>(idx.size(), OrientationVoters);
      double reach2 = 0;
      for (std::size_t m = 0; m < voters; ++m)
      {
        reach2 = std::max(reach2, d2[m]);
      }
      const double reach = 1.5 * std::sqrt(reach2) + 1e-12;
      Eigen::Vector3d side = Eigen::Vector3d::Zero();
      for (std::size_t m = 0; m < voters; ++m)
      {
        side += wendlandWeight(std::sqrt(d2[m]), reach) * orientation[idx[m]].normalized();
      }
      side = side.squaredNorm() > 1e-24 ? side.normalized() : orientation[i].normalized();
      // The covariance of the neighbours on this side's sheet only: the other side of a plate
      // or limb thinner than the neighbourhood faces away and would tilt the plane.
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      std::size_t used = 0;
      for (std::size_t j : idx)
      {
        if (orientation[j].dot(side) > SheetOrientation * orientation[j].norm())
        {
          mean += points[j];
          ++used;
        }
      }
      mean /= static_cast<double>(std::max<std::size_t>(1, used));
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (std::size_t j : idx)
      {
        if (orientation[j].dot(side) > SheetOrientation * orientation[j].norm())
        {
          const Eigen::Vector3d d = points[j] - mean;
          cov += d * d.transpose();
        }
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
      Eigen::Vector3d n = eig.eigenvectors().col(0); // smallest eigenvalue first
      if (used < 3 || !n.allFinite())
      {
        n = side;
      }
      const double vote = n.dot(side);
      normals[i] = vote >= 0 ? n : -n;
    }
  });
  return normals;
}

MlsFilterReport filterPointSet(std::vector<Eigen::Vector3d>& points, std::vector<Eigen::Vector3d>& normals,
  const MlsFilterOptions& o)
{
  return filterPointSet(points, normals, o, nullptr);
}

MlsFilterReport filterPointSet(std::vector<Eigen::Vector3d>& points,
  std::vector<Eigen::Vector3d>& normals,
  const MlsFilterOptions& o,
  std::shared_ptr<const PointCloudIndex> tree,
  std::vector<int>* tags)
{
  // `tree` indexes `points` as they are; it is dropped whenever they change. A pass that
  // removes nothing leaves the points, and its tree serves the next step.
  MlsFilterReport report;
  const double h = o.support;
  // The starting bound: half the support, decreasing quadratically to the threshold.
  const double b0 = std::max(o.outlierThreshold, 0.5 * h);
  for (int it = 0; it < o.outlierIterations && !points.empty(); ++it)
  {
    const double s = o.outlierIterations > 1 ? double(o.outlierIterations - 1 - it) / (o.outlierIterations - 1) : 0.0;
    const double bound = o.outlierThreshold + (b0 - o.outlierThreshold) * s * s;
    std::vector<char> keep(points.size(), 1);
    if (!tree)
    {
      tree = std::make_shared<PointCloudIndex>(points);
    }
    {
      const MlsSurface mls(points, normals, h, false, tree);
      vtkSMPTools::For(0, static_cast<vtkIdType>(points.size()), [&](vtkIdType b, vtkIdType e) {
        MlsSurface::Plane p;
        for (vtkIdType i = b; i < e; ++i)
        {
          if (!mls.plane(points[i], p, i) || p.count < o.minNeighbours)
          {
            keep[i] = 2; // isolated
            continue;
          }
          if (std::abs((points[i] - p.center).dot(p.normal)) > bound)
          {
            keep[i] = 0;
          }
        }
      });
    }
    if (std::all_of(keep.begin(), keep.end(), [](char c) { return c == 1; }))
    {
      continue;
    }
    tree.reset();
    std::vector<Eigen::Vector3d> np, nn;
    std::vector<int> nt;
    np.reserve(points.size());
    nn.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      if (keep[i] == 1)
      {
        np.push_back(points[i]);
        nn.push_back(normals[i]);
        if (tags)
        {
          nt.push_back((*tags)[i]);
        }
      }
      else if (!tags || (*tags)[i] >= 0)
      {
        ++(keep[i] == 2 ? report.isolated : report.outliers);
      }
    }
    points.swap(np);
    normals.swap(nn);
    if (tags)
    {
      tags->swap(nt);
    }
  }
  // Normals anew after outlier removal, and again after smoothing (seed 001: after each major
  // step).
  if (points.empty())
  {
    return report;
  }
  if (!tree)
  {
    tree = std::make_shared<PointCloudIndex>(points);
  }
  if (o.normalsAfterOutliers)
  {
    normals = estimatePcaNormals(points, normals, o.normalNeighbours, *tree);
  }
  // Smoothing: every sample onto the PSS it defines.
  {
    std::vector<Eigen::Vector3d> projected(points.size());
    {
      const MlsSurface mls(points, normals, h, o.sphereFit, tree);
      vtkSMPTools::For(0, static_cast<vtkIdType>(points.size()), [&](vtkIdType b, vtkIdType e) {
        for (vtkIdType i = b; i < e; ++i)
        {
          projected[i] = mls.project(points[i]);
        }
      });
    }
    tree.reset();
    points.swap(projected);
    if (o.normalsAfterSmoothing)
    {
      normals = estimatePcaNormals(points, normals, o.normalNeighbours);
    }
  }
  return report;
}

} // namespace gravida
