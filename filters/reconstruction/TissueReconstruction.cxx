#include "TissueReconstruction.h"

#include "BoundarySampling.h"
#include "LabelHistogram.h"
#include "MeshVoxelization.h"
#include "MlsSurface.h"
#include "PartitionMesher.h"
#include "PointCloudIndex.h"
#include "PoissonSurface.h"
#include "VtkMeshConversion.h"

#include <vtkDiscreteFlyingEdges3D.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iomanip>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace gravida
{
namespace
{
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0)
{
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A padded binary mask of one label in voxel index space (one voxel of background all round).
vtkSmartPointer<vtkImageData> paddedMask(const LabelMap& labels, LabelValue label)
{
  const auto& n = labels.geometry.size;
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n[0] + 2, n[1] + 2, n[2] + 2);
  image->SetOrigin(-1, -1, -1);
  image->SetSpacing(1, 1, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* v = static_cast<unsigned char*>(image->GetScalarPointer());
  std::fill(v, v + static_cast<std::size_t>(n[0] + 2) * (n[1] + 2) * (n[2] + 2), 0);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
      {
        v[(i + 1) + static_cast<std::size_t>(n[0] + 2) * ((j + 1) + static_cast<std::size_t>(n[1] + 2) * (k + 1))] =
          labels.at(i, j, k) == label ? 1 : 0;
      }
  return image;
}

TriangleMesh indexToWorld(TriangleMesh mesh, const ImageGeometry& g)
{
  for (auto& p : mesh.points)
  {
    p = g.indexToWorld(p);
  }
  if (computeMeshProperties(mesh).signedVolume < 0)
  {
    flipOrientation(mesh);
  }
  return mesh;
}

// Flying edges (plain or discrete) on the padded mask, geometry only.
template <typename TContour>
vtkSmartPointer<TContour> maskContour(const LabelMap& labels, LabelValue label, double value)
{
  auto fe = vtkSmartPointer<TContour>::New();
  fe->SetInputData(paddedMask(labels, label));
  fe->SetValue(0, value);
  fe->ComputeNormalsOff();
  fe->ComputeGradientsOff();
  fe->ComputeScalarsOff();
  return fe;
}

TriangleMesh marchingCubes(const LabelMap& labels, LabelValue label)
{
  auto fe = maskContour<vtkFlyingEdges3D>(labels, label, 0.5);
  fe->Update();
  return indexToWorld(toTriangleMesh(fe->GetOutput()), labels.geometry);
}

TriangleMesh slicerChain(const LabelMap& labels, LabelValue label)
{
  // As vtkBinaryLabelmapToClosedSurfaceConversionRule: discrete flying edges on the padded
  // label in index space, windowed sinc with pass band 10^(-4 * 0.5) and 20 + 40 * 0.5
  // iterations, normalised coordinates, then the index-to-world transform.
  auto fe = maskContour<vtkDiscreteFlyingEdges3D>(labels, label, 1.0);
  vtkNew<vtkWindowedSincPolyDataFilter> smooth;
  smooth->SetInputConnection(fe->GetOutputPort());
  const double factor = 0.5;
  smooth->SetNumberOfIterations(static_cast<int>(20 + factor * 40));
  smooth->SetPassBand(std::pow(10.0, -4.0 * factor));
  smooth->BoundarySmoothingOff();
  smooth->FeatureEdgeSmoothingOff();
  smooth->NonManifoldSmoothingOn();
  smooth->NormalizeCoordinatesOn();
  smooth->Update();
  return indexToWorld(toTriangleMesh(smooth->GetOutput()), labels.geometry);
}

// Signed distance (mm) to the field of view, the box of the voxels' extents: negative inside.
// Where the image border cuts a tissue nothing is known beyond it, so every surface is closed
// by the border planes (a flat cap) instead of a guess that leaves the image.
class FieldOfView
{
public:
  explicit FieldOfView(const ImageGeometry& g)
    : Origin(g.origin)
    , ToIndex(g.indexToWorldMatrix().inverse())
    , Spacing(g.spacing)
  {
    for (int d = 0; d < 3; ++d)
    {
      Last[d] = g.size[d] - 0.5;
    }
  }
  double distance(const Eigen::Vector3d& q) const
  {
    const Eigen::Vector3d ijk = ToIndex * (q - Origin);
    Eigen::Vector3d d;
    for (int a = 0; a < 3; ++a)
    {
      d[a] = Spacing[a] * std::max(-0.5 - ijk[a], ijk[a] - Last[a]);
    }
    const double outside = d.cwiseMax(0.0).norm();
    return outside > 0 ? outside : d.maxCoeff();
  }

private:
  Eigen::Vector3d Origin;
  Eigen::Matrix3d ToIndex;
  Eigen::Vector3d Spacing, Last;
};

// Which parts of space are certainly farther than `radius` from every point of a set: a grid of
// cells (about radius / 4 wide) marking the cells that hold a point, dilated by enough cells to
// cover the radius. far(q) is true only when no point lies within `radius` of q (a point in a
// cell more than `Reach` cells away along some axis is more than Reach - 1 cells, i.e. more
// than the radius plus a cell, away), so it can skip an exact query without changing its answer.
class FarFromPoints
{
public:
  FarFromPoints(const std::vector<Eigen::Vector3d>& points, double radius)
    : Radius(radius)
  {
    Box3 box;
    for (const auto& p : points)
    {
      box.extend(p);
    }
    if (points.empty() || !(radius > 0))
    {
      return;
    }
    // A quarter of the radius, or coarser so that the grid stays within about 16 million cells
    // (a fine ultrasound grid: h ~ 1 mm over 20 cm), which only makes the test less selective.
    const Eigen::Vector3d extent = box.size().array() + 4.0 * radius;
    Cell = std::max(radius / 4.0, std::cbrt(extent.prod() / 16e6));
    Reach = static_cast<int>(std::ceil(radius / Cell)) + 1;
    Lo = box.lo.array() - (Reach + 1) * Cell;
    for (int d = 0; d < 3; ++d)
    {
      N[d] = static_cast<int>(std::floor((box.hi[d] - Lo[d]) / Cell)) + Reach + 2;
    }
    std::vector<char> occupied(static_cast<std::size_t>(N[0]) * N[1] * N[2], 0);
    for (const auto& p : points)
    {
      int c[3];
      for (int d = 0; d < 3; ++d)
      {
        c[d] = std::clamp(static_cast<int>(std::floor((p[d] - Lo[d]) / Cell)), 0, N[d] - 1);
      }
      occupied[linear(c[0], c[1], c[2])] = 1;
    }
    // Chebyshev dilation by Reach cells, one axis at a time (running counts along each line).
    std::vector<int> run;
    for (int axis = 0; axis < 3; ++axis)
    {
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      const int len = N[axis];
      run.assign(len + 1, 0);
      for (int u = 0; u < N[a1]; ++u)
        for (int v = 0; v < N[a2]; ++v)
        {
          int c[3];
          c[a1] = u;
          c[a2] = v;
          for (int i = 0; i < len; ++i)
          {
            c[axis] = i;
            run[i + 1] = run[i] + occupied[linear(c[0], c[1], c[2])];
          }
          for (int i = 0; i < len; ++i)
          {
            c[axis] = i;
            const int lo = std::max(0, i - Reach), hi = std::min(len, i + Reach + 1);
            occupied[linear(c[0], c[1], c[2])] = run[hi] - run[lo] > 0 ? 1 : 0;
          }
        }
    }
    Near = std::move(occupied);
  }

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

// The MLS samples of one tissue after filtering.
struct TissueSamples
{
  LabelValue label = 0;
  std::vector<Eigen::Vector3d> points, normals;
  std::unique_ptr<PointCloudIndex> index;
};

// The MLS surface lies within half a slice of the face samples (between the staircase treads),
// and two grid steps more cover the interpolation: points farther than this from every sample
// of a tissue are not on its surface, and the label map gives their side.
double surfaceReach(const LabelMap& labels, const ReconstructionOptions& o)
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
    double minSupport)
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
    // With a minimum support (the adaptive option), each sample's own support for the
    // meshing: where the tissue is thinner than the support across (the nearest of its samples
    // facing the other way, the other wall of a lateral ventricle 5 mm away), a fit over the
    // whole support spans both walls and the caps of the slab, and the tissue comes out too
    // thick (+23 % for a slab of 5 x 36 x 12.6 mm at 1 x 1 x 4 mm); there the support shrinks
    // to 0.9 x the thickness, never below `minSupport`. Otherwise every sample has h.
    Support.assign(All.size(), H);
    if (minSupport > 0 && minSupport < H)
    {
      vtkSMPTools::For(0, static_cast<vtkIdType>(All.size()), [&](vtkIdType b, vtkIdType e) {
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
    // Per tissue, only the sheet nearest to q (see MlsSurface::plane). Positions relative to q.
    // A tissue whose nearest sample is beyond the reach gets no fit here (f below): its samples
    // are skipped, and only its presence within the support counts (about half the band's nodes
    // lie beyond the reach of every tissue).
    for (std::size_t j = 0; j < count; ++j)
    {
      const Candidate& c = near[within[j].candidate];
      const int o = c.owner;
      if (nearestD2[o] > Reach2)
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
    auto f = [&](std::size_t s) {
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
            return u0 / g;
          }
        }
        // The plane of seed 001: f(q) = n(q).(q - c(q)), with q at the origin.
        return -N.normalized().dot(P);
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
      if (nearestD2[s] < 1e300 || here == Tissues[s].label)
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
};

// Samples of every tissue with voxels, taken, oriented and filtered per interface once, so that
// the two tissues on either side of an interface share the very same samples (with opposite
// normals) and their surfaces coincide. Fills the sample counts, filter figures and times of
// `out`; a tissue left with too few samples gets a warning and no entry.
std::vector<TissueSamples> filteredSamples(const LabelMap& labels,
  std::vector<TissueSurface>& out,
  const ReconstructionOptions& o,
  const ProgressCallback& progress)
{
  std::vector<LabelValue> active;
  for (const auto& s : out)
  {
    if (s.labelVolume > 0)
    {
      active.push_back(s.label);
    }
  }
  auto t0 = Clock::now();
  std::vector<InterfaceSamples> interfaces = sampleInterfaces(labels, active);
  const double sampling = since(t0);
  std::map<LabelValue, TissueSamples> byLabel;
  std::map<LabelValue, TissueSurface*> surfaceOf;
  for (auto& s : out)
  {
    surfaceOf[s.label] = &s;
    s.secondsSampling += sampling / std::max<std::size_t>(1, active.size());
  }
  // Each interface is filtered with the tissue of its two that has fewer samples (its owner; the
  // background owns none), together with the samples of that tissue's other interfaces near it:
  // the neighbourhoods of the PCA normals, the Plane Fit Criterion and the smoothing are those of
  // the owner's whole surface, not of a patch of it (an eye touches the body, the brain and the
  // CSF: three patches of 90-555 samples alone, with k = 120, got poor normals and planes). Both
  // tissues of an interface still get the very same filtered samples.
  std::map<LabelValue, std::size_t> rawCount;
  for (auto& face : interfaces)
  {
    for (LabelValue v : { face.lower, face.upper })
    {
      if (surfaceOf.count(v))
      {
        rawCount[v] += face.samples.points.size();
        surfaceOf[v]->samples += face.samples.points.size();
      }
    }
  }
  auto ownerOf = [&](const InterfaceSamples& f)
  {
    if (!surfaceOf.count(f.lower))
    {
      return f.upper;
    }
    if (!surfaceOf.count(f.upper))
    {
      return f.lower;
    }
    return rawCount[f.lower] <= rawCount[f.upper] ? f.lower : f.upper;
  };
  std::map<LabelValue, std::vector<std::size_t>> owned;
  for (std::size_t i = 0; i < interfaces.size(); ++i)
  {
    owned[ownerOf(interfaces[i])].push_back(i);
  }
  // Filtered samples per interface, normals outward from its lower label.
  std::vector<std::vector<Eigen::Vector3d>> kept(interfaces.size()), keptNormals(interfaces.size());
  const double contextReach = 2.0 * o.support;
  int done = 0;
  for (const auto& [owner, mine] : owned)
  {
    reportProgress(progress, 0.5 * done++ / std::max<std::size_t>(1, owned.size()), "filtering samples");
    t0 = Clock::now();
    // The owner's cloud: the samples of the interfaces it owns (tagged with the interface) and,
    // as context (tag -1), those of its other interfaces within twice the support of them;
    // hints outward from the owner.
    std::vector<Eigen::Vector3d> pts, hints;
    std::vector<int> tags;
    auto add = [&](std::size_t i, int tag,
                 const std::function<bool(const Eigen::Vector3d&, const Eigen::Vector3d&)>& take)
    {
      const InterfaceSamples& f = interfaces[i];
      const double sign = owner == f.lower ? 1.0 : -1.0;
      for (std::size_t j = 0; j < f.samples.points.size(); ++j)
      {
        const Eigen::Vector3d hint = sign * f.samples.outward[j];
        if (take(f.samples.points[j], hint))
        {
          pts.push_back(f.samples.points[j]);
          hints.push_back(hint);
          tags.push_back(tag);
        }
      }
    };
    for (std::size_t i : mine)
    {
      add(i, static_cast<int>(i), [](const Eigen::Vector3d&, const Eigen::Vector3d&) { return true; });
    }
    if (pts.empty())
    {
      continue;
    }
    {
      const std::vector<Eigen::Vector3d> own = pts; // the index refers to it while pts grows
      const PointCloudIndex ownIndex(own);
      const FarFromPoints ownFar(own, contextReach);
      // Context faces the way the owned samples near it face: the other side of a thin plate
      // (the placenta's uterine side behind its fluid side) is not context.
      std::vector<std::size_t> nearest;
      std::vector<double> d2;
      for (std::size_t i = 0; i < interfaces.size(); ++i)
      {
        const InterfaceSamples& f = interfaces[i];
        if ((f.lower == owner || f.upper == owner) && ownerOf(f) != owner)
        {
          add(i, -1, [&](const Eigen::Vector3d& q, const Eigen::Vector3d& hint)
            {
              if (ownFar.far(q, contextReach))
              {
                return false;
              }
              ownIndex.nearest(q, 1, nearest, d2);
              return !nearest.empty() && d2[0] <= contextReach * contextReach &&
                     hint.dot(hints[nearest[0]]) > 0; // an owned sample's hint
            });
        }
      }
    }
    const int k = std::min<int>(o.neighbours, static_cast<int>(pts.size()));
    // One kD-tree of the raw samples for their normals and the first outlier pass.
    const auto tree = std::make_shared<PointCloudIndex>(pts);
    std::vector<Eigen::Vector3d> normals = estimatePcaNormals(pts, hints, std::max(k, 3), *tree);
    const double tNormals = since(t0);
    t0 = Clock::now();
    if (pts.size() >= 16)
    {
      MlsFilterOptions fo;
      fo.support = o.support;
      fo.outlierThreshold = o.outlierThreshold;
      fo.normalNeighbours = std::max(k, 3);
      fo.sphereFit = o.fit == MlsFit::Sphere;
      filterPointSet(pts, normals, fo, tree, &tags);
    }
    const double tFilter = since(t0);
    for (std::size_t j = 0; j < pts.size(); ++j)
    {
      if (tags[j] >= 0)
      {
        const InterfaceSamples& f = interfaces[tags[j]];
        kept[tags[j]].push_back(pts[j]);
        keptNormals[tags[j]].push_back(owner == f.lower ? normals[j] : Eigen::Vector3d(-normals[j]));
      }
    }
    // The owner and the tissues across the interfaces it owns share the times of this cloud.
    std::vector<LabelValue> concerned;
    for (std::size_t i : mine)
    {
      const std::size_t removed = interfaces[i].samples.points.size() - kept[i].size();
      for (LabelValue v : { interfaces[i].lower, interfaces[i].upper })
      {
        if (surfaceOf.count(v))
        {
          surfaceOf[v]->outliers += removed;
          if (std::find(concerned.begin(), concerned.end(), v) == concerned.end())
          {
            concerned.push_back(v);
          }
        }
      }
    }
    for (LabelValue v : concerned)
    {
      surfaceOf[v]->secondsNormals += tNormals;
      surfaceOf[v]->secondsFiltering += tFilter;
    }
  }
  for (std::size_t i = 0; i < interfaces.size(); ++i)
  {
    const InterfaceSamples& face = interfaces[i];
    for (LabelValue v : { face.lower, face.upper })
    {
      if (!surfaceOf.count(v))
      {
        continue; // the background side
      }
      TissueSamples& ts = byLabel[v];
      ts.label = v;
      const double sign = v == face.lower ? 1.0 : -1.0; // outward from v
      for (std::size_t j = 0; j < kept[i].size(); ++j)
      {
        ts.points.push_back(kept[i][j]);
        ts.normals.push_back(sign * keptNormals[i][j]);
      }
    }
  }
  std::vector<TissueSamples> samples;
  for (auto& [v, ts] : byLabel)
  {
    if (ts.points.size() < 16)
    {
      surfaceOf[v]->warnings.push_back("label " + std::to_string(v) + " has only " +
                                       std::to_string(ts.points.size()) +
                                       " samples after filtering: too few for a surface");
      continue;
    }
    samples.push_back(std::move(ts));
  }
  // Indices refer to the sample vectors: build them once those no longer move.
  for (auto& ts : samples)
  {
    ts.index = std::make_unique<PointCloudIndex>(ts.points);
  }
  return samples;
}

// The diameter of the largest disc of the mesh that holds no sample: twice the largest distance
// from a vertex to its nearest sample. An intact sampling of voxel faces gives about a slice
// thickness; a side of a tissue cut by the field of view gives the width of the cut.
// Vertices within `capReach` of the field of view's border are left out: the caps there have no
// samples by construction (border faces are not sampled), they are not holes.
double largestHole(const TriangleMesh& mesh,
  const PointCloudIndex& samples,
  const FieldOfView& view,
  double capReach)
{
  std::vector<double> d(mesh.points.size(), 0.0);
  vtkSMPTools::For(0,
    static_cast<vtkIdType>(d.size()),
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType i = b; i < e; ++i)
      {
        d[i] =
          view.distance(mesh.points[i]) > -capReach ? 0.0 : samples.nearestDistance(mesh.points[i]);
      }
    });
  return d.empty() ? 0.0 : 2.0 * *std::max_element(d.begin(), d.end());
}

std::string millimetres(double x)
{
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << x << " mm";
  return s.str();
}

// Whether the voxel centres a piece of `label`'s mesh encloses hold the label (an outer
// surface) or another (a cavity's).
bool supportedBySegmentation(const TriangleMesh& piece,
  double signedVolume,
  const LabelMap& labels,
  LabelValue label)
{
  const ImageGeometry& g = labels.geometry;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& p : piece.points)
  {
    const Eigen::Vector3d ijk = g.worldToIndex(p);
    lo = lo.cwiseMin(ijk);
    hi = hi.cwiseMax(ijk);
  }
  std::array<int, 3> first{}, last{};
  for (int d = 0; d < 3; ++d)
  {
    first[d] = std::max(0, static_cast<int>(std::ceil(lo[d])));
    last[d] = std::min(g.size[d] - 1, static_cast<int>(std::floor(hi[d])));
    if (last[d] < first[d])
    {
      return false; // no voxel centre inside at all
    }
  }
  ImageGeometry sub = g;
  sub.origin = g.indexToWorld(Eigen::Vector3d(first[0], first[1], first[2]));
  for (int d = 0; d < 3; ++d)
  {
    sub.size[d] = last[d] - first[d] + 1;
  }
  const BinaryVolume inside = voxelizeMesh(piece, sub);
  const bool outer = signedVolume > 0;
  for (int k = 0; k < sub.size[2]; ++k)
  {
    for (int j = 0; j < sub.size[1]; ++j)
    {
      for (int i = 0; i < sub.size[0]; ++i)
      {
        if (inside.at(i, j, k) &&
            (labels.at(first[0] + i, first[1] + j, first[2] + k) == label) == outer)
        {
          return true;
        }
      }
    }
  }
  return false;
}

} // namespace

