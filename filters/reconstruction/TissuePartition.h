// The partition of space between all tissues (docs/reconstruction.md, step 5): at every point,
// the tissue whose MLS function is lowest, and its margin over the best competitor, for
// PartitionMesher.
#pragma once

#include "FarFromPoints.h"
#include "FieldOfView.h"
#include "MlsSurface.h"
#include "PartitionMesher.h"
#include "PointCloudIndex.h"
#include "TissueSampling.h"

#include <vtkSMPTools.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

namespace gravida
{

// The MLS surface lies within half a slice of the face samples (between the staircase treads),
// and two grid steps more cover the interpolation: points farther than this from every sample
// of a tissue are not on its surface, and the label map gives their side.
inline double surfaceReach(const LabelMap& labels, const ReconstructionOptions& o)
{
  return 0.5 * labels.geometry.spacing.maxCoeff() + 2.0 * o.resolution;
}

// The multi-tissue partition: at q, the MLS function of every tissue with samples within h;
// tissues without nearby samples take -h inside their voxels and +h outside.
constexpr double MinWeight = 0.5; // sum of Wendland weights; 1 is one sample at distance 0

struct Moments
{
  double w = 0, pn = 0, pp = 0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
};

class TissuePartition
{
public:
  TissuePartition(const LabelMap& labels,
    const std::vector<TissueSamples>& tissues,
    double h,
    double reach,
    bool sphereFit,
    double minSupport,
    bool bounded,
    const Eigen::Vector3d& boundReach)
    : Labels(labels)
    , Tissues(tissues)
    , H(h)
    , Reach2(reach * reach)
    , SphereFit(sphereFit)
    , View(labels.geometry)
  {
    for (std::size_t t = 0; t < tissues.size(); ++t)
    {
      for (std::size_t i = 0; i < tissues[t].points.size(); ++i)
      {
        All.push_back(tissues[t].points[i]);
        AllNormals.push_back(tissues[t].normals[i]);
        Owner.push_back(static_cast<int>(t));
      }
    }
    Index = std::make_unique<PointCloudIndex>(All);
    AllFar = std::make_unique<FarFromPoints>(All, H);
    ToIndex = labels.geometry.indexToWorldMatrix().inverse();
    Bounded = bounded;
    BoundReach = boundReach;
    RegionOf.assign(65536, static_cast<std::uint16_t>(tissues.size()));
    for (std::size_t t = 0; t < tissues.size(); ++t)
    {
      RegionOf[tissues[t].label] = static_cast<std::uint16_t>(t);
    }
    // With a minimum support (the adaptive option), each sample's own support for the
    // meshing: where the tissue is thinner than the support across (the nearest of its samples
    // facing the other way, the other wall of a lateral ventricle 5 mm away), a fit over the
    // whole support spans both walls and the caps of the slab, and the tissue comes out too
    // thick (+23 % for a slab of 5 x 36 x 12.6 mm at 1 x 1 x 4 mm); there the support shrinks
    // to 0.9 x the thickness, never below `minSupport`. Otherwise every sample has h.
    Support.assign(All.size(), H);
    if (minSupport > 0 && minSupport < H)
    {
      vtkSMPTools::For(0,
        static_cast<vtkIdType>(All.size()),
        [&](vtkIdType b, vtkIdType e)
        {
          std::vector<std::pair<std::size_t, double>> found;
          for (vtkIdType i = b; i < e; ++i)
          {
            Index->withinRadius(All[i], H, found);
            double t2 = H * H;
            for (const auto& [j, d2] : found)
            {
              if (Owner[j] == Owner[i] && d2 < t2 && AllNormals[j].dot(AllNormals[i]) < -0.5)
              {
                t2 = d2;
              }
            }
            Support[i] = std::clamp(AdaptiveFactor * std::sqrt(t2), minSupport, H);
          }
        });
    }
  }

  LabelValue voxelLabel(const Eigen::Vector3d& q) const
  {
    const Eigen::Vector3d ijk = ToIndex * (q - Labels.geometry.origin);
    int idx[3];
    for (int d = 0; d < 3; ++d)
    {
      idx[d] = static_cast<int>(std::lround(ijk[d]));
      if (idx[d] < 0 || idx[d] >= Labels.geometry.size[d])
      {
        return 0;
      }
    }
    return Labels.at(idx[0], idx[1], idx[2]);
  }