std::size_t removeUnsupportedPieces(TriangleMesh& mesh, const LabelMap& labels, LabelValue label)
{
  return removeComponentsIf(mesh,
    UnsupportedPieceVoxels * labels.geometry.voxelVolume(),
    [&](const TriangleMesh& piece, double volume)
    { return !supportedBySegmentation(piece, volume, labels, label); });
}

namespace
{

// Pieces smaller than a speck are noise of the implicit function, not anatomy; so are pieces the
// segmentation does not support (removeUnsupportedPieces).
TriangleMesh withoutStrayPieces(TriangleMesh mesh,
  const LabelMap& labels,
  LabelValue label,
  std::size_t speckVoxels,
  std::vector<std::string>& warnings)
{
  const double voxel = labels.geometry.voxelVolume();
  const std::size_t dropped = removeSmallComponents(mesh, speckVoxels * voxel);
  if (dropped)
  {
    warnings.push_back(std::to_string(dropped) + " mesh pieces smaller than " +
                       std::to_string(speckVoxels) + " voxels were dropped");
  }
  const std::size_t unsupported = removeUnsupportedPieces(mesh, labels, label);
  if (unsupported)
  {
    warnings.push_back(std::to_string(unsupported) +
                       " mesh pieces that enclose none of the label's voxels (or cavities that "
                       "enclose only its own) were dropped");
  }
  return mesh;
}

// The MLS meshes of every tissue, from one evaluation of the partition on one grid for all of
// them (PartitionMesher: the meshes of two tissues share their vertices where the tissues meet
// and cannot cross), without pieces smaller than a speck.
std::vector<TriangleMesh> mlsMeshes(const TissuePartition& partition,
  const std::vector<TissueSamples>& tissues,
  const LabelMap& labels,
  const ReconstructionOptions& o,
  std::vector<std::vector<std::string>>& warnings)
{
  Box3 box;
  for (const auto& p : partition.samples())
  {
    box.extend(p);
  }
  PartitionMeshOptions mo;
  mo.spacing = o.resolution;
  mo.blockSize = 4;
  if (o.removePartitionPieces)
  {
    mo.minPieceNodes = static_cast<std::size_t>(std::ceil(
      o.speckVoxels * labels.geometry.voxelVolume() / std::pow(o.resolution, 3) - 1e-9));
  }
  const double reach = surfaceReach(labels, o);
  const FieldOfView& view = partition.fieldOfView();
  // Most blocks of the box are far from every sample: a coarse grid of the samples says so
  // without a kD-tree query (the radius the mesher asks about: a block's half-diagonal plus a
  // grid step, plus the reach).
  const double blockReach = 0.5 * std::sqrt(3.0) * mo.blockSize * o.resolution + o.resolution;
  const FarFromPoints allFar(partition.samples(), blockReach + reach);
  const PointCloudIndex& index = partition.index();
  mo.blockMayHoldSurface = [&](const Eigen::Vector3d& c, double r)
  {
    return (!allFar.far(c, r + reach) && index.nearestDistance(c) <= r + reach) ||
           std::abs(view.distance(c)) <= r;
  };
  mo.evaluateBlock = [&](const std::vector<Eigen::Vector3d>& qs, std::vector<PartitionNode>& nodes)
  { partition.nodeBlock(qs, nodes); };
  mo.evaluatePoint = [&](const Eigen::Vector3d& q) { return partition.nodeAt(q); };
  // Outside the field of view everything is background: tissues cut by the image border are
  // capped by its planes.
  mo.floor = [&view](const Eigen::Vector3d& q) { return view.distance(q); };
  std::vector<std::uint16_t> regions(tissues.size());
  for (std::size_t t = 0; t < tissues.size(); ++t)
  {
    regions[t] = static_cast<std::uint16_t>(t);
  }
  // Where marching cubes must choose which of two tissues stays joined through a cell face, the
  // one with fewer samples (the smaller, thinner one: a limb in fluid, a vessel in an organ)
  // does; the background ranks below every tissue.
  std::vector<std::size_t> order(tissues.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(),
    order.end(),
    [&tissues](std::size_t a, std::size_t b)
    { return tissues[a].points.size() > tissues[b].points.size(); });
  mo.joinRank.assign(tissues.size(), 0);
  for (std::size_t r = 0; r < order.size(); ++r)
  {
    mo.joinRank[order[r]] = static_cast<int>(r);
  }
  std::vector<TriangleMesh> meshes =
    meshPartition(box.padded(o.support), regions, mo);
  warnings.assign(tissues.size(), {});
  for (std::size_t t = 0; t < tissues.size(); ++t)
  {
    meshes[t] = withoutStrayPieces(
      std::move(meshes[t]), labels, tissues[t].label, o.speckVoxels, warnings[t]);
  }
  return meshes;
}

// The tissue's own Poisson surface; false (with CGAL's complaint as a warning) when it fails.
bool meshByPoisson(TissueSurface& s,
  const TissueSamples& ts,
  const LabelMap& labels,
  const ReconstructionOptions& o)
{
  try
  {
    s.mesh = withoutStrayPieces(poissonSurface(ts.points, ts.normals, o.resolution),
      labels,
      ts.label,
      o.speckVoxels,
      s.warnings);
  }
  catch (const std::exception& e)
  {
    s.warnings.push_back(e.what());
    return false;
  }
  return true;
}
} // namespace

std::string toString(ReconstructionMethod m)
{
  switch (m)
  {
    case ReconstructionMethod::MLS:
      return "mls";
    case ReconstructionMethod::Poisson:
      return "poisson";
    case ReconstructionMethod::MarchingCubes:
      return "mc";
    default:
      return "slicer";
  }
}

ReconstructionMethod reconstructionMethod(const std::string& name)
{
  for (ReconstructionMethod m : { ReconstructionMethod::MLS,
         ReconstructionMethod::MarchingCubes,
         ReconstructionMethod::Slicer,
         ReconstructionMethod::Poisson })
  {
    if (toString(m) == name)
    {
      return m;
    }
  }
  throw std::invalid_argument(
    "reconstruction method '" + name + "' is not mls, poisson, mc or slicer");
}

std::string toString(MlsFit f)
{
  return f == MlsFit::Sphere ? "sphere" : "plane";
}

MlsFit mlsFit(const std::string& name)
{
  for (MlsFit f : { MlsFit::Sphere, MlsFit::Plane })
  {
    if (toString(f) == name)
    {
      return f;
    }
  }
  throw std::invalid_argument("MLS fit '" + name + "' is not sphere or plane");
}

ReconstructionOptions resolvedOptions(const ReconstructionOptions& options, const ImageGeometry& grid)
{
  ReconstructionOptions o = options;
  const double finest = grid.spacing.minCoeff();
  const double coarsest = grid.spacing.maxCoeff();
  if (o.resolution < 0 || o.support < 0 || o.outlierThreshold < 0 || o.neighbours < 0 ||
      o.holeThreshold < 0)
  {
    throw std::invalid_argument("reconstruction parameters must not be negative");
  }
  if (o.resolution == 0)
  {
    o.resolution = finest;
  }
  if (o.neighbours == 0)
  {
    // Anisotropic sampling needs larger neighbourhoods (seed 001: k in [50, 120]).
    o.neighbours = static_cast<int>(std::clamp(50.0 + 70.0 * (coarsest / finest - 1.0) / 3.0, 50.0, 120.0));
  }
  if (o.support == 0)
  {
    // 1.6 slices across the slices of MRI (6.4 mm at 1 x 1 x 4 mm); on fine isotropic grids
    // (ultrasound, 0.6 mm) 1.6 voxels hold too few samples to smooth the staircase and a
    // voxel's jitter, so at least 2.5 voxels: 1.5 mm there (figures in docs/reconstruction.md).
    o.support = std::max(1.6 * coarsest, 2.5 * finest);
  }
  if (o.outlierThreshold == 0)
  {
    // The staircase of the slices puts honest samples up to half a slice off the surface.
    o.outlierThreshold = 0.6 * coarsest;
  }
  if (o.holeThreshold == 0)
  {
    // A hole wider than the support's diameter has a middle that no sample's fit reaches. At
    // fine spacings (ultrasound, h ~ 1 mm) intact samplings still show gaps of 3-4 mm, which the
    // label map patches at voxel scale: holes under 10 mm stay with MLS.
    o.holeThreshold = std::max(2.0 * o.support, 10.0);
  }
  if (o.support < coarsest)
  {
    throw std::invalid_argument("the MLS support " + std::to_string(o.support) +
      " mm is smaller than the voxel size " + std::to_string(coarsest) +
      " mm: the samples of neighbouring slices would not see each other");
  }
  return o;
}