  /// The partition at q when no tissue has a sample within the reach, as nodeFrom gives it
  /// there: every tissue's function is -h in its voxels and h elsewhere, so q belongs to the
  /// tissue of its voxel (or the background) with the margin 2h.
  PartitionNode labelNode(const Eigen::Vector3d& q) const
  {
    const LabelValue here = voxelLabel(q);
    PartitionNode node;
    node.region = static_cast<std::uint16_t>(Tissues.size());
    for (std::size_t s = 0; s < Tissues.size(); ++s)
    {
      if (Tissues[s].label == here)
      {
        node.region = static_cast<std::uint16_t>(s);
      }
    }
    node.margin = static_cast<float>(H + H); // nodeFrom: min(second, h) + h, or 2 x h
    return node;
  }

  /// The partition at q: the tissue (its index, or the background: the number of tissues) that
  /// q belongs to, and the margin over the best competitor.
  PartitionNode nodeAt(const Eigen::Vector3d& q) const
  {
    Scratch& z = scratch();
    z.near.clear();
    z.within.clear();
    // Far from every sample (the centres of many skipped blocks) the radius query finds nothing.
    if (!AllFar->far(q, H))
    {
      Index->withinRadius(q, H, z.found);
      gather(z.found, z.near);
      for (std::size_t k = 0; k < z.found.size(); ++k)
      {
        z.within.push_back({ static_cast<std::uint32_t>(k), z.found[k].second });
      }
    }
    return nodeFrom(q, z.near.data(), z.within.data(), z.within.size(), z);
  }

  /// nodeAt(q) at every point of a small cluster (a block of the marching grid): one kD-tree
  /// query gathers the samples within reach of the whole cluster (copied next to each other),
  /// and each point scans that short, contiguous list instead of walking the tree.
  void nodeBlock(const std::vector<Eigen::Vector3d>& qs, std::vector<PartitionNode>& values) const
  {
    values.resize(qs.size());
    if (qs.empty())
    {
      return;
    }
    Box3 box;
    for (const auto& q : qs)
    {
      box.extend(q);
    }
    const Eigen::Vector3d c = box.center();
    const double r = 0.5 * box.size().norm();
    Scratch& z = scratch();
    Index->withinRadius(c, r + H + 1e-9 * (1.0 + r + H), z.found);
    gather(z.found, z.near);
    const Candidate* near = z.near.data();
    const std::size_t count = z.near.size();
    // Each octant of the block scans only the candidates within reach of it, in the same order,
    // so every point finds the same samples in the same order as before.
    z.octantOf.resize(qs.size());
    Box3 octants[8];
    for (std::size_t p = 0; p < qs.size(); ++p)
    {
      const Eigen::Vector3d& q = qs[p];
      z.octantOf[p] = (q[0] > c[0] ? 1u : 0u) | (q[1] > c[1] ? 2u : 0u) | (q[2] > c[2] ? 4u : 0u);
      octants[z.octantOf[p]].extend(q);
    }
    z.px.resize(count);
    z.py.resize(count);
    z.pz.resize(count);
    z.d2.resize(count);
    z.reachable.resize(count);
    z.within.resize(count);
    double* px = z.px.data();
    double* py = z.py.data();
    double* pz = z.pz.data();
    double* d2 = z.d2.data();
    std::uint32_t* reachable = z.reachable.data();
    Neighbour* within = z.within.data();
    const double h2 = H * H;
    for (std::uint32_t octant = 0; octant < 8; ++octant)
    {
      const Box3& ob = octants[octant];
      if (!ob.valid())
      {
        continue;
      }
      const Eigen::Vector3d oc = ob.center();
      const double reach = 0.5 * ob.size().norm() + H;
      const double reach2 = reach * reach * (1.0 + 1e-9) + 1e-9;
      std::size_t n = 0;
      for (std::size_t k = 0; k < count; ++k)
      {
        if ((near[k].position - oc).squaredNorm() <= reach2)
        {
          reachable[n] = static_cast<std::uint32_t>(k);
          px[n] = near[k].position[0];
          py[n] = near[k].position[1];
          pz[n] = near[k].position[2];
          ++n;
        }
      }
      for (std::size_t p = 0; p < qs.size(); ++p)
      {
        if (z.octantOf[p] != octant)
        {
          continue;
        }
        if (Bounded && noTissueAround(qs[p]))
        {
          // The bound leaves only the background here: nodeFrom's answer without the samples.
          values[p] = { static_cast<std::uint16_t>(Tissues.size()), static_cast<float>(H + H) };
          continue;
        }
        const double qx = qs[p][0], qy = qs[p][1], qz = qs[p][2];
        for (std::size_t k = 0; k < n; ++k)
        {
          const double dx = px[k] - qx, dy = py[k] - qy, dz = pz[k] - qz;
          d2[k] = dx * dx + dy * dy + dz * dz;
        }
        std::size_t found = 0;
        double nearest2 = 1e300;
        for (std::size_t k = 0; k < n; ++k)
        {
          if (d2[k] < h2) // as nanoflann's radius search
          {
            within[found++] = { reachable[k], d2[k] };
            nearest2 = d2[k] < nearest2 ? d2[k] : nearest2;
          }
        }
        if (nearest2 > Reach2)
        {
          // No tissue is fitted here (about half the band's nodes): nodeFrom's answer without
          // scanning the samples.
          values[p] = labelNode(qs[p]);
          continue;
        }
        values[p] = nodeFrom(qs[p], near, within, found, z);
      }
    }
  }

private:
  // A sample near the point being evaluated, copied out of the big arrays so that the scans of
  // a block read one short contiguous list.
  struct Candidate
  {
    Eigen::Vector3d position, normal;
    int owner;
    double support;
  };
  struct Neighbour
  {
    std::uint32_t candidate;
    double d2;
  };
  // Per-thread working memory, allocated once.
  struct Scratch
  {
    std::vector<std::pair<std::size_t, double>> found;
    std::vector<Candidate> near;
    std::vector<Neighbour> within;
    std::vector<std::uint32_t> octantOf, reachable;
    std::vector<double> px, py, pz, d2;
    std::vector<Moments> m;
    std::vector<double> nearestD2;
    std::vector<std::uint32_t> nearestIndex;
    std::vector<int> touched;
    std::vector<double> clamp;
    std::vector<int> clamped;
  };
  static Scratch& scratch()
  {
    thread_local Scratch z;
    return z;
  }

  void gather(const std::vector<std::pair<std::size_t, double>>& found,
    std::vector<Candidate>& near) const
  {
    near.resize(found.size());
    for (std::size_t k = 0; k < found.size(); ++k)
    {
      const std::size_t i = found[k].first;
      near[k] = { All[i], AllNormals[i], Owner[i], Support[i] };
    }
  }

  /// The partition at q from the `count` samples `within` the support (indices into `near`,
  /// with squared distances), in the order the radius query returned them.
  PartitionNode nodeFrom(const Eigen::Vector3d& q,
    const Candidate* near,
    const Neighbour* within,
    std::size_t count,
    Scratch& z) const
  {
    const std::size_t T = Tissues.size();
    if (z.m.size() != T)
    {
      z.m.assign(T, Moments{});
      z.nearestD2.assign(T, 1e300);
      z.nearestIndex.assign(T, 0);
    }
    Moments* m = z.m.data();
    double* nearestD2 = z.nearestD2.data();
    std::uint32_t* nearestIndex = z.nearestIndex.data();
    z.touched.clear();
    for (std::size_t j = 0; j < count; ++j)
    {
      const std::uint32_t k = within[j].candidate;
      const double d2 = within[j].d2;
      const int o = near[k].owner;
      if (nearestD2[o] == 1e300)
      {
        z.touched.push_back(o);
      }
      if (d2 < nearestD2[o])
      {
        nearestD2[o] = d2;
        nearestIndex[o] = k;
      }
    }
    // The label map's bound: a tissue may reach a fraction of a voxel (BoundReach, per axis)
    // beyond its own voxels' boxes, no farther; the background always may. There its function
    // is at least the distance (mm) to the wall of that grown region, negative inside it, so
    // that the fits may move a surface within the cells where its label meets another (between
    // the slices too) but not grow a fin, a frill or a long flat end beyond them, nor carry a
    // thin tissue across cells of the background; and a node the wall excludes a tissue from
    // keeps a margin as small as its distance to the wall, so the contour lies at the wall
    // instead of snapping back by a whole edge. (The bound first took the labels of the 8
    // voxel centres of q's cell: the same on the fine axes, but one-sided on nodes that lie on
    // a voxel plane, and a whole slice along the thick axis; figures in docs/reconstruction.md.)
    if (z.clamp.size() != T)
    {
      z.clamp.assign(T, 1e300);
    }
    double* clampOf = z.clamp.data();
    z.clamped.clear();
    if (Bounded)
    {
      boundAround(q,
        [&](std::uint16_t r, double wall)
        {
          if (clampOf[r] == 1e300)
          {
            z.clamped.push_back(r);
          }
          clampOf[r] = std::min(clampOf[r], wall);
        });
    }
    // A tissue takes part only within h of the bound's wall (beyond it, its function would be
    // at least h, and no tissue's function matters above h).
    auto allowed = [&](std::size_t s) { return !Bounded || clampOf[s] < 1e300; };
    auto bounded = [&](std::size_t s, double value) { return Bounded ? std::max(value, clampOf[s]) : value; };
    // Per tissue, only the sheet nearest to q (see MlsSurface::plane). Positions relative to q.
    // A tissue whose nearest sample is beyond the reach gets no fit here (f below): its samples
    // are skipped, and only its presence within the support counts (about half the band's nodes
    // lie beyond the reach of every tissue).
    for (std::size_t j = 0; j < count; ++j)
    {
      const Candidate& c = near[within[j].candidate];
      const int o = c.owner;
      if (nearestD2[o] > Reach2 || !allowed(o)) // a tissue the bound rules out needs no fit
      {
        continue;
      }
      const Eigen::Vector3d& ni = c.normal;
      if (ni.dot(near[nearestIndex[o]].normal) < MlsSurface::SheetCosine)
      {
        continue;
      }
      const double wi = wendlandWeight(std::sqrt(within[j].d2), c.support);
      if (wi <= 0)
      {
        continue;
      }
      const Eigen::Vector3d x = c.position - q;
      Moments& a = m[o];
      a.w += wi;
      a.p += wi * x;
      a.n += wi * ni;
      a.pn += wi * x.dot(ni);
      a.pp += wi * x.squaredNorm();
    }
    const LabelValue here = voxelLabel(q);
    auto f = [&](std::size_t s)
    {
      const Moments& a = m[s];
      // Near the edge of the support a handful of far samples makes an unstable fit (stray
      // sheets): below a minimum total weight the label map decides the side instead.
      // Nor is a fit farther than the reach from the tissue's own samples: its surface lies
      // within half a slice of them, so there the fit can only add stray sheets.
      if (nearestD2[s] <= Reach2 && a.w >= MinWeight && a.n.squaredNorm() > 1e-24 * a.w * a.w)
      {
        const Eigen::Vector3d P = a.p / a.w, N = a.n / a.w;
        if (SphereFit)
        {
          // Algebraic sphere s(x) = u0 + u.x + u4 |x|^2 fitted to points and normals (APSS,
          // Guennebaud & Gross 2007), in coordinates centred at q; value s(0) / |grad s(0)|.
          const double den = a.pp / a.w - P.squaredNorm();
          const double u4 = den > 1e-12 ? 0.5 * (a.pn / a.w - P.dot(N)) / den : 0.0;
          const Eigen::Vector3d u = N - 2.0 * u4 * P;
          const double u0 = -u.dot(P) - u4 * a.pp / a.w;
          const double g = u.norm();
          if (g > 1e-9)
          {
            return bounded(s, u0 / g);
          }
        }
        // The plane of seed 001: f(q) = n(q).(q - c(q)), with q at the origin.
        return bounded(s, -N.normalized().dot(P));
      }
      return here == Tissues[s].label ? -H : H;
    };
    // The partition: q belongs to the tissue with the lowest f, or to the background (whose
    // function is minus the lowest f) when every f is positive. A tissue's region function is
    // the difference to its best competitor, so two tissues that meet get exactly opposite
    // values and their surfaces coincide instead of crossing. With no tissue near, every f is
    // taken as h (outside all by the label map).
    std::size_t best = T;
    double lowest = H, second = 1e300;
    bool any = false;
    for (std::size_t s = 0; s < T; ++s)
    {
      // Present: a sample within the support (the nearest one always has a weight), or q in
      // the tissue's voxels.
      if ((nearestD2[s] < 1e300 || here == Tissues[s].label) && allowed(s))
      {
        const double fs = f(s);
        if (!any || fs < lowest)
        {
          second = any ? lowest : second;
          lowest = fs;
          best = s;
        }
        else
        {
          second = std::min(second, fs);
        }
        any = true;
      }
    }
    // Ready for the next point: only the tissues seen here were touched.
    for (int o : z.touched)
    {
      m[o] = Moments{};
      nearestD2[o] = 1e300;
    }
    for (int o : z.clamped)
    {
      clampOf[o] = 1e300;
    }
    PartitionNode node;
    if (lowest < 0)
    {
      node.region = static_cast<std::uint16_t>(best);
      node.margin = static_cast<float>(std::min(second, -lowest) - lowest);
    }
    else
    {
      node.region = static_cast<std::uint16_t>(T); // the background
      node.margin = static_cast<float>(2.0 * lowest);
    }
    return node;
  }