std::vector<TissueSurface> reconstructTissues(const LabelMap& input, std::vector<LabelValue> which,
  const ReconstructionOptions& options, const ProgressCallback& progress)
{
  const ReconstructionOptions o = resolvedOptions(options, input.geometry);
  const auto histogram = labelHistogram(input);
  if (which.empty())
  {
    for (const auto& [v, c] : histogram)
    {
      if (v != 0)
      {
        which.push_back(v);
      }
      (void)c;
    }
  }
  std::vector<TissueSurface> out;
  LabelMap labels = input;
  for (LabelValue v : which)
  {
    TissueSurface s;
    s.label = v;
    s.method = toString(o.method);
    s.methodReason = "requested";
    const bool present = std::any_of(histogram.begin(), histogram.end(), [v](const auto& p) { return p.first == v; });
    if (!present || v == 0)
    {
      s.warnings.push_back("label " + std::to_string(v) + " is not in the label map");
      out.push_back(s);
      continue;
    }
    auto t0 = Clock::now();
    s.specks = removeSpecks(labels, v, o.speckVoxels);
    std::size_t voxels = std::count(labels.data.begin(), labels.data.end(), v);
    s.labelVolume = voxels * labels.geometry.voxelVolume();
    if (voxels == 0)
    {
      s.warnings.push_back("every piece of label " + std::to_string(v) + " is smaller than " +
        std::to_string(o.speckVoxels) + " voxels (specks): no surface");
      out.push_back(s);
      continue;
    }
    s.secondsSampling = since(t0);
    out.push_back(s);
  }
  auto surfaceOf = [&out](LabelValue v) -> TissueSurface&
  {
    return *std::find_if(
      out.begin(), out.end(), [v](const TissueSurface& s) { return s.label == v; });
  };
  if (o.method == ReconstructionMethod::MarchingCubes || o.method == ReconstructionMethod::Slicer)
  {
    const double total = static_cast<double>(out.size());
    int done = 0;
    for (auto& s : out)
    {
      if (s.labelVolume == 0)
      {
        continue;
      }
      reportProgress(progress, done++ / total, "meshing label " + std::to_string(s.label));
      const auto t0 = Clock::now();
      s.mesh = o.method == ReconstructionMethod::MarchingCubes ? marchingCubes(labels, s.label) : slicerChain(labels, s.label);
      s.secondsMeshing = since(t0);
    }
  }
  const std::vector<TissueSamples> samples =
    o.method == ReconstructionMethod::MLS || o.method == ReconstructionMethod::Poisson
      ? filteredSamples(labels, out, o, progress)
      : std::vector<TissueSamples>{};
  std::map<LabelValue, MeshProperties> propertiesOf; // of the meshes kept, when known
  if (!samples.empty())
  {
    const FieldOfView view(labels.geometry);
    // The shared partition is for MLS only: Poisson meshes every tissue on its own.
    const auto partition =
      o.method == ReconstructionMethod::MLS
        ? std::make_unique<TissuePartition>(
            labels, samples, o.support, surfaceReach(labels, o), o.fit == MlsFit::Sphere,
            o.adaptiveSupport ? labels.geometry.spacing.maxCoeff() : 0.0)
        : nullptr;
    // MLS: every tissue's mesh from one evaluation of the partition. Its time is shared out
    // in proportion to the tissues' samples.
    std::vector<TriangleMesh> mls;
    std::vector<std::vector<std::string>> mlsWarnings;
    double secondsPartition = 0;
    std::size_t allSamples = 0;
    if (partition)
    {
      reportProgress(progress, 0.5, "meshing the partition of all tissues");
      const auto t0 = Clock::now();
      mls = mlsMeshes(*partition, samples, labels, o, mlsWarnings);
      secondsPartition = since(t0);
      for (const auto& ts : samples)
      {
        allSamples += ts.points.size();
      }
    }
    for (std::size_t t = 0; t < samples.size(); ++t)
    {
      TissueSurface& s = surfaceOf(samples[t].label);
      reportProgress(
        progress, 0.8 + 0.2 * t / samples.size(), "checking label " + std::to_string(s.label));
      const auto t0 = Clock::now();
      if (!partition)
      {
        if (meshByPoisson(s, samples[t], labels, o))
        {
          s.largestHole = largestHole(s.mesh, *samples[t].index, view, o.support);
        }
        s.secondsMeshing = since(t0);
        continue;
      }
      // Where the sampling has a hole wider than the threshold (samples lost to filtering),
      // the MLS surface there is only the label map's staircase: the tissue is meshed by
      // Poisson instead, on its own. A side cut by the field of view is not a hole: the
      // partition caps it with the image border's planes.
      s.largestHole = largestHole(mls[t], *samples[t].index, view, o.support);
      const MeshProperties mlsProperties = computeMeshProperties(mls[t]);
      const bool open = !mls[t].empty() && !mlsProperties.closed;
      const bool fallBack = open || s.largestHole > o.holeThreshold;
      const std::string why = open ? "the MLS mesh is not closed"
                                   : "hole of " + millimetres(s.largestHole) + " (threshold " +
                                       millimetres(o.holeThreshold) + ")";
      if (fallBack && meshByPoisson(s, samples[t], labels, o))
      {
        s.method = toString(ReconstructionMethod::Poisson);
        s.methodReason = "automatic: " + why;
      }
      else
      {
        if (fallBack)
        {
          s.warnings.push_back("the MLS mesh is kept despite the " + why);
        }
        s.mesh = std::move(mls[t]);
        propertiesOf[s.label] = mlsProperties;
        s.warnings.insert(s.warnings.end(), mlsWarnings[t].begin(), mlsWarnings[t].end());
      }
      s.secondsMeshing = since(t0) + secondsPartition * samples[t].points.size() /
                                       std::max<std::size_t>(1, allSamples);
    }
  }
  for (auto& s : out)
  {
    if (s.mesh.empty())
    {
      if (s.warnings.empty() && s.labelVolume > 0)
      {
        s.warnings.push_back("no surface was produced for label " + std::to_string(s.label));
      }
      continue;
    }
    const auto known = propertiesOf.find(s.label);
    const MeshProperties p =
      known != propertiesOf.end() ? known->second : computeMeshProperties(s.mesh);
    s.closed = p.closed;
    s.components = p.components;
    s.meshVolume = p.signedVolume;
    if (!p.closed)
    {
      s.warnings.push_back("the mesh of label " + std::to_string(s.label) + " is not closed (" +
        std::to_string(p.boundaryEdges) + " boundary edges, " + std::to_string(p.nonManifoldEdges) +
        " non-manifold edges)");
    }
  }
  reportProgress(progress, 1.0, "done");
  return out;
}

} // namespace gravida