  // Calls visit(region, wall) for the tissues of the 27 voxels around q (the nearest voxel and
  // its neighbours) whose grown boxes' wall is nearer than h: wall is the distance (mm, the
  // largest over the axes along which q lies beyond the voxel's box) from q to the box grown by
  // BoundReach voxels, negative inside it; inside the voxel's own box, -1e299 (no bound).
  template <typename F>
  void boundAround(const Eigen::Vector3d& q, const F& visit) const
  {
    const Eigen::Vector3d ijk = ToIndex * (q - Labels.geometry.origin);
    int c[3];
    for (int d = 0; d < 3; ++d)
    {
      c[d] = static_cast<int>(std::lround(ijk[d]));
    }
    const auto& n = Labels.geometry.size;
    const auto& sp = Labels.geometry.spacing;
    for (int k = std::max(0, c[2] - 1); k <= std::min(n[2] - 1, c[2] + 1); ++k)
      for (int j = std::max(0, c[1] - 1); j <= std::min(n[1] - 1, c[1] + 1); ++j)
        for (int i = std::max(0, c[0] - 1); i <= std::min(n[0] - 1, c[0] + 1); ++i)
        {
          const std::uint16_t r = RegionOf[Labels.at(i, j, k)];
          if (r >= Tissues.size())
          {
            continue;
          }
          const int v[3] = { i, j, k };
          double wall = -1e299;
          for (int d = 0; d < 3; ++d)
          {
            // Along an axis where q lies within the voxel's extent, the tissue's region goes on
            // (or ends at another axis's wall): only the axes q lies beyond count.
            const double beyond = std::abs(ijk[d] - v[d]) - 0.5;
            if (beyond > 0)
            {
              wall = std::max(wall, (beyond - BoundReach[d]) * sp[d]);
            }
          }
          if (wall < H)
          {
            visit(r, wall);
          }
        }
  }

  bool noTissueAround(const Eigen::Vector3d& q) const
  {
    bool any = false;
    boundAround(q, [&](std::uint16_t, double) { any = true; });
    return !any;
  }

public:
  const FieldOfView& fieldOfView() const { return View; }
  /// The samples of every tissue, and their kD-tree.
  const std::vector<Eigen::Vector3d>& samples() const { return All; }
  const PointCloudIndex& index() const { return *Index; }

private:
  const LabelMap& Labels;
  const std::vector<TissueSamples>& Tissues;
  double H;
  double Reach2;
  bool SphereFit;
  FieldOfView View;
  std::vector<Eigen::Vector3d> All, AllNormals;
  std::vector<int> Owner;
  std::vector<double> Support;
  static constexpr double AdaptiveFactor = 0.9;
  std::unique_ptr<PointCloudIndex> Index;
  std::unique_ptr<FarFromPoints> AllFar;
  Eigen::Matrix3d ToIndex;
  bool Bounded = false;
  Eigen::Vector3d BoundReach; ///< voxels beyond a tissue's own, per index axis (boundReachPerAxis)
  std::vector<std::uint16_t> RegionOf; ///< per label value: tissue index, or the background
};

} // namespace gravida
